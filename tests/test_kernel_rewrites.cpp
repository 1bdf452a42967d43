// Tests, shading: each rewrite of the equation the host does for the kernels, checked on its
// own against the form of the equation it replaces, and the kernels' argument contract.
#include "cl/runtime.h"
#include "support/test_runtime.h"
#include "kernels/phongcl_shared.h"
#include "shading/kernel_plan.h"
#include "shading/kernel_variants.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <set>

using namespace phongcl;

namespace {

Light directional_spot(glm::vec3 toward_light, glm::vec3 spot_direction, float cutoff, float exponent) {
    Light light;
    light.position = glm::vec4(toward_light, 0.0f);
    light.spot_direction = spot_direction;
    light.spot_cutoff = cutoff;
    light.spot_exponent = exponent;
    return light;
}

// The depth cue as the lecture writes it, with z0 = 1 at the near plane and 0 at the far one.
double depth_cue_direct(const DepthCue& cue, double near, double far, double pos_z) {
    const double z0 = (far + pos_z) / (far - near);
    const double s0 = cue.sb + (z0 - cue.zb) * (double(cue.sf) - cue.sb) / (double(cue.zf) - cue.zb);
    return std::clamp(s0, double(std::min(cue.sb, cue.sf)), double(std::max(cue.sb, cue.sf)));
}

}  // namespace

TEST_CASE("directional_spot_factor is the spot factor of the light's one direction", "[rewrites]") {
    // L = +z; a spot pointing 30 degrees away from -z: -L.S = cos 30, squared = 0.75.
    const double a = 30.0 * M_PI / 180.0;
    const glm::vec3 tilted(float(std::sin(a)), 0.0f, float(-std::cos(a)));
    CHECK(directional_spot_factor(directional_spot({0, 0, 1}, tilted, 45.0f, 2.0f)) == Approx(0.75).epsilon(1e-6));
    // Outside a 20-degree cone: 0. A cutoff of 180 is no spot: 1 whatever the direction.
    CHECK(directional_spot_factor(directional_spot({0, 0, 1}, tilted, 20.0f, 2.0f)) == 0.0);
    CHECK(directional_spot_factor(directional_spot({0, 0, 1}, {1, 0, 0}, 180.0f, 2.0f)) == 1.0);
    // Exponent 0 inside the cone: 1; the length of L and S does not matter.
    CHECK(directional_spot_factor(directional_spot({0, 0, 7}, tilted * 3.0f, 45.0f, 0.0f)) == Approx(1.0));
}

TEST_CASE("folded_ambient adds exactly the lights whose att*spot the kernel treats as constant", "[rewrites]") {
    ShadingInputs inputs;
    inputs.light_model.ambient = {0.1f, 0.2f, 0.3f};
    const double a = 30.0 * M_PI / 180.0;
    Light sun = directional_spot({0, 0, 1}, {float(std::sin(a)), 0.0f, float(-std::cos(a))}, 45.0f, 2.0f);
    sun.ambient = {0.4f, 0.0f, 0.0f};  // times its spot factor 0.75
    Light point;
    point.position = {0, 1, 0, 1};
    point.ambient = {0.0f, 0.5f, 0.0f};
    Light spot = point;
    spot.spot_cutoff = 30.0f;
    spot.ambient = {0.0f, 0.0f, 0.25f};  // a spot's att*spot varies: never folded
    inputs.lights = {sun, point, spot};

    const glm::dvec3 without_points = folded_ambient(inputs, false);
    CHECK(without_points.r == Approx(0.1 + 0.75 * 0.4).epsilon(1e-6));
    CHECK(without_points.g == Approx(0.2).epsilon(1e-6));
    CHECK(without_points.b == Approx(0.3).epsilon(1e-6));
    const glm::dvec3 with_points = folded_ambient(inputs, true);
    CHECK(with_points.g == Approx(0.2 + 0.5).epsilon(1e-6));
    CHECK(with_points.b == Approx(0.3).epsilon(1e-6));
}

