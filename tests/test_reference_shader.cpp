// Tests, shading: the scalar reference's own contract (outputs, flags, errors).
#include "shading/reference_shader.h"
#include "shading_test_support.h"

#include <catch2/catch.hpp>

#include <stdexcept>

using namespace phongcl;
using namespace phongcl::test;

namespace {

ShadingInputs one_light_inputs() {
    ShadingInputs inputs = white_diffuse_inputs();
    Light light;
    light.position = {0, 0, 1, 0};
    light.diffuse = {2.0f, 0.5f, 0.25f};
    light.specular = glm::vec3(0.0f);
    inputs.lights = {light};
    return inputs;
}

}  // namespace

TEST_CASE("The reference fills exactly the planes a request asks for, 8-bit by quantize_unorm8", "[reference]") {
    const ShadingInputs inputs = one_light_inputs();
    const GBuffer gbuffer = gbuffer_of({{{0, 0, -2}, {0, 0, 1}}, {{0, 0, -2}, {0, 0, 1}, PHONGCL_BACKGROUND}});
    ReferenceShader shader;
    ShadedImage image;
    shader.shade(gbuffer, inputs, ShadeRequest{false, true, false}, image);
    CHECK(image.red.empty());
    CHECK(image.rgba8.empty());
    REQUIRE(image.unclamped_red.size() == 2);
    CHECK(image.unclamped_red[0] == 2.0f);  // Id*kd*N.L before the clamp
    CHECK(image.unclamped_green[0] == 0.5f);
    shader.shade(gbuffer, inputs, ShadeRequest{true, false, true}, image);
    CHECK(image.unclamped_red.empty());
    REQUIRE(image.red.size() == 2);
    CHECK(image.red[0] == 1.0f);
    CHECK(image.green[0] == 0.5f);
    CHECK(image.blue[0] == 0.25f);
    // 255*0.5 + 0.5 = 128, 255*0.25 + 0.5 = 64.25 → 64
    CHECK(image.rgba8[0] == (255u | 128u << 8 | 64u << 16 | 0xFF000000u));
    CHECK(image.rgba8[1] == 0xFF000000u);  // background black, opaque
}

TEST_CASE("The reference rejects a material index the table does not have", "[reference]") {
    const ShadingInputs inputs = one_light_inputs();
    const GBuffer gbuffer = gbuffer_of({{{0, 0, -2}, {0, 0, 1}, 5}});
    ReferenceShader shader;
    ShadedImage image;
    CHECK_THROWS_AS(shader.shade(gbuffer, inputs, ShadeRequest{}, image), std::out_of_range);
}
