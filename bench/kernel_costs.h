// Benchmarks, the kernels' floors: flops per pixel-light and bytes per pixel, counted by hand.
//
// Counted from kernels/shade_phong.cl as the benchmark's scenes build it (bench/bench_scenes.h:
// one material of shininess 32, so PHONGCL_SHININESS=32 and no t-form; Phong, infinite viewer,
// no depth cue; point and spot lights attenuate with a linear term; spot exponents 0..32, so
// PHONGCL_SPOT_EXPONENT_BITS=8). An FMA counts 2 flops, an add, multiply, rsqrt or divide 1;
// max, min, select and compares 0 (they take issue slots but do no arithmetic). Per lane:
//
//   point_term      L = P − p (3), d² (mul + 2 fma = 5), rsqrt (1), L·(1/d) (3),
//                   N·L (5), kc + kl·d + kq·d² (mul + 2 fma = 5), 1/denominator (1)      = 23
//   add_light       ambient sums (3 fma = 6), w·max(N·L, 0) (1), diffuse sums (6),
//                   L·M (5), x^32 by 5 squarings (5), w·highlight (1), specular sums (6) = 30
//   spot_factor     −L·S (5), x^e over 8 bits: 8 multiplies + 7 live squarings (15),
//                   w·spot (1)                                                          = 21
//   directional     N·L (5) and add_light without ambient sums or w (w = 1 folds away):
//                   diffuse 6, L·M 5, power 5, specular 6                               = 27
//
// so point 23 + 30 = 53, spot 23 + 21 + 30 = 74, directional 27. The per-pixel work before
// and after the light loop (renormalizing N, the mirror vector, the material, the clamp and
// the 8-bit packing) is about 40 flops, paid once per pixel, not per light.
#pragma once

#include "bench/synthetic.h"

namespace phongcl::bench {

inline double flops_per_pixel_light(LightKind kind) {
    switch (kind) {
    case LightKind::point: return 53;
    case LightKind::directional: return 27;
    case LightKind::spot: return 74;
    }
    return 53;
}

// Per pixel, the G-buffer read (3 position + 3 normal floats + 1 material index = 28 bytes)
// and the image written (3 color floats + one packed RGBA8 = 16 bytes), as the copy ceiling
// counts its bytes: read plus written, without the write-allocate reads.
inline constexpr double kBytesPerPixel = 44;

}  // namespace phongcl::bench
