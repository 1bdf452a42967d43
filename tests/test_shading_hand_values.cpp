// Tests, shading: values worked out by hand, checked against the reference and every kernel.
#include "shading/reference_shader.h"
#include "shading_test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace phongcl;
using namespace phongcl::test;

namespace {

// The reference computes in double: it must give the hand value up to double rounding. The
// float kernels (and the reference's float output planes) must give it to within a few
// float roundings.
constexpr double kDoubleMargin = 1e-12;
constexpr double kFloatMargin = 0x1p-20;

const glm::vec3 kFacingViewer{0.0f, 0.0f, 1.0f};

Light directional_light(glm::vec3 toward_light) {
    Light light;
    light.position = glm::vec4(glm::normalize(toward_light), 0.0f);
    light.ambient = light.diffuse = light.specular = glm::vec3(0.0f);
    return light;
}

Light point_light(glm::vec3 position) {
    Light light;
    light.position = glm::vec4(position, 1.0f);
    light.ambient = light.diffuse = light.specular = glm::vec3(0.0f);
    return light;
}

Material material(glm::vec3 ambient, glm::vec3 diffuse, glm::vec3 specular, float shininess,
                  glm::vec3 emission = glm::vec3(0.0f)) {
    Material m;
    m.ambient = ambient;
    m.diffuse = diffuse;
    m.specular = specular;
    m.shininess = shininess;
    m.emission = emission;
    return m;
}

// No global ambient, so a test states every term it expects.
ShadingInputs dark_inputs() {
    ShadingInputs inputs;
    inputs.light_model.ambient = glm::vec3(0.0f);
    return inputs;
}

// The hand values are checked twice: in the quick set by the reference and the kernels a
// render runs (the exact kernel, specialized to each case, and the per-pixel baseline), and
// among the slow sweeps by the other two exact shaders, fast math and the unspecialized
// program, which built 25 of this file's 50 programs. Both have quick tests of their own
// against the reference (test_approximate_kernels.cpp, test_kernel_vs_reference.cpp).
enum class Shaders { quick, others };

std::vector<NamedShader> shaders_of(Shaders which) {
    std::vector<NamedShader> chosen;
    for (NamedShader& s : all_shaders()) {
        const bool other = s.name == "opencl-fast-math" || s.name == "opencl-exact unspecialized";
        if (other == (which == Shaders::others)) chosen.push_back(std::move(s));
    }
    // Every shader of all_shaders() is in one set or the other, under the names above.
    REQUIRE(chosen.size() == (which == Shaders::quick ? all_shaders().size() - 2 : 2u));
    return chosen;
}

// Every shader gives `expected` at pixel i: the reference in double, every shader's color
// plane in float. `unclamped`, when given, is checked the same way on the unclamped planes.
void check_hand_values(Shaders which, const GBuffer& gbuffer, const ShadingInputs& inputs,
                       const std::vector<glm::dvec3>& expected, const std::vector<glm::dvec3>* unclamped = nullptr) {
    for (std::size_t i = 0; i < expected.size(); ++i) {
        INFO("pixel " << i << ", reference in double");
        const ReferencePixel pixel = shade_reference_pixel(gbuffer, i, inputs);
        for (int c = 0; c < 3; ++c) {
            CHECK(pixel.color[c] == Approx(expected[i][c]).margin(kDoubleMargin));
            if (unclamped) CHECK(pixel.unclamped[c] == Approx((*unclamped)[i][c]).margin(kDoubleMargin));
        }
    }
    for (auto& [name, shader] : shaders_of(which)) {
        ShadedImage image;
        shader->shade(gbuffer, inputs, ShadeRequest{true, true, true}, image);
        for (std::size_t i = 0; i < expected.size(); ++i) {
            INFO(name << ", pixel " << i);
            const float color[3] = {image.red[i], image.green[i], image.blue[i]};
            const float before_clamp[3] = {image.unclamped_red[i], image.unclamped_green[i], image.unclamped_blue[i]};
            for (int c = 0; c < 3; ++c) {
                CHECK(color[c] == Approx(expected[i][c]).margin(kFloatMargin));
                if (unclamped) CHECK(before_clamp[c] == Approx((*unclamped)[i][c]).margin(kFloatMargin));
            }
            CHECK(image.rgba8[i] == pack_rgba8(color[0], color[1], color[2]));
        }
    }
}

// Every coefficient below is a dyadic fraction, exact in float, so the reference's double
// arithmetic reproduces the hand sums exactly.
Material head_on_material(float shininess) {
    return material({0.25f, 0.125f, 0.5f}, {0.75f, 0.5f, 0.25f}, {0.5f, 0.25f, 0.375f}, shininess,
                    {0.0625f, 0.125f, 0.03125f});
}

Light with_head_on_colors(Light light) {
    light.ambient = {0.125f, 0.0625f, 0.25f};
    light.diffuse = {0.5f, 0.375f, 0.25f};
    light.specular = {0.25f, 0.375f, 0.125f};
    return light;
}

const glm::vec3 kHeadOnGlobalAmbient{0.125f, 0.25f, 0.0625f};

void head_on(Shaders which) {
    // R: 0.0625 + 0.125*0.25 + 0.125*0.25 + 0.5*0.75 + 0.25*0.5 = 0.625
    // G: 0.125 + 0.25*0.125 + 0.0625*0.125 + 0.375*0.5 + 0.375*0.25 = 0.4453125
    // B: 0.03125 + 0.0625*0.5 + 0.25*0.5 + 0.25*0.25 + 0.125*0.375 = 0.296875
    const std::vector<glm::dvec3> expected = {{0.625, 0.4453125, 0.296875}};
    const GBuffer gbuffer = gbuffer_of({{{0, 0, -5}, kFacingViewer}});
    for (bool positional : {false, true})
        for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn})
            for (bool local_viewer : {false, true}) {
                INFO((positional ? "point" : "directional") << (model == SpecularModel::phong ? " phong" : " blinn")
                                                            << (local_viewer ? " local" : " infinite"));
                // On the view axis, V = (0,0,1) under either viewer, and L = N = V gives R = V, H = V.
                ShadingInputs inputs = dark_inputs();
                inputs.light_model.ambient = kHeadOnGlobalAmbient;
                inputs.light_model.specular_model = model;
                inputs.light_model.local_viewer = local_viewer;
                inputs.materials = std::vector<Material>{head_on_material(32.0f)};
                inputs.lights = {with_head_on_colors(positional ? point_light({0, 0, -3}) : directional_light({0, 0, 1}))};
                check_hand_values(which, gbuffer, inputs, expected);
            }
}

