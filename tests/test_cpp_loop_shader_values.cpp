// Benchmarks, the plain C++ peer: values worked out by hand from the lighting equation.
#include "bench/cpp_loop_shader.h"
#include "bench/synthetic.h"

#include <catch2/catch.hpp>

#include <glm/glm.hpp>

#include <cmath>
#include <limits>

using namespace phongcl;
using namespace phongcl::bench;

namespace {

struct Point {
    glm::vec3 pos_view;
    glm::vec3 normal_view;
    std::uint32_t material = 0;
};

// A one-row G-buffer: the Shader interface's list of points.
GBuffer points(const std::vector<Point>& list) {
    GBuffer g(int(list.size()), 1);
    for (std::size_t i = 0; i < list.size(); ++i) {
        g.pos_x[i] = list[i].pos_view.x;
        g.pos_y[i] = list[i].pos_view.y;
        g.pos_z[i] = list[i].pos_view.z;
        g.normal_x[i] = list[i].normal_view.x;
        g.normal_y[i] = list[i].normal_view.y;
        g.normal_z[i] = list[i].normal_view.z;
        g.material[i] = list[i].material;
    }
    return g;
}

// No global ambient and lights with no ambient, so a case adds only the terms it is about.
ShadingInputs bare_inputs() {
    ShadingInputs inputs;
    inputs.light_model.ambient = glm::vec3(0.0f);
    inputs.near = 1.0f;
    inputs.far = 2.0f;
    return inputs;
}

Light white_directional(const glm::vec3& toward_light) {
    Light light;
    light.position = glm::vec4(glm::normalize(toward_light), 0.0f);
    return light;
}

Material diffuse_only(float kd) {
    Material m;
    m.ambient = glm::vec3(0.0f);
    m.diffuse = glm::vec3(kd);
    m.specular = glm::vec3(0.0f);
    return m;
}

ShadedImage shade(const GBuffer& g, const ShadingInputs& inputs, int threads = 2) {
    ShadedImage out;
    CppLoopShader(threads).shade(g, inputs, ShadeRequest{true, true, true}, out);
    return out;
}

const glm::vec3 kFacing{0.0f, 0.0f, 1.0f};

}  // namespace

TEST_CASE("C++ loop: a surface facing one light head-on gives e + A·ka + Ia·ka + Id·kd + Is·ks", "[bench]") {
    ShadingInputs inputs = bare_inputs();
    inputs.light_model.ambient = glm::vec3(0.1f, 0.2f, 0.3f);
    Light light = white_directional(kFacing);
    light.ambient = glm::vec3(0.5f);
    light.diffuse = glm::vec3(0.5f, 0.25f, 0.125f);
    light.specular = glm::vec3(0.25f);
    inputs.lights = {light};
    Material m;
    m.emission = glm::vec3(0.01f, 0.02f, 0.03f);
    m.ambient = glm::vec3(0.2f);
    m.diffuse = glm::vec3(0.4f, 0.6f, 0.8f);
    m.specular = glm::vec3(0.5f);
    m.shininess = 32.0f;  // V = R = (0,0,1): (R·V)^32 = 1
    inputs.materials = {m};
    const ShadedImage out = shade(points({{{0, 0, -1.5f}, kFacing}}), inputs);
    // red: 0.01 + 0.1·0.2 + 0.5·0.2 + 0.5·0.4 + 0.25·0.5
    CHECK(out.red[0] == Approx(0.01 + 0.02 + 0.1 + 0.2 + 0.125).margin(1e-6));
    CHECK(out.green[0] == Approx(0.02 + 0.04 + 0.1 + 0.15 + 0.125).margin(1e-6));
    CHECK(out.blue[0] == Approx(0.03 + 0.06 + 0.1 + 0.1 + 0.125).margin(1e-6));
    CHECK(out.rgba8[0] == pack_rgba8(out.red[0], out.green[0], out.blue[0]));
}

TEST_CASE("C++ loop: the lecture's diffuse series under Ip = 1 gives kd itself", "[bench]") {
    ShadingInputs inputs = bare_inputs();
    inputs.lights = {white_directional(kFacing)};
    std::vector<Point> list;
    for (float kd : {0.4f, 0.55f, 0.7f, 0.85f, 1.0f}) {
        list.push_back({{0, 0, -1.5f}, kFacing, std::uint32_t(inputs.materials.size())});
        inputs.materials.push_back(diffuse_only(kd));
    }
    const ShadedImage out = shade(points(list), inputs);
    const float expected[] = {0.4f, 0.55f, 0.7f, 0.85f, 1.0f};
    for (int i = 0; i < 5; ++i) CHECK(out.red[std::size_t(i)] == Approx(expected[i]).margin(1e-6));
}

