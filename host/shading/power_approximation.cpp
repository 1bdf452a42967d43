// Stage 4, shading: the approximate highlight powers, in double, and how far they stray.
#include "shading/power_approximation.h"

#include "kernels/phongcl_shared.h"

#include <algorithm>
#include <cmath>

namespace phongcl {

namespace {

constexpr int kIntervals = PHONGCL_POWER_TABLE_INTERVALS;

double exact_power(double x, double q) { return std::pow(x, q); }  // pow(0, 0) = 1, as GL

double table_lookup(const std::vector<float>& table, double x) {
    const double f = x * kIntervals;
    const int k = std::min(int(f), kIntervals);
    const double fraction = f - k;
    return double(table[2 * k]) + fraction * double(table[2 * k + 1]);
}

// The kernel's steps, without its float rounding.
double exp2_log2(double x, double q) {
    if (x == 0.0) return q > 0.0 ? 0.0 : 1.0;
    int exponent = 0;
    double m = 2.0 * std::frexp(x, &exponent);  // x = m 2^(exponent - 1), m in [1, 2)
    double e = exponent - 1;
    if (m > std::sqrt(2.0)) m *= 0.5, e += 1.0;
    const double t = m - 1.0;
    const double r = ((((double(PHONGCL_LOG2_C5) * t + PHONGCL_LOG2_C4) * t + PHONGCL_LOG2_C3) * t +
                       PHONGCL_LOG2_C2) * t + PHONGCL_LOG2_C1) * t + PHONGCL_LOG2_C0;
    const double y = std::max(q * (t * r + e), -127.0);
    const double n = std::nearbyint(y);
    const double f = y - n;
    const double p = ((double(PHONGCL_EXP2_D4) * f + PHONGCL_EXP2_D3) * f + PHONGCL_EXP2_D2) * f + PHONGCL_EXP2_D1;
    return n <= -127.0 ? 0.0 : (p * f + 1.0) * std::ldexp(1.0, int(n));
}

double schlick(double x, double q) { return q == 0.0 ? 1.0 : x / (q - q * x + x); }

}  // namespace

std::vector<float> power_table(double q) {
    std::vector<float> samples(kIntervals + 1);
    for (int i = 0; i <= kIntervals; ++i) samples[i] = float(exact_power(double(i) / kIntervals, q));
    std::vector<float> table(2 * PHONGCL_POWER_TABLE_ENTRIES);
    for (int i = 0; i <= kIntervals; ++i) {
        table[2 * i] = samples[i];
        table[2 * i + 1] = i < kIntervals ? samples[i + 1] - samples[i] : 0.0f;  // x = 1 reads the last
    }
    return table;
}

double approximate_power(PowerApproximation approximation, double x, double q) {
    switch (approximation) {
        case PowerApproximation::exact: return exact_power(x, q);
        case PowerApproximation::table: return table_lookup(power_table(q), x);
        case PowerApproximation::exp2_log2: return exp2_log2(x, q);
        case PowerApproximation::schlick: return schlick(x, q);
    }
    return exact_power(x, q);
}

double largest_power_error(PowerApproximation approximation, double q) {
    const std::vector<float> table = power_table(q);
    auto error = [&](double x) {
        const double approximate =
            approximation == PowerApproximation::table ? table_lookup(table, x) : approximate_power(approximation, x, q);
        return std::abs(approximate - exact_power(x, q));
    };
    double largest = 0.0;
    constexpr int kScan = 1 << 16;
    for (int i = 0; i <= kScan; ++i) largest = std::max(largest, error(double(i) / kScan));
    // Linear interpolation errs most inside an interval, near where x^q curves most.
    for (int k = 0; k < kIntervals; ++k)
        for (int j = 1; j < 16; ++j) largest = std::max(largest, error((k + j / 16.0) / kIntervals));
    return largest;
}

}  // namespace phongcl
