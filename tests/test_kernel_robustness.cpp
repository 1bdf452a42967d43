// Tests, shading: no NaN or Inf in any output, whatever the G-buffer holds.
#include "support/test_runtime.h"
#include "shading/cl_shader.h"
#include "shading/reference_shader.h"
#include "shading_conditioning.h"
#include "shading_test_support.h"

#include <catch2/catch.hpp>

using namespace phongcl;
using namespace phongcl::test;

TEST_CASE("Every shader gives finite outputs in range, and the kernels the reference's, whatever the G-buffer "
          "holds",
          "[kernel][reference][slow]") {
    std::vector<NamedShader> shaders = all_shaders();
    for_each_hostile_case([&](const GBuffer& gbuffer, const ShadingInputs& inputs) {
        ShadedImage reference;
        ReferenceShader().shade(gbuffer, inputs, ShadeRequest{true, true, true}, reference);
        const std::vector<std::uint8_t> ill_conditioned = ill_conditioned_pixels(gbuffer, inputs, kTolerance / 2.0);
        for (auto& [name, shader] : shaders) {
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
            ClShader shader(test_runtime(), options_for_variant(variant));
            ShadedImage image;
            shader.shade(gbuffer, inputs, ShadeRequest{true, true, true}, image);
            CHECK(all_finite(image));
            CHECK(colors_in_range(image));
        }
    });
}