TEST_CASE("C++ loop: attenuation follows 1/(kc + kl·d + kq·d²) at the lecture's distances", "[bench]") {
    struct Coefficients { float kc, kl, kq; };
    for (const Coefficients k : {Coefficients{0, 0, 1}, Coefficients{0.25f, 0.25f, 0.5f}, Coefficients{0, 1, 0}}) {
        ShadingInputs inputs = bare_inputs();
        Light light;
        light.position = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);  // at the eye, straight above each point
        light.constant_attenuation = k.kc;
        light.linear_attenuation = k.kl;
        light.quadratic_attenuation = k.kq;
        inputs.lights = {light};
        inputs.materials = {diffuse_only(1.0f)};
        std::vector<Point> list;
        const float distances[] = {1.0f, 1.375f, 1.75f, 2.125f, 2.5f};
        for (float d : distances) list.push_back({{0, 0, -d}, kFacing});
        const ShadedImage out = shade(points(list), inputs);
        for (int i = 0; i < 5; ++i) {
            const double d = distances[i];
            const double expected = std::min(1.0, 1.0 / (k.kc + k.kl * d + k.kq * d * d));
            INFO("kc " << k.kc << " kl " << k.kl << " kq " << k.kq << " d " << d);
            CHECK(out.red[std::size_t(i)] == Approx(expected).margin(1e-6));
        }
    }
}

TEST_CASE("C++ loop: depth cueing blends toward the atmosphere at the lecture's depths", "[bench]") {
    ShadingInputs inputs = bare_inputs();  // near 1, far 2: z0 = 2 − depth
    inputs.lights = {white_directional(kFacing)};
    inputs.materials = {diffuse_only(0.9f)};
    inputs.depth_cue = DepthCue{1.0f, 0.0f, 1.0f, 0.1f, glm::vec3(0.0f)};
    std::vector<Point> list;
    const float z0s[] = {1.0f, 0.77f, 0.55f, 0.32f, 0.09f};
    for (float z0 : z0s) list.push_back({{0, 0, -(2.0f - z0)}, kFacing});
    const ShadedImage out = shade(points(list), inputs);
    for (int i = 0; i < 5; ++i) {
        // s0 = sb + z0·(sf − sb) = 0.1 + 0.9·z0, and C' = s0·0.9.
        const double expected = 0.9 * (0.1 + 0.9 * z0s[i]);
        CHECK(out.red[std::size_t(i)] == Approx(expected).margin(1e-6));
        // The depth cue comes after the clamp: the unclamped sum does not see it.
        CHECK(out.unclamped_red[std::size_t(i)] == Approx(0.9).margin(1e-6));
    }
}

TEST_CASE("C++ loop: ambient alone, Ia = 1 and ka = 0.4, gives 0.4 whatever the normal", "[bench]") {
    ShadingInputs inputs = bare_inputs();
    Light light = white_directional(kFacing);
    light.ambient = glm::vec3(1.0f);
    light.diffuse = light.specular = glm::vec3(0.0f);
    inputs.lights = {light};
    Material m = diffuse_only(0.0f);
    m.ambient = glm::vec3(0.4f);
    inputs.materials = {m};
    const ShadedImage out = shade(points({{{0, 0, -1.5f}, kFacing}, {{0, 0, -1.5f}, {0, 1, 0}}}), inputs);
    CHECK(out.red[0] == Approx(0.4).margin(1e-6));
    CHECK(out.red[1] == Approx(0.4).margin(1e-6));
}

TEST_CASE("C++ loop: many lights saturate each channel on its own", "[bench]") {
    ShadingInputs inputs = bare_inputs();
    Light red = white_directional(kFacing);
    red.diffuse = glm::vec3(0.5f, 0.0f, 0.0f);
    red.specular = glm::vec3(0.0f);
    inputs.lights.assign(10, red);
    Material m = diffuse_only(0.8f);
    m.emission = glm::vec3(0.0f, 0.3f, 0.0f);
    inputs.materials = {m};
    const ShadedImage out = shade(points({{{0, 0, -1.5f}, kFacing}}), inputs);
    CHECK(out.unclamped_red[0] == Approx(4.0).margin(1e-5));
    CHECK(out.red[0] == 1.0f);
    CHECK(out.green[0] == Approx(0.3).margin(1e-6));  // a red light cannot raise green
    CHECK(out.blue[0] == 0.0f);
}