void off_mirror(Shaders which) {
    // P = (2, 0, -2), so under a local viewer V = (-1, 0, 1)/sqrt(2) while R = N = (0, 0, 1):
    // R.V = 2^-1/2 and (R.V)^128 = 2^-64, far below any margin here. What remains is
    // e + A*ka + Ia*ka + Id*kd = (0.0625 + 0.03125 + 0.03125 + 0.375, 0.125 + 0.03125 + 0.0078125 + 0.1875,
    // 0.03125 + 0.03125 + 0.125 + 0.0625).
    ShadingInputs inputs = dark_inputs();
    inputs.light_model.ambient = kHeadOnGlobalAmbient;
    inputs.light_model.local_viewer = true;
    inputs.materials = std::vector<Material>{head_on_material(128.0f)};
    inputs.lights = {with_head_on_colors(point_light({2, 0, -1}))};
    check_hand_values(which, gbuffer_of({{{2, 0, -2}, kFacingViewer}}), inputs, {{0.5, 0.3515625, 0.25}});
}

void diffuse_series(Shaders which) {
    ShadingInputs inputs = dark_inputs();
    std::vector<Sample> samples;
    std::vector<glm::dvec3> expected;
    for (double k_d : {0.4, 0.55, 0.7, 0.85, 1.0}) {
        samples.push_back({{0, 0, -5}, kFacingViewer, std::uint32_t(inputs.materials.size())});
        inputs.materials.push_back(material(glm::vec3(0.0f), glm::vec3(float(k_d)), glm::vec3(0.0f), 0.0f));
        expected.push_back(glm::dvec3(double(float(k_d))));
    }
    Light light = directional_light({0, 0, 1});
    light.diffuse = glm::vec3(1.0f);
    inputs.lights = {light};
    check_hand_values(which, gbuffer_of(samples), inputs, expected);
}

