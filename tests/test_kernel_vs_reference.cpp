// Tests, shading: every OpenCL kernel against the double reference on random G-buffers.
#include "support/test_runtime.h"
#include "shading/cl_shader.h"
#include "shading_test_support.h"

#include <catch2/catch.hpp>

#include <sstream>

using namespace phongcl;
using namespace phongcl::test;

namespace {

std::string describe(const RandomSceneSpec& spec) {
    std::ostringstream out;
    out << spec.light_count << " " << light_kind_name(spec.kind) << " lights, "
        << (spec.specular_model == SpecularModel::phong ? "phong" : "blinn") << ", "
        << (spec.local_viewer ? "local" : "infinite") << " viewer, " << (spec.attenuation ? "" : "no ")
        << "attenuation, " << (spec.depth_cue ? "" : "no ") << "depth cue, spot exponents to "
        << spec.max_spot_exponent << (spec.integer_spot_exponents ? "" : " (fractional)") << ", shininess";
    for (float q : spec.shininess) out << " " << q;
    return out.str();
}

// One random comparison: the checks that hold for every configuration on its own. The
// 8-bit share and the share of pixels skipped as ill-conditioned are checked by the
// caller over all its configurations together, since 0.01% of one small image is 0 pixels.
ImageDifference check_random_case(Shader& shader, const RandomSceneSpec& spec, std::uint64_t seed, int width,
                                  int height, double tolerance) {
    INFO(describe(spec) << ", " << width << "x" << height << ", case seed " << seed);
    Rng rng(seed);
    const GBuffer gbuffer = random_gbuffer(width, height, rng, std::uint32_t(spec.shininess.size()));
    const ShadingInputs inputs = random_inputs(spec, rng);
    const ImageDifference diff = against_reference(shader, gbuffer, inputs, tolerance);
    CHECK(diff.non_finite == 0);
    CHECK(diff.max_color <= tolerance);
    CHECK(diff.max_unclamped_relative <= tolerance);
    CHECK(diff.rgba8_off_by_more == 0);
    return diff;
}

void check_pooled(const ImageDifference& total, double max_skipped_share) {
    INFO("pixels compared " << total.pixels << ", off by one LSB " << total.rgba8_off_by_one << " (of "
                            << total.rgba8_off_by_one_colors << " distinct colors), skipped " << total.skipped);
    CHECK(total.pixels > 0);
    CHECK(double(total.rgba8_off_by_one_colors) <= 1e-4 * double(total.pixels));
    CHECK(double(total.skipped) <= max_skipped_share * double(total.pixels + total.skipped));
}

// Every kind, both specular models, both viewers; attenuation and depth cue alternate.
std::vector<RandomSceneSpec> every_configuration(int light_count) {
    std::vector<RandomSceneSpec> specs;
    for (LightKind kind : {LightKind::directional, LightKind::point, LightKind::spot, LightKind::mixed})
        for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn})
            for (bool local_viewer : {false, true}) {
                RandomSceneSpec spec;
                spec.light_count = light_count;
                spec.kind = kind;
                spec.specular_model = model;
                spec.local_viewer = local_viewer;
                spec.attenuation = specs.size() % 3 != 0;
                spec.depth_cue = specs.size() % 2 == 0;
                spec.max_spot_exponent = specs.size() % 4 < 2 ? 128 : 32;
                specs.push_back(spec);
            }
    return specs;
}

}  // namespace

TEST_CASE("The exact kernel matches the reference with 1, 8 and 100 lights of every kind, both specular models "
          "and both viewers",
          "[kernel][slow]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    ClShader kernel(test_runtime());
    std::uint64_t case_seed = seed;
    for (int light_count : {1, 8, 100}) {
        ImageDifference total;
        const int width = 131, height = 93;  // 16 divides neither
        for (const RandomSceneSpec& spec : every_configuration(light_count))
            total += check_random_case(kernel, spec, case_seed++, width, height, kTolerance);
        check_pooled(total, 0.01);
    }
}

TEST_CASE("The exact kernel stays within 2^-12 of the reference with 10,000 lights", "[kernel][slow]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    ClShader kernel(test_runtime());
    ImageDifference total;
    std::uint64_t case_seed = seed;
    for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn})
        for (bool local_viewer : {false, true}) {
            RandomSceneSpec spec;
            spec.light_count = 10000;
            spec.specular_model = model;
            spec.local_viewer = local_viewer;
            spec.depth_cue = local_viewer;
            total += check_random_case(kernel, spec, case_seed++, 32, 32, kTolerance10000Lights);
        }
    // 0.01% of 4096 pixels is no pixel: the bound here is 0.1%. Summing 10,000 terms in float
    // moves about one pixel in 8,000 across an 8-bit rounding boundary (measured over 16 seeds).
    INFO("pixels compared " << total.pixels << ", off by one LSB " << total.rgba8_off_by_one << " (of "
                            << total.rgba8_off_by_one_colors << " distinct colors), skipped " << total.skipped);
    CHECK(double(total.rgba8_off_by_one_colors) <= 1e-3 * double(total.pixels));
    CHECK(double(total.skipped) <= 0.01 * double(total.pixels + total.skipped));
}

