// Tests, shading: what the OpenCL shader compiles for a scene, what it reuses, how it quantizes.
#include "support/test_runtime.h"
#include "shading/cl_shader.h"
#include "shading/kernel_plan.h"
#include "shading_test_support.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace phongcl;
using namespace phongcl::test;

namespace {

bool defines(const std::string& options, const std::string& name) {
    // Whole option only: -DPHONGCL_SPOT must not match -DPHONGCL_SPOT_T.
    const std::string padded = options + " ";
    return padded.find(" -D" + name + " ") != std::string::npos || padded.find(" -D" + name + "=") != std::string::npos;
}

std::string options_for(const ShadingInputs& inputs, ShadeRequest request = {}) {
    return plan_shading_kernel(inputs, request, ClShaderOptions{}, 64 * 1024).build_options;
}

Light directional() {
    Light light;
    light.position = {0, 0, 1, 0};
    return light;
}

Light point(float kc = 1.0f, float kl = 0.0f, float kq = 0.0f) {
    Light light;
    light.position = {1, 2, 3, 1};
    light.constant_attenuation = kc;
    light.linear_attenuation = kl;
    light.quadratic_attenuation = kq;
    return light;
}

Light spot(float exponent) {
    Light light = point();
    light.spot_cutoff = 45.0f;
    light.spot_exponent = exponent;
    return light;
}

Material shiny(float q) {
    Material m;
    m.specular = glm::vec3(0.5f);
    m.shininess = q;
    return m;
}

}  // namespace

TEST_CASE("The kernel is compiled for what the scene uses and no more", "[kernel]") {
    ShadingInputs inputs;
    inputs.materials = {shiny(32.0f)};

    SECTION("only directional lights: no positional loops, no attenuation") {
        inputs.lights = {directional(), directional()};
        const std::string o = options_for(inputs);
        CHECK(defines(o, "PHONGCL_DIRECTIONAL"));
        CHECK_FALSE(defines(o, "PHONGCL_POINT"));
        CHECK_FALSE(defines(o, "PHONGCL_SPOT"));
        CHECK_FALSE(defines(o, "PHONGCL_ATTENUATION"));
    }
    SECTION("point lights without attenuation coefficients: no attenuation code") {
        inputs.lights = {point()};
        const std::string o = options_for(inputs);
        CHECK(defines(o, "PHONGCL_POINT"));
        CHECK_FALSE(defines(o, "PHONGCL_ATTENUATION"));
        CHECK_FALSE(defines(o, "PHONGCL_SPOT"));
    }
    SECTION("quadratic attenuation only: no distance, linear attenuation: the distance") {
        inputs.lights = {point(1.0f, 0.0f, 0.5f)};
        CHECK(defines(options_for(inputs), "PHONGCL_ATTENUATION"));
        CHECK_FALSE(defines(options_for(inputs), "PHONGCL_LINEAR_ATTENUATION"));
        inputs.lights = {point(1.0f, 0.5f, 0.0f)};
        CHECK(defines(options_for(inputs), "PHONGCL_LINEAR_ATTENUATION"));
    }
    SECTION("spot lights: spot code, exponents 0 a constant, others a bit count, fractions pow") {
        inputs.lights = {spot(0.0f), spot(0.0f)};
        std::string o = options_for(inputs);
        CHECK(defines(o, "PHONGCL_SPOT"));
        CHECK(o.find("-DPHONGCL_SPOT_EXPONENT=0") != std::string::npos);
        inputs.lights = {spot(8.0f), spot(8.0f)};
        o = options_for(inputs);
        CHECK(o.find("-DPHONGCL_SPOT_EXPONENT_BITS=4") != std::string::npos);
        CHECK_FALSE(defines(o, "PHONGCL_SPOT_T"));
        inputs.lights = {spot(8.0f), spot(100.0f)};
        o = options_for(inputs);
        CHECK(o.find("-DPHONGCL_SPOT_EXPONENT_BITS=8") != std::string::npos);
        CHECK(defines(o, "PHONGCL_SPOT_T"));
        inputs.lights = {spot(8.5f)};
        o = options_for(inputs);
        CHECK_FALSE(defines(o, "PHONGCL_SPOT_EXPONENT"));
        CHECK_FALSE(defines(o, "PHONGCL_SPOT_EXPONENT_BITS"));
    }
    SECTION("a directional light with a cone is folded on the host: no spot code") {
        Light cone = directional();
        cone.spot_cutoff = 30.0f;
        inputs.lights = {cone};
        CHECK_FALSE(defines(options_for(inputs), "PHONGCL_SPOT"));
    }
    SECTION("shininess: one integer a constant, several a bit count, a fraction pow; above 32 on t = 1 - x") {
        inputs.lights = {directional()};
        CHECK(options_for(inputs).find("-DPHONGCL_SHININESS=32") != std::string::npos);
        CHECK_FALSE(defines(options_for(inputs), "PHONGCL_SPECULAR_T"));
        inputs.materials = {shiny(32.0f), shiny(300.0f)};
        CHECK(options_for(inputs).find("-DPHONGCL_SHININESS_BITS=10") != std::string::npos);
        CHECK(defines(options_for(inputs), "PHONGCL_SPECULAR_T"));
        inputs.materials = {shiny(2.5f)};
        CHECK_FALSE(defines(options_for(inputs), "PHONGCL_SHININESS"));
        CHECK_FALSE(defines(options_for(inputs), "PHONGCL_SHININESS_BITS"));
    }
    SECTION("no specular anywhere: no highlight code") {
        inputs.lights = {directional()};
        inputs.materials = {Material{}};  // GL's default specular is black
        CHECK_FALSE(defines(options_for(inputs), "PHONGCL_SPECULAR"));
    }
    SECTION("depth cue, specular model and viewer appear only when asked for") {
        inputs.lights = {directional()};
        std::string o = options_for(inputs);
        CHECK_FALSE(defines(o, "PHONGCL_DEPTH_CUE"));
        CHECK_FALSE(defines(o, "PHONGCL_BLINN"));
        CHECK_FALSE(defines(o, "PHONGCL_LOCAL_VIEWER"));
        inputs.depth_cue = DepthCue{};
        inputs.light_model.specular_model = SpecularModel::blinn;
        inputs.light_model.local_viewer = true;
        o = options_for(inputs);
        CHECK(defines(o, "PHONGCL_DEPTH_CUE"));
        CHECK(defines(o, "PHONGCL_BLINN"));
        CHECK(defines(o, "PHONGCL_LOCAL_VIEWER"));
    }
    SECTION("only the requested outputs are written") {
        inputs.lights = {directional()};
        const std::string o = options_for(inputs, ShadeRequest{false, true, false});
        CHECK_FALSE(defines(o, "PHONGCL_WRITE_COLOR"));
        CHECK(defines(o, "PHONGCL_WRITE_UNCLAMPED"));
        CHECK_FALSE(defines(o, "PHONGCL_WRITE_RGBA8"));
    }
    SECTION("denormals are flushed") {
        inputs.lights = {directional()};
        CHECK(options_for(inputs).find("-cl-denorms-are-zero") != std::string::npos);
    }
}

