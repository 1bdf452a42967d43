// Benchmarks, progress: one line on stderr, rewritten in place, with an estimate of time left.
#pragma once

#include <chrono>
#include <iostream>
#include <ostream>
#include <string>

namespace phongcl::bench {

// The estimate assumes the work left goes at the rate the work done went; callers give each
// step a weight proportional to its expected cost (pixels × lights, say), so a sweep whose
// steps grow by powers of two is not estimated by its cheap first steps.
class ProgressLine {
public:
    explicit ProgressLine(double total_work, std::ostream& out = std::cerr);

    // Adds `work` to what is done and redraws the line with `label` (what just finished).
    void advance(double work, const std::string& label);
    // Ends the line, so later output starts on a fresh one.
    void finish();

    // The line advance() draws, without the carriage return: "[ 40%] label, 1m05s elapsed, about 1m38s left".
    std::string line(const std::string& label, double elapsed_seconds) const;

    double done() const { return done_; }

private:
    double total_;
    double done_ = 0;
    std::ostream& out_;
    std::chrono::steady_clock::time_point start_;
    std::size_t last_length_ = 0;
};

// "950ms", "42s", "3m07s", "2h05m": short enough for a progress line.
std::string format_duration(double seconds);

}  // namespace phongcl::bench
