// Tests for stage 3: vertices and faces packed for Gouraud and flat shading, and their rasterization.
#include "gbuffer/shading_points.h"
#include "errors.h"
#include "shading/shaded_image.h"
#include "geometry/primitives.h"
#include "support/raster_fixtures.h"

#include <catch2/catch.hpp>

using namespace phongcl;
using namespace phongcl::testing;

namespace {

glm::vec3 point_position(const GBuffer& g, std::size_t i) { return {g.pos_x[i], g.pos_y[i], g.pos_z[i]}; }
glm::vec3 point_normal(const GBuffer& g, std::size_t i) { return {g.normal_x[i], g.normal_y[i], g.normal_z[i]}; }

// Colors that are an affine function of eye-space position: perspective-correct interpolation
// must reproduce the function at the surface point each pixel sees.
glm::vec3 color_of(const glm::vec3& p) { return {0.5f + 0.1f * p.x, 0.5f + 0.1f * p.y, 0.2f - 0.05f * p.z}; }

ShadedImage colors_for(const GBuffer& points) {
    ShadedImage colors;
    ShadeRequest request;
    request.rgba8 = false;
    colors.allocate(points.width, points.height, request);
    for (std::size_t i = 0; i < points.pixel_count(); ++i) {
        const glm::vec3 c = color_of(point_position(points, i));
        colors.red[i] = c.r, colors.green[i] = c.g, colors.blue[i] = c.b;
    }
    return colors;
}

}  // namespace

TEST_CASE("Vertex points hold each vertex's eye-space position, normal and material once per material", "[gbuffer][gouraud]") {
    Scene scene = camera_scene(32, 32);
    scene.objects.push_back(object_with(CullFace::back));
    scene.objects.push_back(object_with(CullFace::back));
    Mesh box = make_box();
    Mesh two_materials = triangle_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {{0, 1, 2}, {2, 1, 3}});
    two_materials.materials.resize(2);
    two_materials.triangle_material = {0, 1};
    const std::vector<Mesh> meshes{box, two_materials};
    const ViewGeometry view = transform_to_view(scene, meshes, {{4}, {5, 6}});
    const VertexShadingPoints packed = pack_vertex_points(view);
    // The box's 24 vertices, then 3 + 3 for the two triangles: vertices 1 and 2 are shared
    // across the material boundary and become a point for each material.
    REQUIRE(packed.points.height == 1);
    REQUIRE(packed.points.width == 24 + 6);
    REQUIRE(packed.back_corners[0].empty());
    for (std::size_t o = 0; o < 2; ++o)
        for (std::size_t t = 0; t < meshes[o].triangles.size(); ++t)
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t point = packed.front_corners[o][t][k];
                const std::uint32_t vertex = meshes[o].triangles[t][k];
                REQUIRE(point_position(packed.points, point) == view.objects[o].pos_view[vertex]);
                REQUIRE(point_normal(packed.points, point) == view.objects[o].normal_view[vertex]);
                REQUIRE(packed.points.material[point] == view.objects[o].triangle_material(t));
            }
    REQUIRE(packed.points.material[packed.front_corners[1][0].y] == 5);
    REQUIRE(packed.points.material[packed.front_corners[1][1].y] == 6);
}

TEST_CASE("Objects that keep back faces get flipped-normal copies of their vertices for two-sided lighting", "[gbuffer][gouraud]") {
    Scene scene = camera_scene(32, 32);
    scene.objects.push_back(object_with(CullFace::none));
    const std::vector<Mesh> meshes{make_plane()};
    const ViewGeometry view = transform_to_view(scene, meshes, material_per_object(1));
    const VertexShadingPoints packed = pack_vertex_points(view);
    REQUIRE(packed.points.width == 8);
    REQUIRE(packed.back_corners[0].size() == 2);
    for (std::size_t t = 0; t < 2; ++t)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t front = packed.front_corners[0][t][k], back = packed.back_corners[0][t][k];
            REQUIRE(point_position(packed.points, back) == point_position(packed.points, front));
            REQUIRE(point_normal(packed.points, back) == -point_normal(packed.points, front));
        }
    scene.light_model.two_side = false;
    const ViewGeometry one_sided = transform_to_view(scene, meshes, material_per_object(1));
    REQUIRE(pack_vertex_points(one_sided).back_corners[0].empty());
}

