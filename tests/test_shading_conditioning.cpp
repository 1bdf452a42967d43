// Tests, shading: the conditioning estimate leaves out exactly the pixels it should.
#include "shading_conditioning.h"
#include "shading_test_support.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace phongcl;
using namespace phongcl::test;

namespace {

constexpr double kThreshold = kTolerance / 2.0;

ShadingInputs one_light(glm::vec4 position, SpecularModel model) {
    ShadingInputs inputs;
    Material m;
    m.specular = glm::vec3(0.5f);
    m.shininess = 0.0f;  // a highlight of full strength wherever f lets it through
    inputs.materials = {m};
    Light light;
    light.position = position;
    inputs.lights = {light};
    inputs.light_model.specular_model = model;
    return inputs;
}

bool flagged(const ShadingInputs& inputs, glm::vec3 pos, glm::vec3 normal) {
    return ill_conditioned_pixels(gbuffer_of({{pos, normal}}), inputs, kThreshold)[0] != 0;
}

}  // namespace

TEST_CASE("A light grazing the surface is ill-conditioned where the highlight would switch off", "[shading]") {
    const ShadingInputs inputs = one_light({1, 0, 0, 0}, SpecularModel::phong);
    CHECK(flagged(inputs, {0, 0, -2}, {float(kDirectionError), 0, 1}));   // N.L just above 0
    CHECK(flagged(inputs, {0, 0, -2}, {-float(kDirectionError), 0, 1}));  // just below
    CHECK_FALSE(flagged(inputs, {0, 0, -2}, {0.001f, 0, 1}));
    CHECK_FALSE(flagged(inputs, {0, 0, -2}, {1, 0, 1}));
}

TEST_CASE("At shininess 0 the highlight switches with N.L even where R.V or N.H is far below 0", "[shading]") {
    // L = normalize(1,0,1) and V = (0,0,1): a normal about perpendicular to L turns R and H
    // away from V (s near -0.7 for Phong, -0.4 for Blinn), yet max(s, 0)^0 = 1, so the whole
    // highlight still comes and goes with the sign of N.L.
    for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn}) {
        const ShadingInputs inputs = one_light({1, 0, 1, 0}, model);
        CHECK(flagged(inputs, {0, 0, -2}, {-1, 0, 1.0000004f}));  // N.L about 2e-7
        CHECK(flagged(inputs, {0, 0, -2}, {-1, 0, 0.9999996f}));  // just below 0
        CHECK_FALSE(flagged(inputs, {0, 0, -2}, {-1, 0, 1.01f}));
    }
}

TEST_CASE("Blinn's L near -V is ill-conditioned, Phong's is not", "[shading]") {
    // The light (almost) straight behind the point as the eye sees it, V = (0,0,1): it lights
    // a normal facing away from the viewer. Exactly behind, H is undefined; 0.02 rad off,
    // H = normalize(L + V) turns 100 times as far as L or V do, and with N 0.1 rad from H,
    // where s^64 is steep, that moves the highlight by far more than the threshold.
    ShadingInputs exact = one_light({0, 0, -1, 0}, SpecularModel::blinn);
    exact.materials[0].shininess = 64.0f;
    CHECK(flagged(exact, {0, 0, -2}, {0, 1, -0.1f}));
    const glm::vec3 l = glm::normalize(glm::vec3(0, 0.02f, -1));
    const glm::vec3 h = glm::normalize(l + glm::vec3(0, 0, 1));
    const glm::vec3 n = glm::normalize(h + 0.1f * glm::vec3(0, 0, -1));
    ShadingInputs near = one_light(glm::vec4(l, 0), SpecularModel::blinn);
    near.materials[0].shininess = 64.0f;
    CHECK(flagged(near, {0, 0, -2}, n));
    ShadingInputs blinn = one_light({0, 1, -1, 0}, SpecularModel::blinn);
    blinn.materials[0].shininess = 64.0f;
    CHECK_FALSE(flagged(blinn, {0, 0, -2}, {0, 1, 0}));
    ShadingInputs phong = one_light({0, 0, -1, 0}, SpecularModel::phong);
    phong.materials[0].shininess = 64.0f;
    CHECK_FALSE(flagged(phong, {0, 0, -2}, {0, 0, -1}));
}

TEST_CASE("A pixel at a spot's cone edge is ill-conditioned, one well inside is not", "[shading]") {
    ShadingInputs inputs = one_light({0, 0, 0, 1}, SpecularModel::phong);
    inputs.lights[0].spot_direction = {0, 0, -1};
    inputs.lights[0].spot_cutoff = 60.0f;  // the edge at -L.S = 1/2
    auto at = [&](double minus_l_dot_s) {
        const double sine = std::sqrt(1.0 - minus_l_dot_s * minus_l_dot_s);
        const glm::vec3 p(float(sine), 0.0f, float(-minus_l_dot_s));
        return flagged(inputs, p, -p);
    };
    CHECK(at(0.5));
    CHECK_FALSE(at(0.5 + 1e-3));
    CHECK_FALSE(at(0.9));
}

TEST_CASE("A high power near its peak is well-conditioned, a power below 1 at its base is not", "[shading]") {
    ShadingInputs inputs = one_light({0, 0, 1, 0}, SpecularModel::phong);
    inputs.materials[0].shininess = 300.0f;
    const float a = float(1.0 / std::sqrt(300.0));  // where q*s^(q-1)*sin is largest
    CHECK_FALSE(flagged(inputs, {0, 0, -2}, {0, 0, 1}));
    CHECK_FALSE(flagged(inputs, {0, 0, -2}, {std::sin(a / 2), 0, std::cos(a / 2)}));
    inputs.materials[0].shininess = 0.5f;
    // N at 45° to L = V = (0,0,1) reflects L to R = (1,0,0): R.V = 0, where s^0.5 has an
    // infinite slope. At 22.5° R.V = cos 45° and the slope is gentle.
    CHECK(flagged(inputs, {0, 0, -2}, {std::sin(float(M_PI) / 4), 0, std::cos(float(M_PI) / 4)}));
    CHECK_FALSE(flagged(inputs, {0, 0, -2}, {std::sin(float(M_PI) / 8), 0, std::cos(float(M_PI) / 8)}));
}