void attenuation(Shaders which) {
    struct Case {
        float kc, kl, kq;
        std::vector<double> expected;  // one per distance, worked out by hand
    };
    const std::vector<Case> cases = {
        // 1/d^2: 1, 1/1.890625, 1/3.0625, 1/4.515625, 1/6.25
        {0.0f, 0.0f, 1.0f, {1.0, 0.528925619834711, 0.326530612244898, 0.221453287197232, 0.16}},
        // 1/(0.25 + 0.25d + 0.5d^2): 1/1, 1/1.5390625, 1/2.21875, 1/3.0390625, 1/4
        {0.25f, 0.25f, 0.5f, {1.0, 0.649746192893401, 0.450704225352113, 0.329048843187661, 0.25}},
        // 1/d: 1, 1/1.375, 1/1.75, 1/2.125, 1/2.5
        {0.0f, 1.0f, 0.0f, {1.0, 0.727272727272727, 0.571428571428571, 0.470588235294118, 0.4}},
    };
    const float distances[] = {1.0f, 1.375f, 1.75f, 2.125f, 2.5f};
    for (const Case& c : cases) {
        INFO("kc " << c.kc << ", kl " << c.kl << ", kq " << c.kq);
        ShadingInputs inputs = dark_inputs();
        inputs.materials = std::vector<Material>{material(glm::vec3(0.0f), glm::vec3(1.0f), glm::vec3(0.0f), 0.0f)};
        Light light = point_light({0, 0, 0});
        light.diffuse = glm::vec3(1.0f);
        light.constant_attenuation = c.kc;
        light.linear_attenuation = c.kl;
        light.quadratic_attenuation = c.kq;
        inputs.lights = {light};
        std::vector<Sample> samples;
        std::vector<glm::dvec3> expected;
        for (int k = 0; k < 5; ++k) {
            samples.push_back({{0, 0, -distances[k]}, kFacingViewer});  // N = L: only the distance matters
            expected.push_back(glm::dvec3(c.expected[std::size_t(k)]));
        }
        check_hand_values(which, gbuffer_of(samples), inputs, expected);
    }
}

void depth_cue(Shaders which) {
    // s0 = 0.1 + 0.9*z0 = 1, 0.793, 0.595, 0.388, 0.181 and C = 0.9; per channel an atmosphere
    // of 0, 0.5 and 1: C' = 0.9*s0, 0.5 + 0.4*s0, 1 - 0.1*s0.
    const double z0[] = {1.0, 0.77, 0.55, 0.32, 0.09};
    const std::vector<glm::dvec3> expected = {{0.9, 0.9, 0.9},
                                              {0.7137, 0.8172, 0.9207},
                                              {0.5355, 0.738, 0.9405},
                                              {0.3492, 0.6552, 0.9612},
                                              {0.1629, 0.5724, 0.9819}};
    ShadingInputs inputs = dark_inputs();
    inputs.near = 1.0f;
    inputs.far = 2.0f;  // eye depth d = 2 - z0
    DepthCue cue;
    cue.zf = 1.0f;
    cue.zb = 0.0f;
    cue.sf = 1.0f;
    cue.sb = 0.1f;
    cue.color = {0.0f, 0.5f, 1.0f};
    inputs.depth_cue = cue;
    inputs.materials = std::vector<Material>{material(glm::vec3(0.0f), glm::vec3(0.9f), glm::vec3(0.0f), 0.0f)};
    Light light = directional_light({0, 0, 1});
    light.diffuse = glm::vec3(1.0f);
    inputs.lights = {light};
    std::vector<Sample> samples;
    for (double z : z0) samples.push_back({{0.0f, 0.0f, float(z - 2.0)}, kFacingViewer});
    // The inputs are floats, so the hand values hold up to their rounding (about 1e-7).
    for (auto& [name, shader] : shaders_of(which)) {
        ShadedImage image;
        shader->shade(gbuffer_of(samples), inputs, ShadeRequest{}, image);
        for (std::size_t i = 0; i < samples.size(); ++i) {
            INFO(name << ", z0 = " << z0[i]);
            CHECK(image.red[i] == Approx(expected[i].r).margin(1e-6));
            CHECK(image.green[i] == Approx(expected[i].g).margin(1e-6));
            CHECK(image.blue[i] == Approx(expected[i].b).margin(1e-6));
        }
    }
}

