// Tests, shading: the cheaper kernel variants (fast math, approximate powers) against the double reference.
#include "support/test_runtime.h"
#include "shading/cl_shader.h"
#include "shading/power_approximation.h"
#include "shading/reference_shader.h"
#include "shading_conditioning.h"
#include "shading_test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace phongcl;
using namespace phongcl::test;

namespace {

// The shininess values every test here tries: integers below and above the squaring split
// at 32, Blender's default MTL exponent (not an integer), and the tests' largest.
const std::vector<float> kShininess = {1.0f, 8.0f, 32.0f, 96.078431f, 128.0f, 300.0f};

const struct {
    KernelVariant variant;
    PowerApproximation approximation;
} kApproximateVariants[] = {{KernelVariant::power_table, PowerApproximation::table},
                            {KernelVariant::power_exp2_log2, PowerApproximation::exp2_log2},
                            {KernelVariant::power_schlick, PowerApproximation::schlick}};

// A row of pixels whose highlight base R.V is exactly x_i in double: one directional light
// along the view axis, so R.V = 2 nz^2 - 1 for a unit normal (sin t, 0, cos t) with
// cos 2t = x. Only the specular term is lit (Is = ks = 1), so the unclamped red output is
// the kernel's x^q and nothing else.
struct PowerProbe {
    GBuffer gbuffer;
    ShadingInputs inputs;
    std::vector<double> x;  // R.V of each pixel, in double from its float normal
};

PowerProbe power_probe(const std::vector<float>& shininess, int pixels) {
    PowerProbe probe;
    std::vector<Sample> samples;
    for (int i = 0; i < pixels; ++i) {
        const double target = double(i) / (pixels - 1);
        const double t = 0.5 * std::acos(target);
        const glm::vec3 n(float(std::sin(t)), 0.0f, float(std::cos(t)));
        samples.push_back({glm::vec3(0.0f, 0.0f, -5.0f), n, std::uint32_t(i % shininess.size())});
        const glm::dvec3 unit = glm::normalize(glm::dvec3(n));
        probe.x.push_back(2.0 * unit.z * unit.z - 1.0);
    }
    probe.gbuffer = gbuffer_of(samples);
    for (float q : shininess) {
        Material m;
        m.ambient = m.diffuse = m.emission = glm::vec3(0.0f);
        m.specular = glm::vec3(1.0f);
        m.shininess = q;
        probe.inputs.materials.push_back(m);
    }
    Light light;
    light.position = glm::vec4(0.0f, 0.0f, 1.0f, 0.0f);
    light.ambient = light.diffuse = glm::vec3(0.0f);
    light.specular = glm::vec3(1.0f);
    probe.inputs.lights = {light};
    probe.inputs.light_model.ambient = glm::vec3(0.0f);
    return probe;
}

ShadedImage shade(KernelVariant variant, const GBuffer& gbuffer, const ShadingInputs& inputs) {
    ClShader shader(test_runtime(), options_for_variant(variant));
    ShadedImage image;
    shader.shade(gbuffer, inputs, ShadeRequest{true, true, true}, image);
    return image;
}

}  // namespace

TEST_CASE("Each power approximation's largest error over [0, 1] is what its formula allows", "[kernel][power]") {
    for (float q : kShininess) {
        INFO("q = " << q);
        // Linear interpolation between samples h apart errs by at most h^2/8 max|f''|, and
        // f'' = q (q - 1) x^(q-2) <= q (q - 1) for q >= 2; x^1 is a line, which it follows.
        const double h = 1.0 / PHONGCL_POWER_TABLE_INTERVALS;
        const double table = largest_power_error(PowerApproximation::table, q);
        if (q >= 2.0f) {
            CHECK(table <= h * h / 8.0 * q * (q - 1.0));
            CHECK(table >= 1e-3 * h * h / 8.0 * q * (q - 1.0));
        } else {
            CHECK(table <= 1e-7);
        }
        // A relative error r in log2 x moves x^q by at most r/e; with exp2's own 2.8e-6.
        CHECK(largest_power_error(PowerApproximation::exp2_log2, q) <= 7.4e-6 / std::exp(1.0) + 2.9e-6);
        // Schlick's x / (q - q x + x) is x itself at q = 1 and strays as q grows.
        const double schlick = largest_power_error(PowerApproximation::schlick, q);
        if (q == 1.0f) CHECK(schlick <= 1e-15);
        else CHECK(schlick >= 0.01);
        CHECK(largest_power_error(PowerApproximation::exact, q) == 0.0);
    }
    // Worked by hand: at x = 1/2, q = 2, Schlick gives 0.5 / (2 - 1 + 0.5) = 1/3 against 1/4.
    CHECK(approximate_power(PowerApproximation::schlick, 0.5, 2.0) == Approx(1.0 / 3.0).epsilon(1e-15));
    // The table at a sample is the sample: x = 51/255 = 0.2, q = 2 gives 0.04.
    CHECK(approximate_power(PowerApproximation::table, 51.0 / 255.0, 2.0) == Approx(0.04).epsilon(1e-7));
}

