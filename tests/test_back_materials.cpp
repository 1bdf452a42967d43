// Front and back materials (glMaterial's GL_FRONT and GL_BACK): the scene key, the material
// table, the per-pixel material index, and the colours every method gives a back face.
#include "support/raster_fixtures.h"
#include "support/test_runtime.h"
#include "errors.h"
#include "geometry/material_table.h"
#include "geometry/primitives.h"
#include "gbuffer/shading_points.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "shading/cl_shader.h"
#include "shading/reference_shader.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

using namespace phongcl;
using namespace phongcl::testing;
using Catch::Matchers::Contains;

namespace {

// A plane (the primitive: the 2×2 square in xz, front face +y) between a camera and a
// directional light on the same side, both above (+y) or both below. Global ambient 0.5; no
// specular. Seen from below, under two-sided lighting, the back face is lit with the flipped
// normal (0, −1, 0), so N·L = 1, and the back material:
//     0.5·(0.4, 0, 0) + (0.1, 0.2, 0.6) = (0.3, 0.2, 0.6).
// Seen from below with one-sided lighting: the front material and the normal as it is, which
// faces away from the light: only the ambient term 0.5·(0.2, 0.2, 0.2) = (0.1, 0.1, 0.1).
// Seen from above, the front face: 0.5·0.2 + (0.8, 0.1, 0.1) = (0.9, 0.2, 0.2).
std::string plane_scene(bool from_below, bool two_side) {
    const std::string y = from_below ? "-" : "";
    return R"({"image": {"width": 40, "height": 30},
        "camera": {"eye": [0, )" + y + R"(4, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fovy": 60},
        "lightModel": {"ambient": [0.5, 0.5, 0.5], "twoSide": )" + (two_side ? "true" : "false") + R"(},
        "materials": {"outside": {"ambient": [0.2, 0.2, 0.2], "diffuse": [0.8, 0.1, 0.1]},
                      "inside": {"ambient": [0.4, 0, 0], "diffuse": [0.1, 0.2, 0.6]}},
        "lights": [{"position": [0, )" + y + R"(1, 0, 0], "specular": [0, 0, 0]}],
        "objects": [{"mesh": "plane", "material": "outside", "backMaterial": "inside", "cull": "none"}]})";
}

ShadeRequest float_color() {
    ShadeRequest request;
    request.color = true;
    request.rgba8 = false;
    return request;
}

glm::vec3 color_at(const ShadedImage& image, std::size_t i) { return {image.red[i], image.green[i], image.blue[i]}; }

// Every pixel the plane covers (not the black background) has `expected`; returns how many.
std::size_t check_uniform(const ShadedImage& image, const glm::vec3& expected, float tolerance) {
    std::size_t covered = 0;
    for (std::size_t i = 0; i < image.pixel_count(); ++i) {
        const glm::vec3 c = color_at(image, i);
        if (c == glm::vec3(0.0f)) continue;
        ++covered;
        INFO("pixel " << i << ": " << c.r << ", " << c.g << ", " << c.b);
        REQUIRE(std::abs(c.r - expected.r) <= tolerance);
        REQUIRE(std::abs(c.g - expected.g) <= tolerance);
        REQUIRE(std::abs(c.b - expected.b) <= tolerance);
    }
    return covered;
}

RenderOptions with_method(ShadingMethod method) {
    RenderOptions options;
    options.method = method;
    return options;
}

const std::string& name_at(const Frame& frame, std::size_t pixel) {
    return frame.material_names.at(frame.gbuffer.material.at(pixel));
}

}  // namespace

