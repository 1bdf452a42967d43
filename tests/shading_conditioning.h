// Tests, shading: the pixels no float evaluation can be held to the tolerance at.
//
// A kernel forms the unit vectors N, L, V and S in float, each off by a few roundings in
// direction. Where turning them by kDirectionError could move a pixel's value by more than
// a threshold, float arithmetic cannot be expected to match the double reference, however
// it is arranged: at the equation's jumps (N·L crossing 0 switches the highlight off; a
// spot's cone edge) and near its singularities (Blinn's H = normalize(L + V) as L nears −V,
// which only a normal facing away from the viewer sees lit; max(s, 0)^q with q < 1 at s = 0).
// Comparisons leave such pixels out and bound how many they left out.
#pragma once

#include "gbuffer/gbuffer.h"
#include "shading/shading_inputs.h"

#include <cstdint>
#include <vector>

namespace phongcl::test {

inline constexpr double kDirectionError = 0x1p-22;

// Per pixel: 1 where the estimated change exceeds `threshold` in some channel, else 0.
std::vector<std::uint8_t> ill_conditioned_pixels(const GBuffer& gbuffer, const ShadingInputs& inputs,
                                                 double threshold);

}  // namespace phongcl::test
