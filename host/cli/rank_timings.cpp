// The times a job reports; see rank_timings.h.
#include "cli/rank_timings.h"

#include <algorithm>
#include <cstdio>

namespace phongcl {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string band_times(const std::vector<double>& times) {
    double slowest = 0.0, sum = 0.0;
    for (double t : times) slowest = std::max(slowest, t), sum += t;
    char text[160];
    std::snprintf(text, sizeof text, "; bands rendered in %.3f s at the slowest rank, %.3f s on average", slowest,
                  sum / double(times.size()));
    return text;
}

double mean_of(const std::vector<double>& values) {
    double sum = 0.0;
    for (double v : values) sum += v;
    return sum / double(values.size());
}

}  // namespace phongcl