TEST_CASE("A kept back face is lit with the back material and the flipped normal, by every method, to hand values",
          "[back-material]") {
    struct Case {
        bool from_below, two_side;
        glm::vec3 expected;
        const char* material;
    };
    const Case cases[] = {{true, true, {0.3f, 0.2f, 0.6f}, "inside"},
                          {true, false, {0.1f, 0.1f, 0.1f}, "outside"},
                          {false, true, {0.9f, 0.2f, 0.2f}, "outside"}};
    for (const Case& c : cases) {
        const Scene scene = parse_scene(plane_scene(c.from_below, c.two_side), "plane.json");
        for (ShadingMethod method :
             {ShadingMethod::reference, ShadingMethod::phong, ShadingMethod::gouraud, ShadingMethod::flat}) {
            INFO("from below " << c.from_below << ", two-sided " << c.two_side << ", method " << int(method));
            const Frame frame = render_scene(test_runtime(), scene, with_method(method), float_color());
            // The reference works in double; the kernels in float.
            const float tolerance = method == ShadingMethod::reference ? 1e-6f : 1e-5f;
            REQUIRE(check_uniform(frame.image, c.expected, tolerance) > 120);  // about 13 × 13 pixels
            if (lighting_rate_of(method) == LightingRate::per_pixel) {
                const std::size_t center = std::size_t(15 * 40 + 20);
                REQUIRE(frame.gbuffer.covered(center));
                CHECK(name_at(frame, center) == c.material);
            }
        }
    }
}

TEST_CASE("backMaterial takes a name or an inline material; absent, the front material lights both faces",
          "[back-material][scene]") {
    const Scene scene = parse_scene(R"({"materials": {"red": {"diffuse": [1, 0, 0]}, "blue": {"diffuse": [0, 0, 1]}},
        "objects": [{"mesh": "sphere", "material": "red", "backMaterial": "blue"},
                    {"mesh": "sphere", "material": {"diffuse": [0, 1, 0]}, "backMaterial": {"emission": [1, 1, 0]}},
                    {"mesh": "sphere", "material": "red"},
                    {"mesh": "sphere", "backMaterial": "red"}]})",
                                    "two.json");
    REQUIRE(scene.objects[0].back_material == 1);
    // Inline materials follow the named ones, each object's front before its back.
    REQUIRE(scene.objects[1].material == 2);
    REQUIRE(scene.objects[1].back_material == 3);
    CHECK(scene.materials[3].emission == glm::vec3(1, 1, 0));
    CHECK_FALSE(scene.objects[2].back_material.has_value());
    CHECK(scene.objects[3].back_material == 0);

    const std::vector<Mesh> meshes(4, make_sphere(8));
    const MaterialTable table = build_material_table(scene, meshes);
    const auto name_of = [&](std::uint32_t index) { return table.names.at(index); };
    CHECK(name_of(table.object_materials[0][0]) == "red");
    CHECK(name_of(table.object_back_materials[0][0]) == "blue");
    CHECK(name_of(table.object_materials[1][0]) == "objects[1].material");
    CHECK(name_of(table.object_back_materials[1][0]) == "objects[1].backMaterial");
    CHECK(table.object_back_materials[2] == table.object_materials[2]);
    // No material: GL's default in front, the named one behind.
    CHECK(name_of(table.object_materials[3][0]) == "objects[3].material");
    CHECK(name_of(table.object_back_materials[3][0]) == "red");
    CHECK(table.materials.at(table.object_back_materials[3][0]).diffuse == glm::vec3(1, 0, 0));
    // One entry per name: "red" is used three times.
    CHECK(table.names == std::vector<std::string>{"red", "blue", "objects[1].material", "objects[1].backMaterial",
                                                  "objects[3].material"});
}

TEST_CASE("An object's color replaces the same colors of its back material, as glColorMaterial(GL_FRONT_AND_BACK)",
          "[back-material]") {
    const Scene scene = parse_scene(R"({"materials": {"shiny": {"specular": [1, 1, 1], "shininess": 20},
                                                       "matte": {"ambient": [0, 0, 0]}},
        "objects": [{"mesh": "sphere", "material": "shiny", "backMaterial": "matte", "color": [0.3, 0.6, 0.9]}]})",
                                    "colored.json");
    const MaterialTable table = build_material_table(scene, {make_sphere(8)});
    const Material& front = table.materials.at(table.object_materials[0][0]);
    const Material& back = table.materials.at(table.object_back_materials[0][0]);
    CHECK(front.diffuse == glm::vec3(0.3f, 0.6f, 0.9f));
    CHECK(front.specular == glm::vec3(1.0f));
    CHECK(back.ambient == glm::vec3(0.3f, 0.6f, 0.9f));
    CHECK(back.specular == glm::vec3(0.0f));
    // Colored, they are this object's own materials, not the scene's "shiny" and "matte".
    CHECK(table.names == std::vector<std::string>{"objects[0].material", "objects[0].backMaterial"});
}

