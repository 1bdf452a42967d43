// render --frames' progress on stderr.
#pragma once

#include "render/frame_sequence.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include <unistd.h>

namespace phongcl {

// The progress line: rewritten in place on a terminal, a few times a second at most. Gone
// without end() (an error unwinding past it), it erases itself from a terminal, so the error
// that follows starts a line of its own.
class SequenceProgressLine {
public:
    SequenceProgressLine() = default;
    SequenceProgressLine(const SequenceProgressLine&) = delete;
    SequenceProgressLine& operator=(const SequenceProgressLine&) = delete;
    ~SequenceProgressLine() {
        if (terminal_ && !ended_ && shown_ > 0) std::fprintf(stderr, "\r%*s\r", shown_, "");
    }

    void operator()(const SequenceProgress& p) {
        const auto now = std::chrono::steady_clock::now();
        const bool last = p.frame + 1 == p.frames;
        if (!last && now - printed_ < std::chrono::milliseconds(250)) return;
        printed_ = now;
        const double rate = double(p.frame + 1) / std::max(p.elapsed_seconds, 1e-9);
        const int length = std::fprintf(stderr, "%sframe %d/%d  %.1f frames/s  %.0f s left%s", terminal_ ? "\r" : "",
                                        p.frame + 1, p.frames, rate, double(p.frames - p.frame - 1) / rate,
                                        terminal_ ? "   " : "\n");
        shown_ = std::max(shown_, length);
        std::fflush(stderr);
    }
    void end() {
        ended_ = true;
        if (terminal_ && shown_ > 0) std::fputc('\n', stderr);
    }

private:
    const bool terminal_ = ::isatty(STDERR_FILENO) != 0;
    std::chrono::steady_clock::time_point printed_{};
    int shown_ = 0;  // the longest line printed, in characters
    bool ended_ = false;
};

}  // namespace phongcl
