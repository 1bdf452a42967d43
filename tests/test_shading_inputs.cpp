// Tests, shading: the material table and the lights in eye space.
#include "shading/shading_inputs.h"

#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

using namespace phongcl;

namespace {

Material distinct_material(float tag) {
    Material m;
    m.ambient = glm::vec3(tag, 0.0f, 0.0f);
    m.diffuse = glm::vec3(0.0f, tag, 0.0f);
    m.specular = glm::vec3(0.0f, 0.0f, tag);
    m.emission = glm::vec3(tag / 2.0f);
    m.shininess = tag * 10.0f;
    return m;
}

Scene scene_with_objects(int count) {
    Scene scene;
    scene.source = "scenes/test.json";
    scene.objects.resize(std::size_t(count));
    return scene;
}

}  // namespace

TEST_CASE("Color material replaces exactly the colors its mode names", "[shading]") {
    const Material base = distinct_material(0.5f);
    const glm::vec3 color(0.1f, 0.2f, 0.3f);
    const Material both = apply_color_material(base, color, ColorMaterialMode::ambient_and_diffuse);
    CHECK(both.ambient == color);
    CHECK(both.diffuse == color);
    CHECK(both.specular == base.specular);
    CHECK(both.emission == base.emission);
    CHECK(both.shininess == base.shininess);
    CHECK(apply_color_material(base, color, ColorMaterialMode::diffuse).ambient == base.ambient);
    CHECK(apply_color_material(base, color, ColorMaterialMode::diffuse).diffuse == color);
    CHECK(apply_color_material(base, color, ColorMaterialMode::ambient).ambient == color);
    CHECK(apply_color_material(base, color, ColorMaterialMode::ambient).diffuse == base.diffuse);
    CHECK(apply_color_material(base, color, ColorMaterialMode::specular).specular == color);
    CHECK(apply_color_material(base, color, ColorMaterialMode::emission).emission == color);
    CHECK(apply_color_material(base, color, ColorMaterialMode::emission).diffuse == base.diffuse);
}

TEST_CASE("The material table holds each distinct material once and maps every object's slots", "[shading]") {
    Scene scene = scene_with_objects(4);
    scene.materials = {distinct_material(0.25f), distinct_material(0.75f)};
    scene.objects[0].material = 1;                     // scene material
    scene.objects[1].material = 1;                     // the same one again: shared entry
    scene.objects[2].color = glm::vec3(0.5f, 0.5f, 0.0f);  // GL defaults under color material
    // objects[3]: the mesh's own MTL materials, one of them equal to scene material 0
    std::vector<Mesh> meshes(4);
    meshes[3].materials = {distinct_material(0.25f), distinct_material(0.5f)};
    meshes[1].materials = {distinct_material(0.9f), distinct_material(0.8f)};  // overridden by objects[1].material

    const MaterialTable table = build_material_table(scene, meshes);
    REQUIRE(table.object_materials.size() == 4);
    CHECK(table.object_materials[0] == std::vector<std::uint32_t>{0});
    CHECK(table.object_materials[1] == std::vector<std::uint32_t>{0, 0});  // every MTL slot → the override
    REQUIRE(table.object_materials[2].size() == 1);
    const Material& colored = table.materials[table.object_materials[2][0]];
    CHECK(colored.ambient == glm::vec3(0.5f, 0.5f, 0.0f));
    CHECK(colored.diffuse == glm::vec3(0.5f, 0.5f, 0.0f));
    CHECK(colored.specular == Material{}.specular);
    REQUIRE(table.object_materials[3].size() == 2);
    CHECK(table.materials[table.object_materials[3][1]].shininess == 5.0f);
    // scene material 1, GL default with color, MTL 0.25, MTL 0.5: four distinct entries
    CHECK(table.materials.size() == 4);
    CHECK(table.materials[table.object_materials[0][0]].ambient == glm::vec3(0.75f, 0.0f, 0.0f));
}