TEST_CASE("C++ loop: a light behind the surface gives no diffuse and no specular", "[bench]") {
    ShadingInputs inputs = bare_inputs();
    Light light = white_directional({0.0f, 0.0f, -1.0f});
    light.ambient = glm::vec3(0.5f);
    inputs.lights = {light};
    Material m = diffuse_only(0.8f);
    m.ambient = glm::vec3(0.2f);
    m.specular = glm::vec3(1.0f);
    m.shininess = 0.0f;  // (R·V)^0 would be 1: only f = 0 keeps the highlight off
    inputs.materials = {m};
    const ShadedImage out = shade(points({{{0, 0, -1.5f}, kFacing}}), inputs);
    CHECK(out.red[0] == Approx(0.1).margin(1e-6));  // Ia·ka only
}

TEST_CASE("C++ loop: Phong and Blinn highlights of a light 60° off the normal", "[bench]") {
    ShadingInputs inputs = bare_inputs();
    Light light = white_directional({std::sin(glm::radians(60.0f)), 0.0f, 0.5f});
    light.diffuse = glm::vec3(0.0f);
    inputs.lights = {light};
    Material m = diffuse_only(0.0f);
    m.specular = glm::vec3(1.0f);
    m.shininess = 2.0f;
    Material half = m;
    half.shininess = 2.5f;
    inputs.materials = {m};
    const GBuffer g = points({{{0, 0, -1.5f}, kFacing}});
    // Phong: R·V = cos 60° = 0.5, squared 0.25. Blinn: N·H = cos 30°, squared 0.75.
    CHECK(shade(g, inputs).red[0] == Approx(0.25).margin(1e-6));
    inputs.light_model.specular_model = SpecularModel::blinn;
    CHECK(shade(g, inputs).red[0] == Approx(0.75).margin(1e-6));
    // A shininess that is not whole goes through std::pow: 0.75^1.25.
    inputs.materials = {half};
    CHECK(shade(g, inputs).red[0] == Approx(std::pow(0.75, 1.25)).margin(1e-6));
}

TEST_CASE("C++ loop: a local viewer sees the highlight from where it stands", "[bench]") {
    ShadingInputs inputs = bare_inputs();
    Light light;
    light.position = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);  // at the eye
    light.diffuse = glm::vec3(0.0f);
    inputs.lights = {light};
    Material m = diffuse_only(0.0f);
    m.specular = glm::vec3(1.0f);
    m.shininess = 4.0f;
    inputs.materials = {m};
    // The surface at (1, 0, -1) faces +z; light and eye are both at the origin, 45° off the normal.
    const GBuffer g = points({{{1.0f, 0.0f, -1.0f}, kFacing}});
    // Infinite viewer: L = (−1,0,1)/√2, R = (1,0,1)/√2, V = (0,0,1): R·V = 1/√2, ^4 = 0.25.
    CHECK(shade(g, inputs).red[0] == Approx(0.25).margin(1e-6));
    // Local viewer: V = L, R·V = cos 90° = 0.
    inputs.light_model.local_viewer = true;
    CHECK(shade(g, inputs).red[0] == Approx(0.0).margin(1e-6));
}