TEST_CASE("plan_shading_kernel folds point lights' ambient only when it compiles no attenuation", "[rewrites]") {
    ShadingInputs inputs;
    Light point;
    point.position = {0, 1, 0, 1};
    point.ambient = {0.5f, 0.5f, 0.5f};
    inputs.lights = {point};
    const KernelPlan plain = plan_shading_kernel(inputs, ShadeRequest{}, ClShaderOptions{}, 64 * 1024);
    // GL's light-model ambient 0.2 plus the light's 0.5: att = 1 with GL's default kc = 1.
    CHECK(plain.parameters.folded_ambient.s[0] == Approx(0.7f));
    inputs.lights[0].quadratic_attenuation = 0.5f;
    const KernelPlan attenuated = plan_shading_kernel(inputs, ShadeRequest{}, ClShaderOptions{}, 64 * 1024);
    CHECK(attenuated.parameters.folded_ambient.s[0] == Approx(0.2f));
    CHECK(attenuated.parameters.global_ambient.s[0] == Approx(0.2f));
}

TEST_CASE("depth_cue_as_affine gives the lecture's s0 at every depth, clamped", "[rewrites]") {
    DepthCue cue;
    cue.zf = 1.0f;
    cue.zb = 0.0f;
    cue.sf = 1.0f;
    cue.sb = 0.1f;
    const double near = 1.0, far = 11.0;
    const glm::dvec4 affine = depth_cue_as_affine(cue, near, far);
    auto s0 = [&](double z) { return std::clamp(affine.x + affine.y * z, affine.z, affine.w); };
    // Worked by hand: at pos_z = -6, z0 = 5/10 = 0.5 and s0 = 0.1 + 0.5 * 0.9 = 0.55.
    CHECK(s0(-6.0) == Approx(0.55).epsilon(1e-7));  // sb = 0.1f is a float
    CHECK(s0(-1.0) == Approx(1.0).epsilon(1e-12));   // near plane: sf
    CHECK(s0(-11.0) == Approx(0.1).epsilon(1e-7));  // far plane: sb
    // A narrower band and reversed factors: the clamp holds s0 between sf and sb.
    cue.zf = 0.8f;
    cue.zb = 0.3f;
    cue.sf = 0.2f;
    cue.sb = 0.9f;
    const glm::dvec4 reversed = depth_cue_as_affine(cue, near, far);
    for (double z = -1.0; z >= -11.0; z -= 0.37)
        CHECK(std::clamp(reversed.x + reversed.y * z, reversed.z, reversed.w) ==
              Approx(depth_cue_direct(cue, near, far, z)).epsilon(1e-12));
    CHECK(depth_cue_as_affine(std::nullopt, near, far) == glm::dvec4(1.0, 0.0, 1.0, 1.0));
}

TEST_CASE("every variant has one row and a name that reads back", "[rewrites]") {
    std::set<std::string> names;
    for (KernelVariant v : all_kernel_variants()) {
        CHECK(kernel_variant_from_name(kernel_variant_name(v)) == v);
        names.insert(kernel_variant_name(v));
        CHECK(kernel_variant_help().find(kernel_variant_name(v)) != std::string::npos);
    }
    CHECK(names.size() == kernel_variant_table().size());
    CHECK_THROWS_AS(kernel_variant_from_name("nonesuch"), std::invalid_argument);
}

TEST_CASE("every shading kernel takes the argument list of phongcl_shared.h", "[rewrites][opencl]") {
    ClRuntime& runtime = test_runtime();
    std::set<std::string> files;
    for (const KernelVariantRow& row : kernel_variant_table()) {
        if (!files.insert(row.kernel_file).second) continue;
        cl::Kernel kernel(runtime.program(row.kernel_file, "-cl-std=CL1.2"), row.kernel_name);
        INFO(row.kernel_file);
        CHECK(kernel.getInfo<CL_KERNEL_NUM_ARGS>() == cl_uint(PHONGCL_ARG_COUNT));
    }
}
