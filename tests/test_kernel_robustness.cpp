// Tests, shading: no NaN or Inf in any output, whatever the G-buffer holds.
#include "shading/cl_shader.h"
#include "shading/reference_shader.h"
#include "shading_conditioning.h"
#include "shading_test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace phongcl;
using namespace phongcl::test;

namespace {

// A value a G-buffer should never hold, or holds only at the edge of float's range.
float hostile_value(Rng& rng) {
    const float choices[] = {std::numeric_limits<float>::quiet_NaN(),
                             std::numeric_limits<float>::infinity(),
                             -std::numeric_limits<float>::infinity(),
                             0.0f,
                             -0.0f,
                             std::numeric_limits<float>::denorm_min(),
                             std::numeric_limits<float>::min(),
                             std::numeric_limits<float>::max(),
                             -std::numeric_limits<float>::max(),
                             1e30f,
                             -1e18f,
                             1e-30f};
    return choices[std::uniform_int_distribution<std::size_t>(0, std::size(choices) - 1)(rng)];
}

// A random G-buffer in which about half of all values are hostile.
GBuffer hostile_gbuffer(int width, int height, Rng& rng, std::uint32_t material_count) {
    GBuffer g = random_gbuffer(width, height, rng, material_count);
    std::bernoulli_distribution corrupt(0.5);
    for (auto* plane : {&g.pos_x, &g.pos_y, &g.pos_z, &g.normal_x, &g.normal_y, &g.normal_z})
        for (float& x : *plane)
            if (corrupt(rng)) x = hostile_value(rng);
    return g;
}

bool colors_in_range(const ShadedImage& image) {
    for (const auto* plane : {&image.red, &image.green, &image.blue})
        for (float c : *plane)
            if (!(c >= 0.0f && c <= 1.0f)) return false;
    return true;
}

}  // namespace

TEST_CASE("Every shader gives finite outputs in range, and the kernels the reference's, whatever the G-buffer "
          "holds",
          "[kernel][reference]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    std::uint64_t case_seed = seed;
    // Mixed kinds, so every light loop runs; both viewers and both specular models.
    for (bool local_viewer : {false, true})
        for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn}) {
            RandomSceneSpec spec;
            spec.local_viewer = local_viewer;
            spec.specular_model = model;
            spec.depth_cue = local_viewer;
            INFO((local_viewer ? "local" : "infinite") << (model == SpecularModel::phong ? " phong" : " blinn")
                                                       << ", case seed " << case_seed);
            Rng rng(case_seed++);
            const GBuffer gbuffer = hostile_gbuffer(97, 61, rng, std::uint32_t(spec.shininess.size()));
            const ShadingInputs inputs = random_inputs(spec, rng);
            ShadedImage reference;
            ReferenceShader().shade(gbuffer, inputs, ShadeRequest{true, true, true}, reference);
            const std::vector<std::uint8_t> ill_conditioned = ill_conditioned_pixels(gbuffer, inputs, kTolerance / 2.0);
            for (auto& [name, shader] : all_shaders()) {
                INFO(name);
                ShadedImage image;
                shader->shade(gbuffer, inputs, ShadeRequest{true, true, true}, image);
                CHECK(all_finite(image));
                CHECK(colors_in_range(image));
                // The usable-pixel rule is the same comparisons on the same floats in every
                // shader, so where the reference lights a pixel the kernels do too. The
                // per-pixel baseline's float pow is outside the tolerance at q = 300.
                if (name == "reference" || name == "opencl-per-pixel") continue;
                const ImageDifference diff = compare_images(reference, image, &ill_conditioned);
                CHECK(diff.max_color <= kTolerance);
                CHECK(diff.rgba8_off_by_more == 0);
            }
            // The approximate powers err by design (test_approximate_kernels.cpp bounds them);
            // here they only must stay finite and in range.
            for (KernelVariant variant :
                 {KernelVariant::power_table, KernelVariant::power_exp2_log2, KernelVariant::power_schlick}) {
                INFO(kernel_variant_name(variant));
                ClShader shader(default_runtime(), options_for_variant(variant));
                ShadedImage image;
                shader.shade(gbuffer, inputs, ShadeRequest{true, true, true}, image);
                CHECK(all_finite(image));
                CHECK(colors_in_range(image));
            }
        }
}