void ambient_only(Shaders which) {
    Light directional = directional_light({0, 1, 1});
    Light point = point_light({0, 3, 0});
    Light attenuated = point_light({0, 0, -4});  // d = 1, 0.5 + 0.5*1 = 1
    attenuated.constant_attenuation = 0.5f;
    attenuated.linear_attenuation = 0.5f;
    Light spot = point_light({0, 0, 0});
    spot.spot_cutoff = 180.0f;
    spot.spot_exponent = 50.0f;  // ignored: a cutoff of 180 is no spot
    for (Light light : {directional, point, attenuated, spot}) {
        light.ambient = glm::vec3(1.0f);
        ShadingInputs inputs = dark_inputs();
        inputs.materials = std::vector<Material>{material(glm::vec3(0.4f), glm::vec3(0.7f), glm::vec3(0.0f), 0.0f)};
        inputs.lights = {light};
        check_hand_values(which, gbuffer_of({{{0, 0, -5}, kFacingViewer}}), inputs, {glm::dvec3(double(0.4f))});
    }
}

void saturation(Shaders which) {
    // Ten red lights give R = 10*0.375 = 3.75, clamped to 1; G gets only the global ambient 0.25.
    ShadingInputs inputs = dark_inputs();
    inputs.light_model.ambient = {0.0f, 0.25f, 0.0f};
    inputs.materials = std::vector<Material>{material(glm::vec3(1.0f), glm::vec3(1.0f), glm::vec3(0.0f), 0.0f)};
    for (int k = 0; k < 10; ++k) {
        Light red = directional_light({0, 0, 1});
        red.diffuse = {0.375f, 0.0f, 0.0f};
        inputs.lights.push_back(red);
    }
    const std::vector<glm::dvec3> unclamped = {{3.75, 0.25, 0.0}};
    check_hand_values(which, gbuffer_of({{{0, 0, -5}, kFacingViewer}}), inputs, {{1.0, 0.25, 0.0}}, &unclamped);
}

void back_facing_light(Shaders which) {
    // q = 0 makes the highlight 1 wherever f lets it through, so a leak would show fully.
    for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn})
        for (glm::vec3 toward : {glm::vec3(0, 0, -1), glm::vec3(1, 0, 0), glm::vec3(0, 1, -0.5f)}) {
            INFO((model == SpecularModel::phong ? "phong" : "blinn") << ", L = (" << toward.x << ", " << toward.y << ", "
                                                                     << toward.z << ")");
            ShadingInputs inputs = dark_inputs();
            inputs.light_model.specular_model = model;
            inputs.materials = std::vector<Material>{material(glm::vec3(0.0f), glm::vec3(1.0f), glm::vec3(1.0f), 0.0f)};
            Light light = directional_light(toward);
            light.diffuse = light.specular = glm::vec3(1.0f);
            inputs.lights = {light};
            check_hand_values(which, gbuffer_of({{{0, 0, -5}, kFacingViewer}}), inputs, {glm::dvec3(0.0)});
        }
}

