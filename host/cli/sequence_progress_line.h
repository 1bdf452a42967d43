// render --frames' progress on stderr.
#pragma once

#include "render/frame_sequence.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include <unistd.h>

namespace phongcl {

// The progress line: rewritten in place on a terminal, a few times a second at most.
class SequenceProgressLine {
public:
    void operator()(const SequenceProgress& p) {
        const auto now = std::chrono::steady_clock::now();
        const bool last = p.frame + 1 == p.frames;
        if (!last && now - printed_ < std::chrono::milliseconds(250)) return;
        printed_ = now;
        const double rate = double(p.frame + 1) / std::max(p.elapsed_seconds, 1e-9);
        std::fprintf(stderr, "%sframe %d/%d  %.1f frames/s  %.0f s left%s", terminal_ ? "\r" : "", p.frame + 1,
                     p.frames, rate, double(p.frames - p.frame - 1) / rate, terminal_ ? "   " : "\n");
        std::fflush(stderr);
    }
    void end() const {
        if (terminal_) std::fputc('\n', stderr);
    }

private:
    const bool terminal_ = ::isatty(STDERR_FILENO) != 0;
    std::chrono::steady_clock::time_point printed_{};
};

}  // namespace phongcl
