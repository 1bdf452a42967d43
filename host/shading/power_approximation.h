// Stage 4, shading: the cheaper highlight powers of the approximate kernel variants, in double.
//
// kernels/shade_phong.cl computes x^q for the highlight's base x in [0, 1] either exactly
// (repeated squaring, or pow for a real q) or by one of these approximations. Here each is
// written out in double, the same formula on the same constants (kernels/phongcl_shared.h),
// so that the host can build the tables, and the tests and the documentation can state how
// far each may stray from x^q: its error bound, found by evaluating it, not assumed.
#pragma once

#include <vector>

namespace phongcl {

enum class PowerApproximation {
    exact,      // x^q
    table,      // Mesa's shine table, 256 samples of x^q, linearly interpolated
    exp2_log2,  // 2^(q log2 x) by two short polynomials
    schlick,    // Schlick's rational x / (q - q x + x)
};

// The table the kernel reads for shininess q: PHONGCL_POWER_TABLE_ENTRIES pairs of floats
// (x^q at the interval's start, the change to its end).
std::vector<float> power_table(double q);

// x^q as the approximation computes it (in double: what its formula gives without float
// rounding), for x in [0, 1] and q >= 0.
double approximate_power(PowerApproximation approximation, double x, double q);

// The largest |approximate_power(x, q) - x^q| over x in [0, 1], from a scan of 2^16 + 1
// evenly spaced x plus each table interval's interior, where its error peaks.
double largest_power_error(PowerApproximation approximation, double q);

}  // namespace phongcl