void spot_cone(Shaders which) {
    // A spot at the eye looking down -z, cutoff 30 degrees, exponent 2, Id = 0.5; each sample
    // faces the light (N = L), so I = 0.5*spot: 0.5*cos^2(20°) = 0.441511110779745,
    // 0.5*cos^2(29.9°) = 0.375754986657559, and 0 at 30.1°, just outside.
    auto sample_at = [](double degrees) {
        const double a = degrees * M_PI / 180.0;
        const glm::vec3 p(float(5.0 * std::sin(a)), 0.0f, float(-5.0 * std::cos(a)));
        return Sample{p, -p};
    };
    ShadingInputs inputs = dark_inputs();
    inputs.materials = std::vector<Material>{material(glm::vec3(0.0f), glm::vec3(1.0f), glm::vec3(0.0f), 0.0f)};
    Light spot = point_light({0, 0, 0});
    spot.diffuse = glm::vec3(0.5f);
    spot.spot_direction = {0, 0, -1};
    spot.spot_cutoff = 30.0f;
    spot.spot_exponent = 2.0f;
    inputs.lights = {spot};
    const GBuffer gbuffer = gbuffer_of({sample_at(20.0), sample_at(29.9), sample_at(30.1), sample_at(120.0)});
    // The samples' float positions move the angles by ~1e-7 rad, so the values hold to ~1e-7.
    auto check_near = [&](const std::vector<double>& expected) {
        for (auto& [name, shader] : shaders_of(which)) {
            ShadedImage image;
            shader->shade(gbuffer, inputs, ShadeRequest{}, image);
            for (std::size_t i = 0; i < expected.size(); ++i) {
                INFO(name << ", sample " << i);
                CHECK(image.red[i] == Approx(expected[i]).margin(1e-6));
            }
        }
    };
    check_near({0.441511110779745, 0.375754986657559, 0.0, 0.0});
    inputs.lights[0].spot_cutoff = 180.0f;
    inputs.lights[0].spot_exponent = 50.0f;  // ignored without a cone
    check_near({0.5, 0.5, 0.5, 0.5});
}

void background(Shaders which) {
    ShadingInputs inputs = dark_inputs();
    inputs.background = {0.25f, 0.5f, 0.75f};
    inputs.materials = std::vector<Material>{material(glm::vec3(1.0f), glm::vec3(1.0f), glm::vec3(1.0f), 1.0f, glm::vec3(1.0f))};
    Light light = directional_light({0, 0, 1});
    light.diffuse = glm::vec3(1.0f);
    inputs.lights = {light};
    GBuffer gbuffer = gbuffer_of({{{0, 0, -5}, kFacingViewer, PHONGCL_BACKGROUND}});
    const std::vector<glm::dvec3> background = {{0.25, 0.5, 0.75}};
    check_hand_values(which, gbuffer, inputs, background, &background);
}

void empty_work_items(Shaders which) {
    // 45 pixels: the kernels' first work-item (0-15) mixes surface and background, the second
    // (16-31) and the short last one (32-44) cover no surface, so they take the early exit.
    ShadingInputs inputs = dark_inputs();
    inputs.background = {0.25f, 0.5f, 0.75f};
    const glm::vec3 emission{0.5f, 0.25f, 0.125f};
    inputs.materials = std::vector<Material>{material(glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f), 1.0f, emission)};
    inputs.lights = {directional_light({0, 0, 1})};
    std::vector<Sample> samples;
    std::vector<glm::dvec3> expected;
    for (int i = 0; i < 45; ++i) {
        const bool surface = i < 16 && i % 3 == 0;
        samples.push_back({{0, 0, -5}, kFacingViewer, surface ? 0u : PHONGCL_BACKGROUND});
        expected.push_back(surface ? glm::dvec3(emission) : glm::dvec3(0.25, 0.5, 0.75));
    }
    check_hand_values(which, gbuffer_of(samples), inputs, expected, &expected);
}

void unusable_pixels(Shaders which) {
    // e + A*ka = (0.125, 0.25, 0.375) + 0.25*0.5; with the depth cue, s0 at the far plane
    // (z0 = 0) is sb = 0.375, so C' = 0.375*C + 0.625*(1, 1, 1).
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<Sample> samples = {
        {{0, 0, -5}, {nan, 0, 1}},     {{0, 0, -5}, {0, 0, 0}},         {{0, 0, -5}, {1e-20f, 0, -1e-20f}},
        {{0, 0, -5}, {0, 1e30f, 0}},   {{0, 0, -5}, {0, 0, inf}},       {{nan, 0, -5}, kFacingViewer},
        {{0, -inf, -5}, kFacingViewer}, {{0, 0, -1e30f}, kFacingViewer},
    };
    ShadingInputs inputs = dark_inputs();
    inputs.light_model.ambient = glm::vec3(0.25f);
    inputs.materials = std::vector<Material>{material(glm::vec3(0.5f), glm::vec3(1.0f), glm::vec3(1.0f), 8.0f, {0.125f, 0.25f, 0.375f})};
    Light light = directional_light({0, 0, 1});
    light.ambient = light.diffuse = light.specular = glm::vec3(0.3f);
    inputs.lights = {light, point_light({0, 1, 0})};
    inputs.lights[1].diffuse = glm::vec3(1.0f);
    const glm::dvec3 unlit(0.25, 0.375, 0.5);
    check_hand_values(which, gbuffer_of(samples), inputs, std::vector<glm::dvec3>(samples.size(), unlit));

    DepthCue cue;
    cue.sb = 0.375f;
    cue.color = glm::vec3(1.0f);
    inputs.depth_cue = cue;
    const glm::dvec3 fogged = 0.375 * unlit + 0.625 * glm::dvec3(1.0);
    for (auto& [name, shader] : shaders_of(which)) {
        ShadedImage image;
        shader->shade(gbuffer_of(samples), inputs, ShadeRequest{}, image);
        for (std::size_t i = 0; i < samples.size(); ++i) {
            INFO(name << ", sample " << i);
            CHECK(image.red[i] == Approx(fogged.r).margin(1e-6));
            CHECK(image.green[i] == Approx(fogged.g).margin(1e-6));
            CHECK(image.blue[i] == Approx(fogged.b).margin(1e-6));
        }
    }
}

}  // namespace

