// Benchmarks, progress: the stderr line and its time-left estimate.
#include "bench/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace phongcl::bench {

std::string format_duration(double seconds) {
    char text[32];
    if (!(seconds >= 0) || std::isinf(seconds)) return "?";
    if (seconds < 1) {
        std::snprintf(text, sizeof text, "%dms", int(std::lround(seconds * 1000)));
    } else if (seconds < 60) {
        std::snprintf(text, sizeof text, "%ds", int(std::lround(seconds)));
    } else if (seconds < 3600) {
        const long s = std::lround(seconds);
        std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
    } else {
        const long m = std::lround(seconds / 60);
        std::snprintf(text, sizeof text, "%ldh%02ldm", m / 60, m % 60);
    }
    return text;
}

ProgressLine::ProgressLine(double total_work, std::ostream& out)
    : total_(std::max(total_work, 0.0)), out_(out), start_(std::chrono::steady_clock::now()) {}

std::string ProgressLine::line(const std::string& label, double elapsed_seconds) const {
    const double fraction = total_ > 0 ? std::min(done_ / total_, 1.0) : 1.0;
    char percent[16];
    std::snprintf(percent, sizeof percent, "[%3d%%] ", int(fraction * 100));
    std::string text = percent + label + ", " + format_duration(elapsed_seconds) + " elapsed";
    if (done_ > 0 && fraction < 1) {
        const double left = elapsed_seconds * (total_ - done_) / done_;
        text += ", about " + format_duration(left) + " left";
    }
    return text;
}

void ProgressLine::advance(double work, const std::string& label) {
    done_ += work;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::string text = line(label, elapsed);
    // Pad over what a longer previous line left on the terminal.
    out_ << '\r' << text << std::string(last_length_ > text.size() ? last_length_ - text.size() : 0, ' ')
         << std::flush;
    last_length_ = text.size();
}

void ProgressLine::finish() {
    if (last_length_ > 0) out_ << '\n' << std::flush;
    last_length_ = 0;
}

}  // namespace phongcl::bench