TEST_CASE("A bad backMaterial is refused naming the key and the reason", "[back-material][scene]") {
    const std::string materials = R"("materials": {"inside": {"diffuse": [0, 0, 1]}})";
    CHECK_THROWS_WITH(
        parse_scene("{" + materials + R"(, "objects": [{"mesh": "sphere", "backMaterial": "insde"}]})", "s.json"),
        Contains("s.json") && Contains("objects[0].backMaterial") && Contains("unknown material \"insde\"") &&
            Contains("did you mean inside?"));
    CHECK_THROWS_WITH(parse_scene(R"({"objects": [{"mesh": "sphere", "backMaterial": 3}]})", "s.json"),
                      Contains("objects[0].backMaterial") && Contains("must be a material name or a material object"));
    CHECK_THROWS_WITH(
        parse_scene(R"({"objects": [{"mesh": "sphere", "backMaterial": {"shininess": 2000}}]})", "s.json"),
        Contains("objects[0].backMaterial.shininess"));
    CHECK_THROWS_WITH(parse_scene(R"({"materials": {"objects[0].material": {}}})", "s.json"),
                      Contains("materials.objects[0].material") && Contains("reserved"));
}

TEST_CASE("The G-buffer records each pixel's material by the face it sees", "[back-material][raster]") {
    // Two planes seen from above: the left one shows its front face, the right one is turned
    // over (rotated 180° about x) and shows its back.
    Scene scene = camera_scene(64, 32, {0, 6, 0}, {0, 0, 0});
    scene.camera.up = {0, 0, -1};
    Transform left, right;
    left.translate = {-1.2f, 0, 0};
    right.translate = {1.2f, 0, 0};
    right.rotate_degrees = {180, 0, 0};
    scene.objects.push_back(object_with(CullFace::none, left));
    scene.objects.push_back(object_with(CullFace::none, right));
    const std::vector<Mesh> meshes{make_plane(), make_plane()};
    for (bool two_side : {true, false}) {
        INFO("two-sided " << two_side);
        scene.light_model.two_side = two_side;
        const ViewGeometry view = transform_to_view(scene, meshes, {{1}, {2}}, {{3}, {4}});
        const GBuffer g = rasterize_gbuffer(view);
        std::size_t left_pixels = 0, right_pixels = 0;
        for (std::size_t i = 0; i < g.pixel_count(); ++i) {
            if (!g.covered(i)) continue;
            const bool on_left = i % 64 < 32;
            (on_left ? left_pixels : right_pixels) += 1;
            // The left plane's front face: its front material; the right plane's back face:
            // its back material under two-sided lighting, its front one otherwise.
            REQUIRE(g.material[i] == (on_left ? 1u : two_side ? 4u : 2u));
            // Its eye-space normal: +z (toward the eye) on the front face; the back face's flipped
            // to +z under two-sided lighting, left at −z otherwise.
            REQUIRE(g.normal_z[i] * (on_left || two_side ? 1.0f : -1.0f) > 0.99f);
        }
        REQUIRE(left_pixels > 100);
        REQUIRE(right_pixels == left_pixels);  // mirror images of each other
    }
}