TEST_CASE("Each approximate kernel computes its own formula for the highlight's power, and strays from x^q as "
          "far as the formula does",
          "[kernel][power]") {
    // Three materials across neighbouring pixels, so each work-item reads three tables.
    for (const std::vector<float>& shininess : {std::vector<float>{1.0f}, std::vector<float>{32.0f},
                                                std::vector<float>{8.0f, 96.078431f, 300.0f}}) {
        const PowerProbe probe = power_probe(shininess, 4099);
        for (const auto& [variant, approximation] : kApproximateVariants) {
            INFO(kernel_variant_name(variant) << ", shininess " << shininess.front() << " (" << shininess.size()
                                              << " materials)");
            const ShadedImage image = shade(variant, probe.gbuffer, probe.inputs);
            std::vector<double> formula_gap(shininess.size()), exact_gap(shininess.size());
            for (std::size_t i = 0; i < probe.x.size(); ++i) {
                const std::size_t material = i % shininess.size();
                const double q = shininess[material];
                const double got = image.unclamped_red[i];
                // The kernel's x differs from the double one by a few float roundings, which
                // the power multiplies by its slope, at most q.
                const double slack = 8.0 * 0x1p-24 * std::max(q, 1.0) + 0x1p-20;
                formula_gap[material] =
                    std::max(formula_gap[material],
                             std::abs(got - approximate_power(approximation, probe.x[i], q)) - slack);
                exact_gap[material] = std::max(exact_gap[material], std::abs(got - std::pow(probe.x[i], q)));
            }
            for (std::size_t m = 0; m < shininess.size(); ++m) {
                INFO("q = " << shininess[m]);
                CHECK(formula_gap[m] <= 0.0);
                const double bound = largest_power_error(approximation, shininess[m]);
                const double slack = 8.0 * 0x1p-24 * std::max(double(shininess[m]), 1.0) + 0x1p-20;
                CHECK(exact_gap[m] <= bound + slack);
                // The sweep is dense enough to find most of the formula's largest error.
                if (bound > 1e-3) CHECK(exact_gap[m] >= 0.5 * bound);
            }
        }
    }
}

TEST_CASE("The approximate kernels stay within their power's error bound of the reference on random scenes",
          "[kernel][power][slow]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    std::uint64_t case_seed = seed;
    for (const auto& [variant, approximation] : kApproximateVariants) {
        ClShader shader(test_runtime(), options_for_variant(variant));
        for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn})
            for (bool local_viewer : {false, true}) {
                RandomSceneSpec spec;
                spec.light_count = 8;
                spec.specular_model = model;
                spec.local_viewer = local_viewer;
                spec.shininess = kShininess;
                spec.attenuation = false;  // att = 1, so a light adds at most Is ks to a channel
                spec.depth_cue = local_viewer;
                INFO(kernel_variant_name(variant) << (model == SpecularModel::phong ? " phong" : " blinn")
                                                  << (local_viewer ? " local" : " infinite") << ", case seed "
                                                  << case_seed);
                Rng rng(case_seed++);
                const GBuffer gbuffer = random_gbuffer(97, 61, rng, std::uint32_t(spec.shininess.size()));
                const ShadingInputs inputs = random_inputs(spec, rng);
                // Each light's highlight is off by at most bound(q) times its Is ks (spot
                // factors <= 1); clamping and depth cueing only shrink differences.
                double worst_power_error = 0.0;
                for (float q : spec.shininess)
                    worst_power_error = std::max(worst_power_error, largest_power_error(approximation, q));
                double specular_light = 0.0;
                for (const Light& light : inputs.lights)
                    specular_light += std::max({light.specular.r, light.specular.g, light.specular.b});
                double largest_ks = 0.0;
                for (const Material& m : inputs.materials)
                    largest_ks = std::max({largest_ks, double(m.specular.r), double(m.specular.g), double(m.specular.b)});
                // Half a percent over the double scan's bound: its grid can miss the peak by a hair.
                const double tolerance = 1.005 * worst_power_error * specular_light * largest_ks + kTolerance;
                const ImageDifference diff = against_reference(shader, gbuffer, inputs, tolerance);
                CHECK(diff.non_finite == 0);
                CHECK(diff.max_color <= tolerance);
            }
    }
}

TEST_CASE("Fast math stays within the exact kernel's tolerance of the reference", "[kernel][power]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    std::uint64_t case_seed = seed;
    ClShader shader(test_runtime(), options_for_variant(KernelVariant::fast_math));
    ImageDifference total;
    for (LightKind kind : {LightKind::directional, LightKind::point, LightKind::spot, LightKind::mixed})
        for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn}) {
            RandomSceneSpec spec;
            spec.kind = kind;
            spec.specular_model = model;
            spec.local_viewer = model == SpecularModel::blinn;
            spec.depth_cue = kind == LightKind::point;
            INFO(light_kind_name(kind) << (model == SpecularModel::phong ? " phong" : " blinn") << ", case seed "
                                       << case_seed);
            Rng rng(case_seed++);
            const GBuffer gbuffer = random_gbuffer(131, 93, rng, std::uint32_t(spec.shininess.size()));
            const ShadingInputs inputs = random_inputs(spec, rng);
            const ImageDifference diff = against_reference(shader, gbuffer, inputs, kTolerance);
            CHECK(diff.non_finite == 0);
            CHECK(diff.max_color <= kTolerance);
            CHECK(diff.rgba8_off_by_more == 0);
            total += diff;
        }
    INFO("pixels compared " << total.pixels << ", off by one LSB " << total.rgba8_off_by_one << " (of "
                            << total.rgba8_off_by_one_colors << " distinct colors)");
    CHECK(double(total.rgba8_off_by_one_colors) <= 1e-4 * double(total.pixels));
}