TEST_CASE("The exact kernel matches the reference for shininess 0, 1, 32, 128 and 300 each on its own",
          "[kernel]") {
    // One material per scene makes q a compile-time constant: direct powers up to 32, powers
    // on 1 - x above, both by repeated squaring.
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    ClShader kernel(test_runtime());
    ImageDifference total;
    std::uint64_t case_seed = seed;
    // Each q with one model and viewer and the highest two with both, so the suite builds
    // seven programs rather than twenty.
    const struct {
        float q;
        SpecularModel model;
        bool local_viewer;
    } cases[] = {{0.0f, SpecularModel::phong, false},  {1.0f, SpecularModel::blinn, true},
                 {32.0f, SpecularModel::phong, true},  {32.0f, SpecularModel::blinn, false},
                 {128.0f, SpecularModel::blinn, true}, {300.0f, SpecularModel::phong, false},
                 {300.0f, SpecularModel::blinn, true}};
    for (const auto& c : cases) {
        RandomSceneSpec spec;
        spec.shininess = {c.q};
        spec.specular_model = c.model;
        spec.local_viewer = c.local_viewer;
        total += check_random_case(kernel, spec, case_seed++, 161, 93, kTolerance);  // 7 cases, > 100,000 pixels
        INFO(kernel.last_build_options());
        CHECK(kernel.last_build_options().find("-DPHONGCL_SHININESS=" + std::to_string(int(c.q))) !=
              std::string::npos);
    }
    check_pooled(total, 0.01);
}

TEST_CASE("The exact kernel matches the reference with fractional shininess and spot exponents", "[kernel][slow]") {
    // Not integers: the slow pow and exp/log1p paths, below and above the exponent 32 split.
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    ClShader kernel(test_runtime());
    ImageDifference total;
    std::uint64_t case_seed = seed;
    for (std::vector<float> shininess : {std::vector<float>{0.5f, 7.25f, 20.5f}, std::vector<float>{0.5f, 77.7f, 300.5f}})
        for (int max_spot_exponent : {32, 128})
            for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn}) {
                RandomSceneSpec spec;
                spec.kind = LightKind::spot;
                spec.shininess = shininess;
                spec.max_spot_exponent = max_spot_exponent;
                spec.integer_spot_exponents = false;
                spec.specular_model = model;
                spec.local_viewer = max_spot_exponent == 32;
                total += check_random_case(kernel, spec, case_seed++, 161, 93, kTolerance);
            }
    check_pooled(total, 0.01);
}

TEST_CASE("The unspecialized exact kernel matches the reference", "[kernel]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    ClShaderOptions options;
    options.specialize = false;
    ClShader kernel(test_runtime(), options);
    ImageDifference total;
    std::uint64_t case_seed = seed;
    for (const RandomSceneSpec& spec : every_configuration(8))
        total += check_random_case(kernel, spec, case_seed++, 131, 93, kTolerance);
    check_pooled(total, 0.01);
}

TEST_CASE("The per-pixel baseline kernel matches the reference for exponents up to 32", "[kernel]") {
    // Its float pow carries q*2^-24 of rounding from its base, so above 32 it is outside the
    // tolerance by design: it is the benchmarks' starting point, not a method to render with.
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    ClShader kernel(test_runtime(), options_for_variant(KernelVariant::per_pixel));
    ImageDifference total;
    std::uint64_t case_seed = seed;
    for (RandomSceneSpec spec : every_configuration(8)) {
        spec.shininess = {0.0f, 1.0f, 7.5f, 32.0f};
        spec.max_spot_exponent = 32;
        total += check_random_case(kernel, spec, case_seed++, 131, 93, kTolerance);
    }
    check_pooled(total, 0.01);
}

TEST_CASE("The exact kernel handles every pixel count, including ones 16 does not divide", "[kernel]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    ClShader kernel(test_runtime());
    std::uint64_t case_seed = seed;
    for (int width : {1, 2, 15, 16, 17, 31, 33, 100}) {
        RandomSceneSpec spec;
        check_random_case(kernel, spec, case_seed++, width, 1, kTolerance);
        check_random_case(kernel, spec, case_seed++, width, 3, kTolerance);
    }
}