TEST_CASE("Gouraud's back points and flat's back faces carry the back material", "[back-material][gouraud][flat]") {
    Scene scene = camera_scene(32, 32, {0, 0, 0}, {0, 0, -1});
    scene.objects.push_back(object_with(CullFace::none));
    // Triangle 0 faces the camera (+z), triangle 1 faces away.
    const std::vector<Mesh> meshes{triangle_mesh({{0, 0, -3}, {3, 0, -3}, {0, 3, -3}, {0, 0, -6}, {0, 3, -6}, {3, 0, -6}},
                                                 {{0, 1, 2}, {3, 4, 5}})};
    const ViewGeometry view = transform_to_view(scene, meshes, {{5}}, {{9}});
    const VertexShadingPoints vertices = pack_vertex_points(view);
    REQUIRE(vertices.points.width == 12);  // six vertices, once in front and once behind
    for (std::size_t t = 0; t < 2; ++t)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t front = vertices.front_corners[0][t][k], back = vertices.back_corners[0][t][k];
            REQUIRE(vertices.points.material[front] == 5);
            REQUIRE(vertices.points.material[back] == 9);
            REQUIRE(vertices.points.normal_z[back] == -vertices.points.normal_z[front]);
        }
    const FaceShadingPoints faces = pack_face_points(view);
    CHECK(faces.points.material[0] == 5);
    CHECK(faces.points.material[1] == 9);
    CHECK(faces.points.normal_z[1] > 0.99f);  // turned toward the eye

    scene.light_model.two_side = false;  // one-sided: the front material on both faces, as GL
    const ViewGeometry one_sided = transform_to_view(scene, meshes, {{5}}, {{9}});
    CHECK(pack_vertex_points(one_sided).points.width == 6);
    CHECK(pack_face_points(one_sided).points.material[1] == 5);
}

TEST_CASE("An open mesh with front and back materials: the kernel matches the double reference", "[back-material]") {
    // A box seen with its front faces culled (its inside: back faces only) around a sphere,
    // point lights with specular highlights on both materials, local viewer.
    const Scene scene = parse_scene(R"({"image": {"width": 96, "height": 72},
        "camera": {"eye": [0.6, 0.4, 1.6], "target": [0, 0, 0]},
        "lightModel": {"localViewer": true},
        "materials": {"outside": {"diffuse": [0.7, 0.3, 0.2], "specular": [0.5, 0.5, 0.5], "shininess": 12},
                      "inside": {"diffuse": [0.2, 0.4, 0.8], "specular": [1, 1, 1], "shininess": 40},
                      "ball": {"diffuse": [0.8, 0.8, 0.2], "specular": [0.3, 0.3, 0.3], "shininess": 5}},
        "lights": [{"position": [0.5, 0.8, 0.5, 1], "quadraticAttenuation": 0.5},
                   {"position": [-0.7, -0.2, 0.6, 1], "diffuse": [0.6, 0.5, 1]}],
        "objects": [{"mesh": "box", "material": "outside", "backMaterial": "inside", "cull": "front",
                     "transform": {"scale": [1.2, 1.2, 1.2]}},
                    {"mesh": "sphere", "material": "ball", "transform": {"scale": [0.4, 0.4, 0.4]}}]})",
                                    "open.json");
    RenderOptions kernel, reference;
    reference.method = ShadingMethod::reference;
    const Frame a = render_scene(test_runtime(), scene, kernel, float_color());
    const Frame b = render_scene(test_runtime(), scene, reference, float_color());
    std::size_t inside = 0, ball = 0;
    for (std::size_t i = 0; i < a.gbuffer.pixel_count(); ++i) {
        REQUIRE(a.gbuffer.material[i] == b.gbuffer.material[i]);
        if (!a.gbuffer.covered(i)) continue;
        const std::string& name = name_at(a, i);
        REQUIRE(name != "outside");  // every face of the box that is drawn is a back face
        (name == "inside" ? inside : ball) += 1;
        const glm::vec3 d = glm::abs(color_at(a.image, i) - color_at(b.image, i));
        INFO("pixel " << i);
        REQUIRE(std::max({d.r, d.g, d.b}) <= 2e-5f);
    }
    CHECK(inside > 3000);
    CHECK(ball > 300);
}
