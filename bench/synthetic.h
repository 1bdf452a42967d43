// Benchmarks, synthetic inputs: G-buffers and light sets made from a seed, for benches and tests.
//
// The synthetic G-buffer is fully covered, so every pixel costs the full equation and a rate
// measured on it is the shading rate with no background to flatter it. Everything is in eye
// space (camera at the origin looking down −z), as ShadingInputs wants it.
#pragma once

#include "gbuffer/gbuffer.h"
#include "scene/scene.h"
#include "shading/shading_inputs.h"

#include <cstdint>
#include <string>
#include <vector>

namespace phongcl::bench {

enum class LightKind { point, directional, spot };

const char* to_string(LightKind kind);
// Throws std::invalid_argument naming the text when it is not point, directional or spot.
LightKind parse_light_kind(const std::string& text);

// The surfaces lie between these eye-space distances, inside a 45° frustum; the near and far
// planes of make_synthetic_inputs bracket them, so depth cueing sees the whole range.
inline constexpr float kSyntheticNearestSurface = 3.0f;
inline constexpr float kSyntheticFarthestSurface = 6.0f;

// Every pixel covered: a position on the pixel's ray at a random distance in the box above,
// a normal within the hemisphere facing the viewer, scaled to a length in [0.9, 1.1] as an
// interpolated normal would be, and one of `material_count` materials. Same seed, same bytes.
GBuffer make_synthetic_gbuffer(int width, int height, int material_count, std::uint64_t seed);

// Varied colors, some emission, and shininess cycling through 1, 5, 16, 32, 64, 128; with
// `integer_shininess` false each gets +0.5, which forces a general power function.
std::vector<Material> make_synthetic_materials(int count, std::uint64_t seed, bool integer_shininess = true);

// `count` lights of one kind spread around the box of surfaces, already in eye space. Their
// intensities are scaled by 1/count, so the summed light stays of the same order whatever the
// count and the clamp does not hide the error of large sums. Point and spot lights attenuate
// (kc 1, kl 0.1, kq 0.02); spots aim near the box's center with cutoffs of 15–60° and whole
// exponents 0–32.
std::vector<Light> make_synthetic_lights(LightKind kind, int count, std::uint64_t seed);

// Lights and materials as above, OpenGL's default light model (Phong, infinite viewer, global
// ambient 0.2), no depth cue, a dark blue background, near 1 and far 10.
ShadingInputs make_synthetic_inputs(LightKind kind, int light_count, int material_count, std::uint64_t seed);

}  // namespace phongcl::bench