TEST_CASE("A surface facing a single light head-on gives e + A*ka + Ia*ka + Id*kd + Is*ks where V = R",
          "[reference][kernel]") {
    head_on(Shaders::quick);
}
TEST_CASE("A surface facing a light head-on but seen off the mirror direction gets no highlight",
          "[reference][kernel]") {
    off_mirror(Shaders::quick);
}
TEST_CASE("The lecture's diffuse series: kd = 0.4, 0.55, 0.7, 0.85, 1 under Ip = 1 gives I = kd",
          "[reference][kernel]") {
    diffuse_series(Shaders::quick);
}
TEST_CASE("Attenuation 1/(kc + kl*d + kq*d^2) at d = 1, 1.375, 1.75, 2.125, 2.5", "[reference][kernel]") {
    attenuation(Shaders::quick);
}
TEST_CASE("Atmospheric attenuation at z0 = 1, 0.77, 0.55, 0.32, 0.09 with Ip = 1, kd = 0.9, zf = 1, zb = 0, "
          "sf = 1, sb = 0.1",
          "[reference][kernel]") {
    depth_cue(Shaders::quick);
}
TEST_CASE("Ambient only: Ia = 1 and ka = 0.4 give 0.4 from every kind of light", "[reference][kernel]") {
    ambient_only(Shaders::quick);
}
TEST_CASE("Lights summing above 1 saturate each channel on its own: a red light cannot raise green",
          "[reference][kernel]") {
    saturation(Shaders::quick);
}
TEST_CASE("A light with N.L <= 0 gives no diffuse and no specular", "[reference][kernel]") {
    back_facing_light(Shaders::quick);
}
TEST_CASE("A spot light lights inside its cone by cos^exponent and nothing outside; cutoff 180 lights everywhere",
          "[reference][kernel]") {
    spot_cone(Shaders::quick);
}
TEST_CASE("Background pixels get the background color in every output", "[reference][kernel]") {
    background(Shaders::quick);
}
TEST_CASE("Work-items no surface covers write the background in every output, a short last one too",
          "[reference][kernel]") {
    empty_work_items(Shaders::quick);
}
TEST_CASE("A pixel with an unusable normal or position gets emission and global ambient only",
          "[reference][kernel]") {
    unusable_pixels(Shaders::quick);
}

TEST_CASE("Every hand value above by fast math and by the unspecialized exact kernel", "[reference][kernel][slow]") {
    const std::pair<const char*, void (*)(Shaders)> cases[] = {
        {"head-on", head_on},
        {"off the mirror direction", off_mirror},
        {"the diffuse series", diffuse_series},
        {"attenuation", attenuation},
        {"atmospheric attenuation", depth_cue},
        {"ambient only", ambient_only},
        {"saturation", saturation},
        {"N.L <= 0", back_facing_light},
        {"spot cone", spot_cone},
        {"background", background},
        {"uncovered work-items", empty_work_items},
        {"unusable pixels", unusable_pixels},
    };
    for (const auto& [name, check] : cases) {
        INFO(name);
        check(Shaders::others);
    }
}
