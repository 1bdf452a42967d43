// Benchmarks, statistics: median, extremes and quartiles of repeated timings.
#include "bench/statistics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace phongcl::bench {

double quantile_of_sorted(const std::vector<double>& sorted, double p) {
    if (sorted.empty()) throw std::invalid_argument("quantile of an empty set");
    const double position = p * double(sorted.size() - 1);
    const std::size_t below = std::size_t(std::floor(position));
    const std::size_t above = std::min(below + 1, sorted.size() - 1);
    const double t = position - double(below);
    return sorted[below] + t * (sorted[above] - sorted[below]);
}

Summary summarize(std::vector<double> values) {
    if (values.empty()) throw std::invalid_argument("summary of an empty set of measurements");
    std::sort(values.begin(), values.end());
    Summary s;
    s.count = values.size();
    s.min = values.front();
    s.max = values.back();
    s.median = quantile_of_sorted(values, 0.5);
    s.q1 = quantile_of_sorted(values, 0.25);
    s.q3 = quantile_of_sorted(values, 0.75);
    return s;
}

}  // namespace phongcl::bench