TEST_CASE("White or gray highlights are summed in one channel, and the image is still the reference's", "[kernel]") {
    ShadingInputs inputs;
    inputs.materials = {shiny(32.0f)};
    Light white = point(1.0f, 0.1f, 0.02f), coloured = point();
    white.specular = glm::vec3(0.7f);
    coloured.specular = glm::vec3(0.7f, 0.7f, 0.6f);
    Light cone = directional();  // folded on the host: its specular is scaled, still gray
    cone.spot_cutoff = 30.0f;
    cone.spot_exponent = 3.0f;
    cone.spot_direction = glm::normalize(glm::vec3(0.2f, 0.1f, -1.0f));
    inputs.lights = {white, cone};
    CHECK(defines(options_for(inputs), "PHONGCL_GRAY_SPECULAR"));
    inputs.lights = {white, coloured};
    CHECK_FALSE(defines(options_for(inputs), "PHONGCL_GRAY_SPECULAR"));
    inputs.lights = {white};
    ClShaderOptions unspecialized;
    unspecialized.specialize = false;
    CHECK_FALSE(defines(plan_shading_kernel(inputs, {}, unspecialized, 64 * 1024).build_options,
                        "PHONGCL_GRAY_SPECULAR"));

    // Random scenes with every light's highlight gray: the one-channel sum against the
    // double reference, both models and viewers, every light kind.
    ClShader kernel(test_runtime());
    const std::uint64_t seed = random_seed();
    for (const SpecularModel model : {SpecularModel::phong, SpecularModel::blinn})
        for (const bool local_viewer : {false, true}) {
            RandomSceneSpec spec;
            spec.specular_model = model;
            spec.local_viewer = local_viewer;
            INFO("seed " << seed << (model == SpecularModel::blinn ? ", Blinn" : ", Phong")
                         << (local_viewer ? ", local viewer" : ", infinite viewer"));
            Rng rng(seed);
            const GBuffer gbuffer = random_gbuffer(61, 37, rng, std::uint32_t(spec.shininess.size()));
            ShadingInputs gray_inputs = random_inputs(spec, rng);
            for (Light& light : gray_inputs.lights) light.specular = glm::vec3(light.specular.g);
            const ImageDifference diff = against_reference(kernel, gbuffer, gray_inputs, kTolerance);
            CHECK(defines(kernel.last_build_options(), "PHONGCL_GRAY_SPECULAR"));
            CHECK(diff.non_finite == 0);
            CHECK(diff.max_color <= kTolerance);
            CHECK(diff.max_unclamped_relative <= kTolerance);
            CHECK(diff.rgba8_off_by_more == 0);
        }
}