TEST_CASE("Face points hold each triangle's centroid and unit normal, turned to the viewer on kept back faces", "[gbuffer][flat]") {
    Scene scene = camera_scene(32, 32, {0, 0, 0}, {0, 0, -1});
    scene.objects.push_back(object_with(CullFace::none));
    // Triangle 0 faces the camera (+z), triangle 1 faces away.
    const std::vector<Mesh> meshes{triangle_mesh({{0, 0, -3}, {3, 0, -3}, {0, 3, -3}, {0, 0, -6}, {0, 3, -6}, {3, 0, -6}},
                                                 {{0, 1, 2}, {3, 4, 5}})};
    const ViewGeometry view = transform_to_view(scene, meshes, material_per_object(1));
    const FaceShadingPoints faces = pack_face_points(view);
    REQUIRE(faces.points.width == 2);
    REQUIRE(faces.first_face == std::vector<std::size_t>{0});
    REQUIRE(glm::length(point_position(faces.points, 0) - glm::vec3(1, 1, -3)) < 1e-6f);
    REQUIRE(glm::length(point_position(faces.points, 1) - glm::vec3(1, 1, -6)) < 1e-6f);
    REQUIRE(glm::length(point_normal(faces.points, 0) - glm::vec3(0, 0, 1)) < 1e-6f);
    REQUIRE(glm::length(point_normal(faces.points, 1) - glm::vec3(0, 0, 1)) < 1e-6f);  // flipped toward the eye
    scene.light_model.two_side = false;
    const ViewGeometry one_sided = transform_to_view(scene, meshes, material_per_object(1));
    REQUIRE(glm::length(point_normal(pack_face_points(one_sided).points, 1) - glm::vec3(0, 0, -1)) < 1e-6f);
}

TEST_CASE("Vertex colors are interpolated perspective-correctly over the frame, background marked", "[raster][gouraud]") {
    Scene scene = camera_scene(120, 90, {1.5f, 2.0f, 4.0f}, {0, 0, 0});
    scene.objects.push_back(object_with(CullFace::back));
    Transform t;
    t.scale = {1.5f, 0.7f, 1.0f};
    t.rotate_degrees = {20, 35, 0};
    scene.objects[0].transform = t;
    const std::vector<Mesh> meshes{make_box(2)};
    const ViewGeometry view = transform_to_view(scene, meshes, material_per_object(1));
    const VertexShadingPoints vertices = pack_vertex_points(view);
    const ShadedImage colors = colors_for(vertices.points);
    Rasterizer rasterizer;
    ColorFrame frame;
    const glm::vec3 background(0.25f, 0.0f, 1.0f);
    rasterizer.draw_vertex_colors(view, vertices, point_colors_of(colors), background, frame);
    GBuffer g;
    rasterizer.draw_gbuffer(view, g);
    std::size_t covered = 0;
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
        REQUIRE(bool(frame.covered[i]) == g.covered(i));
        const glm::vec3 c(frame.red[i], frame.green[i], frame.blue[i]);
        if (!g.covered(i)) {
            REQUIRE(c == background);
            continue;
        }
        ++covered;
        REQUIRE(glm::length(c - color_of(point_position(g, i))) < 1e-5f);
    }
    REQUIRE(covered > 1000);
}

TEST_CASE("Face colors fill each triangle with its own color", "[raster][flat]") {
    Scene scene = camera_scene(100, 80, {2.0f, 1.0f, 3.5f}, {0, 0, 0});
    scene.objects.push_back(object_with(CullFace::none));
    Mesh sphere = make_sphere(16);
    // Give every triangle its own material, so the G-buffer tells which triangle each pixel sees.
    sphere.materials.resize(sphere.triangles.size());
    std::vector<std::uint32_t> row(sphere.triangles.size());
    for (std::uint32_t t = 0; t < row.size(); ++t) sphere.triangle_material.push_back(t), row[t] = t;
    const std::vector<Mesh> meshes{sphere};
    const ViewGeometry view = transform_to_view(scene, meshes, {row});
    const FaceShadingPoints faces = pack_face_points(view);
    ShadedImage colors;
    colors.allocate(faces.points.width, 1, ShadeRequest{});
    for (std::size_t t = 0; t < row.size(); ++t)
        colors.red[t] = float(t), colors.green[t] = 1.0f / float(t + 1), colors.blue[t] = -float(t);
    Rasterizer rasterizer;
    ColorFrame frame;
    rasterizer.draw_face_colors(view, faces, point_colors_of(colors), glm::vec3(9.0f), frame);
    GBuffer g;
    rasterizer.draw_gbuffer(view, g);
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
        REQUIRE(bool(frame.covered[i]) == g.covered(i));
        const std::uint32_t t = g.covered(i) ? g.material[i] : 0;
        const glm::vec3 expected = g.covered(i) ? glm::vec3(colors.red[t], colors.green[t], colors.blue[t]) : glm::vec3(9.0f);
        REQUIRE(glm::vec3(frame.red[i], frame.green[i], frame.blue[i]) == expected);
    }
}

TEST_CASE("Colors for the wrong number of points are rejected", "[raster][gouraud]") {
    Scene scene = camera_scene(16, 16);
    scene.objects.push_back(object_with(CullFace::back));
    const std::vector<Mesh> meshes{make_box()};
    const ViewGeometry view = transform_to_view(scene, meshes, material_per_object(1));
    const VertexShadingPoints vertices = pack_vertex_points(view);
    ShadedImage colors;
    colors.allocate(vertices.points.width - 1, 1, ShadeRequest{});
    Rasterizer rasterizer;
    ColorFrame frame;
    REQUIRE_THROWS_AS(rasterizer.draw_vertex_colors(view, vertices, point_colors_of(colors), glm::vec3(0.0f), frame), InternalError);
}