TEST_CASE("C++ loop: a spot lights inside its cone by cos^exponent and nothing outside", "[bench]") {
    ShadingInputs inputs = bare_inputs();
    Light spot;
    spot.position = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    spot.spot_direction = glm::vec3(0.0f, 0.0f, -1.0f);
    spot.spot_cutoff = 30.0f;
    spot.spot_exponent = 2.0f;
    spot.specular = glm::vec3(0.0f);
    inputs.lights = {spot};
    inputs.materials = {diffuse_only(1.0f)};
    // Points on the plane z = −1, facing the light: at 20° off axis inside, at 40° outside.
    const float inside = std::tan(glm::radians(20.0f)), outside = std::tan(glm::radians(40.0f));
    const glm::vec3 p_in{inside, 0, -1}, p_out{outside, 0, -1};
    const GBuffer g = points({{{0, 0, -1}, kFacing}, {p_in, -glm::normalize(p_in)}, {p_out, -glm::normalize(p_out)}});
    ShadedImage out = shade(g, inputs);
    CHECK(out.red[0] == Approx(1.0).margin(1e-6));
    CHECK(out.red[1] == Approx(std::pow(std::cos(glm::radians(20.0)), 2.0)).margin(1e-6));
    CHECK(out.red[2] == 0.0f);
    // Cutoff 180: no spot, a plain point light.
    inputs.lights[0].spot_cutoff = 180.0f;
    out = shade(g, inputs);
    CHECK(out.red[1] == Approx(1.0).margin(1e-6));
    CHECK(out.red[2] == Approx(1.0).margin(1e-6));
    // An exponent that is not whole goes through std::pow.
    inputs.lights[0].spot_cutoff = 30.0f;
    inputs.lights[0].spot_exponent = 2.5f;
    CHECK(shade(g, inputs).red[1] == Approx(std::pow(std::cos(glm::radians(20.0)), 2.5)).margin(1e-6));
}

TEST_CASE("C++ loop: background pixels get the background color", "[bench]") {
    ShadingInputs inputs = bare_inputs();
    inputs.background = glm::vec3(0.1f, 0.2f, 0.3f);
    inputs.lights = {white_directional(kFacing)};
    inputs.materials = {diffuse_only(0.5f)};
    GBuffer g = points({{{0, 0, -1.5f}, kFacing}, {{0, 0, -1.5f}, kFacing}});
    g.material[1] = PHONGCL_BACKGROUND;
    const ShadedImage out = shade(g, inputs);
    CHECK(out.red[0] == Approx(0.5).margin(1e-6));
    CHECK(out.red[1] == 0.1f);
    CHECK(out.blue[1] == 0.3f);
    CHECK(out.rgba8[1] == pack_rgba8(0.1f, 0.2f, 0.3f));
}

TEST_CASE("C++ loop: a G-buffer no surface produced gives e + A·ka, never NaN", "[bench]") {
    ShadingInputs inputs = bare_inputs();
    inputs.light_model.ambient = glm::vec3(0.5f);
    inputs.light_model.local_viewer = true;
    Light light;
    light.position = glm::vec4(0.0f, 0.0f, -1.0f, 1.0f);
    light.constant_attenuation = 0.0f;
    light.quadratic_attenuation = 1.0f;  // infinite at the light itself
    light.ambient = glm::vec3(0.2f);
    inputs.lights = {light};
    Material m = diffuse_only(0.5f);
    m.ambient = glm::vec3(0.4f);
    m.specular = glm::vec3(1.0f);
    m.shininess = 10.0f;
    inputs.materials = {m};
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const GBuffer g = points({{{0, 0, -1.5f}, {0, 0, 0}},      // zero normal
                              {{nan, 0, -1.5f}, kFacing},      // NaN position
                              {{0, 0, -1.5f}, {inf, 0, 1}},    // infinite normal
                              {{0, 0, 0}, kFacing},            // at the eye
                              {{0, 0, -1}, kFacing}});         // at the light
    const ShadedImage out = shade(g, inputs);
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
        INFO("pixel " << i);
        for (float c : {out.red[i], out.green[i], out.blue[i]}) {
            CHECK(std::isfinite(c));
            CHECK(c >= 0.0f);
            CHECK(c <= 1.0f);
        }
    }
    for (std::size_t i = 0; i < 3; ++i) CHECK(out.red[i] == Approx(0.5 * 0.4).margin(1e-6));
}

TEST_CASE("C++ loop: one, two or three threads shade the same bytes", "[bench]") {
    const GBuffer g = make_synthetic_gbuffer(300, 7, 4, 11);  // a row wider than one 256-pixel chunk
    for (LightKind kind : {LightKind::point, LightKind::directional, LightKind::spot}) {
        const ShadingInputs inputs = make_synthetic_inputs(kind, 9, 4, 5);
        const ShadedImage one = shade(g, inputs, 1);
        const ShadedImage two = shade(g, inputs, 2);
        const ShadedImage three = shade(g, inputs, 3);
        INFO(to_string(kind));
        CHECK(one.red == two.red);
        CHECK(one.red == three.red);
        CHECK(one.rgba8 == three.rgba8);
        CHECK(one.unclamped_blue == two.unclamped_blue);
    }
    CHECK(CppLoopShader(0).threads() >= 1);
    CHECK(CppLoopShader(3).threads() == 3);
}