TEST_CASE("Shading inputs move lights into eye space: positions by the view matrix, directions by its rotation",
          "[shading]") {
    Scene scene = scene_with_objects(0);
    scene.camera.near = 0.5f;
    scene.camera.far = 50.0f;
    scene.image.background = {0.1f, 0.2f, 0.3f};
    scene.light_model.local_viewer = true;
    Light point;
    point.position = {1, 2, 3, 1};
    Light directional;
    directional.position = {0, 0, 2, 0};  // not unit: shading gets it normalized
    Light spot;
    spot.position = {0, 0, 5, 1};
    spot.spot_cutoff = 20.0f;
    spot.spot_direction = {0, 0, -3};
    scene.lights = {point, directional, spot};
    // The eye at (0, 0, 5) looking at the origin: view = translate by (0, 0, -5).
    const glm::mat4 view = glm::lookAt(glm::vec3(0, 0, 5), glm::vec3(0), glm::vec3(0, 1, 0));
    const ShadingInputs inputs = make_shading_inputs(scene, view, MaterialTable{});
    REQUIRE(inputs.lights.size() == 3);
    CHECK(inputs.lights[0].position.x == Approx(1.0f));
    CHECK(inputs.lights[0].position.y == Approx(2.0f));
    CHECK(inputs.lights[0].position.z == Approx(-2.0f));
    CHECK(inputs.lights[0].position.w == 1.0f);
    CHECK(inputs.lights[1].position.z == Approx(1.0f));  // directions ignore the translation
    CHECK(inputs.lights[1].position.w == 0.0f);
    CHECK(inputs.lights[2].position.z == Approx(0.0f).margin(1e-6));  // the spot sits at the eye
    CHECK(inputs.lights[2].spot_direction.z == Approx(-1.0f));
    CHECK(inputs.near == 0.5f);
    CHECK(inputs.far == 50.0f);
    CHECK(inputs.background == scene.image.background);
    CHECK(inputs.light_model.local_viewer);

    // A rotated view: looking down -x from the origin turns world -x into eye -z.
    const glm::mat4 turned = glm::lookAt(glm::vec3(0), glm::vec3(-1, 0, 0), glm::vec3(0, 1, 0));
    const ShadingInputs rotated = make_shading_inputs(scene, turned, MaterialTable{});
    CHECK(rotated.lights[0].position.z == Approx(1.0f));  // world x = 1 is behind the eye
    CHECK(rotated.lights[1].position.x == Approx(-1.0f));  // world +z points to eye -x... toward the light
}

TEST_CASE("Shading inputs reject what the shaders cannot evaluate, naming the file and the key", "[shading]") {
    Scene scene = scene_with_objects(0);
    const glm::mat4 view(1.0f);
    SECTION("a directional light without a direction") {
        Light light;
        light.position = {0, 0, 0, 0};
        scene.lights = {light};
        try {
            make_shading_inputs(scene, view, MaterialTable{});
            FAIL("no error");
        } catch (const InputError& e) {
            CHECK(e.file() == "scenes/test.json");
            CHECK(e.where() == "lights[0].position");
        }
    }
    SECTION("a depth cue with zf = zb") {
        DepthCue cue;
        cue.zf = cue.zb = 0.5f;
        scene.depth_cue = cue;
        CHECK_THROWS_AS(make_shading_inputs(scene, view, MaterialTable{}), InputError);
    }
    SECTION("a far plane not beyond the near plane") {
        scene.camera.far = scene.camera.near;
        CHECK_THROWS_AS(make_shading_inputs(scene, view, MaterialTable{}), InputError);
    }
    SECTION("a positional light beyond 2^60") {
        Light light;
        light.position = {1e20f, 0, 0, 1};
        scene.lights = {light};
        CHECK_THROWS_AS(make_shading_inputs(scene, view, MaterialTable{}), InputError);
    }
}
