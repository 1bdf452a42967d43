// Tests, shading: random G-buffers and scenes, and how two shaded images differ.
#pragma once

#include "gbuffer/gbuffer.h"
#include "shading/shaded_image.h"
#include "shading/shader.h"
#include "shading/shading_inputs.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace phongcl::test {

using Rng = std::mt19937_64;

// A G-buffer of one row holding these points, for tests that work values out by hand.
struct Sample {
    glm::vec3 pos_view;
    glm::vec3 normal_view;
    std::uint32_t material = 0;
};
GBuffer gbuffer_of(const std::vector<Sample>& samples);

// Inputs that make sums easy to work out by hand: no global ambient and one material that is
// diffuse only, kd = 1; no lights yet.
ShadingInputs white_diffuse_inputs();

// A seed for a randomized test: PHONGCL_TEST_SEED when set (to replay a failure), else a
// fresh one. Callers report it with INFO so every failure prints how to replay it.
std::uint64_t random_seed();
std::string replay_hint(std::uint64_t seed);

enum class LightKind { directional, point, spot, mixed };
std::string light_kind_name(LightKind kind);

struct RandomSceneSpec {
    int light_count = 8;
    LightKind kind = LightKind::mixed;
    SpecularModel specular_model = SpecularModel::phong;
    bool local_viewer = false;
    std::vector<float> shininess = {0.0f, 1.0f, 32.0f, 128.0f, 300.0f};  // one material each
    bool attenuation = true;              // positional lights get random (kc, kl, kq), else (1, 0, 0)
    int max_spot_exponent = 128;          // spot exponents are drawn from [0, max_spot_exponent]
    bool integer_spot_exponents = true;   // else fractional ones
    bool depth_cue = false;
};

// Normals in every direction, of random lengths, a share of them grazing the view direction
// (so N·V is near 0) and half of them back-facing; positions near the eye and far from it;
// a tenth of the pixels background; materials uniform over [0, material_count).
GBuffer random_gbuffer(int width, int height, Rng& rng, std::uint32_t material_count);

// random_gbuffer with about half of its position and normal values replaced by ones a
// G-buffer should never hold, or holds only at the edge of float's range: NaN, ±Inf, ±0,
// denormals, FLT_MIN, ±FLT_MAX, 1e30, -1e18, 1e-30.
GBuffer hostile_gbuffer(int width, int height, Rng& rng, std::uint32_t material_count);

// The hostile cases the robustness tests share: both viewers and both specular models (a depth
// cue with the local viewer), mixed light kinds, one 97×61 hostile_gbuffer each, from a fresh
// random_seed. `check` runs once per case, with INFO naming the case and how to replay it.
void for_each_hostile_case(const std::function<void(const GBuffer&, const ShadingInputs&)>& check);

// Lights of the spec's kind scattered around the G-buffer's positions, with colours scaled
// so that some pixels saturate and many do not.
ShadingInputs random_inputs(const RandomSceneSpec& spec, Rng& rng);

struct ImageDifference {
    std::size_t pixels = 0;             // pixels compared
    std::size_t skipped = 0;            // pixels left out as ill-conditioned (shading_conditioning.h)
    double max_color = 0.0;             // largest |reference − tested| over the color planes
    double max_unclamped_relative = 0.0;  // largest |reference − tested| / max(1, |reference|)
    std::size_t rgba8_off_by_one = 0;   // pixels whose largest channel difference is exactly 1
    // The distinct reference colors among those pixels. A region of one color (every pixel a
    // spot light leaves dark, say, of one material) flips as a whole when that color lies
    // within float rounding of an 8-bit boundary: one event, however many pixels it covers.
    std::size_t rgba8_off_by_one_colors = 0;
    std::size_t rgba8_off_by_more = 0;  // pixels with a channel off by more than 1
    std::size_t non_finite = 0;         // non-finite values in any plane of the tested image

    ImageDifference& operator+=(const ImageDifference& other);
};

// Compares every plane both images have; pixels whose `skip` entry is non-zero count as
// skipped and are not compared (their finiteness still is).
ImageDifference compare_images(const ShadedImage& reference, const ShadedImage& tested,
                               const std::vector<std::uint8_t>* skip = nullptr);

// Every value of every plane the image has is finite.
bool all_finite(const ShadedImage& image);

// Every value of the color planes lies in [0, 1].
bool colors_in_range(const ShadedImage& image);

// The tolerances for the clamped float output against the reference.
inline constexpr double kTolerance = 0x1p-16;              // up to 100 lights
inline constexpr double kTolerance10000Lights = 0x1p-12;   // float summation error grows with L

// Shades with the reference (every output requested) and with `tested`, and compares them,
// leaving out the pixels where float rounding alone could move the value by half the
// tolerance (see shading_conditioning.h).
ImageDifference against_reference(Shader& tested, const GBuffer& gbuffer, const ShadingInputs& inputs,
                                  double tolerance);

// Every shader held to the exact tolerances: the reference first, the exact kernel, the
// exact kernel unspecialized (one program with every feature), the per-pixel baseline and
// the exact kernel under fast math. The approximate powers have tests of their own
// (test_approximate_kernels.cpp).
struct NamedShader {
    std::string name;
    std::unique_ptr<Shader> shader;
};
std::vector<NamedShader> all_shaders();

}  // namespace phongcl::test