TEST_CASE("Lights go to constant memory when few and to global memory when many", "[kernel]") {
    ShadingInputs inputs;
    inputs.materials = {shiny(1.0f)};
    inputs.lights.assign(10, point());
    const std::size_t max_constant = 64 * 1024;  // PoCL reports 512 KiB; a GPU often 64 KiB
    KernelPlan plan = plan_shading_kernel(inputs, ShadeRequest{}, ClShaderOptions{}, max_constant);
    CHECK(plan.lights_in_constant);
    CHECK(defines(plan.build_options, "PHONGCL_LIGHTS_IN_CONSTANT"));
    inputs.lights.assign(65536, point());
    plan = plan_shading_kernel(inputs, ShadeRequest{}, ClShaderOptions{}, max_constant);
    CHECK_FALSE(plan.lights_in_constant);
    CHECK_FALSE(defines(plan.build_options, "PHONGCL_LIGHTS_IN_CONSTANT"));
    CHECK(plan.point_count == 65536);
}

TEST_CASE("The host sorts lights by kind and folds the ambient of lights whose att*spot is 1", "[kernel]") {
    ShadingInputs inputs;
    inputs.light_model.ambient = glm::vec3(0.125f);
    inputs.materials = {shiny(1.0f)};
    Light a = spot(2.0f), b = directional(), c = point();
    for (Light* light : {&a, &b, &c}) light->ambient = glm::vec3(0.25f);
    inputs.lights = {a, b, c};
    const KernelPlan plan = plan_shading_kernel(inputs, ShadeRequest{}, ClShaderOptions{}, 64 * 1024);
    CHECK(plan.directional_count == 1);
    CHECK(plan.point_count == 1);
    CHECK(plan.spot_count == 1);
    CHECK(plan.lights[0].position.s[3] == 0.0f);  // directional first
    CHECK(plan.lights[2].spot.s[3] == Approx(std::cos(M_PI / 4)));
    // A + directional + unattenuated point; the spot's ambient varies with its cone.
    CHECK(plan.parameters.folded_ambient.s[0] == Approx(0.125f + 0.25f + 0.25f));
    CHECK(plan.parameters.global_ambient.s[0] == Approx(0.125f));
}

TEST_CASE("A second shade with the same options builds no new program", "[kernel]") {
    ClRuntime& runtime = test_runtime();
    ClShader shader(runtime);
    Rng rng(7);
    RandomSceneSpec spec;
    spec.light_count = 3;
    const GBuffer gbuffer = random_gbuffer(20, 20, rng, std::uint32_t(spec.shininess.size()));
    ShadingInputs inputs = random_inputs(spec, rng);
    ShadedImage image;
    shader.shade(gbuffer, inputs, ShadeRequest{}, image);
    const int built = runtime.programs_built();
    const std::string options = shader.last_build_options();
    // Other light positions and colours, same kinds and exponents: same options.
    for (Light& light : inputs.lights) light.diffuse *= 0.5f;
    shader.shade(gbuffer, inputs, ShadeRequest{}, image);
    CHECK(shader.last_build_options() == options);
    CHECK(runtime.programs_built() == built);
    ClShader another(runtime);
    another.shade(gbuffer, inputs, ShadeRequest{}, image);
    CHECK(runtime.programs_built() == built);
    // A different request is a different program, built once.
    shader.shade(gbuffer, inputs, ShadeRequest{true, true, false}, image);
    CHECK(runtime.programs_built() == built + 1);
    shader.shade(gbuffer, inputs, ShadeRequest{true, true, false}, image);
    CHECK(runtime.programs_built() == built + 1);
}

