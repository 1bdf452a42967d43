// Benchmarks, statistics: what a set of repeated timings says, as a median and its spread.
#pragma once

#include <cstddef>
#include <vector>

namespace phongcl::bench {

// Quartiles interpolate linearly between order statistics (the usual "type 7" definition,
// numpy's default), so q1 = min and q3 = max for two samples, and the median of an even
// count is the mean of the middle two.
struct Summary {
    std::size_t count = 0;
    double median = 0;
    double min = 0;
    double max = 0;
    double q1 = 0;  // 25th percentile
    double q3 = 0;  // 75th percentile

    // max − min relative to the median: how far apart the repetitions are, as a fraction.
    double relative_spread() const { return median != 0 ? (max - min) / median : 0; }
};

// Throws std::invalid_argument for an empty set: a benchmark that measured nothing is a bug.
Summary summarize(std::vector<double> values);

// The p-quantile (p in [0,1]) of sorted values, interpolating as Summary describes.
double quantile_of_sorted(const std::vector<double>& sorted, double p);

}  // namespace phongcl::bench