TEST_CASE("The kernels quantize to 8 bits exactly as quantize_unorm8, at every rounding boundary", "[kernel]") {
    // Emission-only materials make the float color equal the emission exactly; the values
    // sit on and next to each boundary (k + 0.5)/255, where an fma contracting c*255 + 0.5
    // would round differently.
    ShadingInputs inputs;
    inputs.light_model.ambient = glm::vec3(0.0f);
    std::vector<Sample> samples;
    for (int k = 0; k < 255; ++k) {
        const float boundary = (float(k) + 0.5f) / 255.0f;
        float value = boundary;
        for (int step = 0; step < 3; ++step) value = std::nextafter(value, 0.0f);
        for (int step = 0; step < 7; ++step, value = std::nextafter(value, 1.0f)) {
            Material m;
            m.ambient = m.diffuse = glm::vec3(0.0f);
            m.emission = {value, 1.0f - value, float(k) / 255.0f};
            samples.push_back({{0, 0, -1}, {0, 0, 1}, std::uint32_t(inputs.materials.size())});
            inputs.materials.push_back(m);
        }
    }
    const GBuffer gbuffer = gbuffer_of(samples);
    for (KernelVariant variant : all_kernel_variants()) {
        ClShader shader(test_runtime(), options_for_variant(variant));
        ShadedImage image;
        shader.shade(gbuffer, inputs, ShadeRequest{}, image);
        std::size_t mismatches = 0, color_mismatches = 0;
        for (std::size_t i = 0; i < samples.size(); ++i) {
            const glm::vec3 e = inputs.materials[i].emission;
            color_mismatches += image.red[i] != e.r || image.green[i] != e.g || image.blue[i] != e.b;
            mismatches += image.rgba8[i] != pack_rgba8(e.r, e.g, e.b);
        }
        INFO(shader.name());
        CHECK(color_mismatches == 0);
        CHECK(mismatches == 0);
    }
}

TEST_CASE("The shader reports its kernel's device time and its variant's name", "[kernel]") {
    ClShader shader(test_runtime());
    Rng rng(3);
    RandomSceneSpec spec;
    const GBuffer gbuffer = random_gbuffer(64, 64, rng, std::uint32_t(spec.shininess.size()));
    ShadedImage image;
    shader.shade(gbuffer, random_inputs(spec, rng), ShadeRequest{}, image);
    CHECK(shader.last_kernel_seconds() > 0.0);
    CHECK(shader.name() == "opencl-exact");
    CHECK(kernel_variant_from_name("per-pixel") == KernelVariant::per_pixel);
    for (KernelVariant variant : all_kernel_variants())
        CHECK(kernel_variant_from_name(kernel_variant_name(variant)) == variant);
    CHECK_THROWS_AS(kernel_variant_from_name("fastest"), std::invalid_argument);
}

TEST_CASE("Each cheaper variant builds the exact kernel with its one difference", "[kernel][power]") {
    Rng rng(5);
    RandomSceneSpec spec;
    spec.shininess = {32.0f};
    const GBuffer gbuffer = random_gbuffer(32, 8, rng, 1);
    const ShadingInputs inputs = random_inputs(spec, rng);
    const struct {
        KernelVariant variant;
        const char* option;
    } cases[] = {{KernelVariant::fast_math, "-cl-fast-relaxed-math"},
                 {KernelVariant::power_table, "-DPHONGCL_POWER_TABLE"},
                 {KernelVariant::power_exp2_log2, "-DPHONGCL_POWER_EXP2_LOG2"},
                 {KernelVariant::power_schlick, "-DPHONGCL_POWER_SCHLICK"}};
    for (const auto& c : cases) {
        ClShader shader(test_runtime(), options_for_variant(c.variant));
        ShadedImage image;
        shader.shade(gbuffer, inputs, ShadeRequest{}, image);
        const std::string& options = shader.last_build_options();
        INFO(kernel_variant_name(c.variant) << ": " << options);
        CHECK(options.find(c.option) != std::string::npos);
        // An approximate power replaces the exact one, which then has no exponent options.
        const bool approximate = c.variant != KernelVariant::fast_math;
        CHECK((options.find("-DPHONGCL_SHININESS") == std::string::npos) == approximate);
        CHECK(options.find("-DPHONGCL_SPECULAR ") != std::string::npos);
    }
}
