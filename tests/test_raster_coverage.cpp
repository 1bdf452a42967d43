// Tests for stage 3, rasterization: coverage, the fill rule, clipping at the near plane, culling.
#include "geometry/primitives.h"
#include "geometry/sphere_tessellation.h"
#include "geometry/vertex_normals.h"
#include "support/raster_fixtures.h"
#include "support/simple_obj.h"

#include <catch2/catch.hpp>

#include <glm/gtc/constants.hpp>

#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <utility>

using namespace phongcl;
using namespace phongcl::testing;

namespace {

// A fan of `count` triangles around `center`, reaching out to `radius`, counter-clockwise.
Mesh fan(const glm::vec2& center, int count, float radius, float phase) {
    std::vector<glm::vec3> positions{glm::vec3(center, -1.0f)};
    std::vector<glm::uvec3> triangles;
    for (int i = 0; i < count; ++i) {
        const double angle = phase + 2.0 * glm::pi<double>() * i / count;
        positions.emplace_back(center.x + radius * float(std::cos(angle)), center.y + radius * float(std::sin(angle)), -1.0f);
        triangles.emplace_back(0u, std::uint32_t(1 + i), std::uint32_t(1 + (i + 1) % count));
    }
    return triangle_mesh(positions, triangles);
}

// Pixels whose centers lie within `reach` pixels of a projected boundary edge of the mesh
// (an edge only one triangle uses): the only places where front − back coverage may change.
std::vector<bool> near_boundary_edges(const ViewGeometry& view, std::size_t object, double reach) {
    const ViewObject& o = view.objects[object];
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
    for (const glm::uvec3& t : o.mesh->triangles)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = t[k], b = t[(k + 1) % 3];
            ++uses[{std::min(a, b), std::max(a, b)}];
        }
    auto window = [&](std::uint32_t v) {
        const glm::dvec4 c = glm::dmat4(view.camera.clip_from_view) * glm::dvec4(glm::dvec3(o.pos_view[v]), 1.0);
        return glm::dvec2((c.x / c.w + 1.0) * 0.5 * view.width, (1.0 - c.y / c.w) * 0.5 * view.height);
    };
    std::vector<bool> marked(std::size_t(view.width) * std::size_t(view.height), false);
    for (const auto& [edge, count] : uses) {
        if (count != 1) continue;
        const glm::dvec2 a = window(edge.first), b = window(edge.second);
        const int x0 = std::max(0, int(std::floor(std::min(a.x, b.x) - reach)));
        const int x1 = std::min(view.width - 1, int(std::ceil(std::max(a.x, b.x) + reach)));
        const int y0 = std::max(0, int(std::floor(std::min(a.y, b.y) - reach)));
        const int y1 = std::min(view.height - 1, int(std::ceil(std::max(a.y, b.y) + reach)));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const glm::dvec2 p(x + 0.5, y + 0.5), ab = b - a;
                const double t = glm::dot(ab, ab) > 0 ? std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0) : 0.0;
                if (glm::length(p - (a + t * ab)) <= reach) marked[std::size_t(y) * std::size_t(view.width) + std::size_t(x)] = true;
            }
    }
    return marked;
}

Mesh obj_with_normals(const std::string& name) {
    Mesh mesh = read_obj_positions(std::string(PHONGCL_SCENE_DIR) + "/meshes/" + name);
    compute_vertex_normals(mesh);
    return mesh;
}

// A camera that frames the mesh's bounding sphere from `direction`.
Scene framing_scene(const Mesh& mesh, int width, int height, const glm::vec3& direction) {
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const glm::vec3 center = 0.5f * (lo + hi);
    const float radius = 0.5f * glm::length(hi - lo);
    const float distance = radius / std::sin(glm::radians(22.5f));
    return camera_scene(width, height, center + distance * glm::normalize(direction), center, 45.0f,
                        0.1f * distance, 10.0f * distance);
}

}  // namespace

TEST_CASE("A fan of thin triangles around a shared vertex covers every pixel exactly once", "[raster]") {
    const int width = 64, height = 48;
    std::mt19937 random(7);
    std::uniform_int_distribution<int> sub_pixel(0, 255);
    std::vector<glm::vec2> offsets{{0.0f, 0.0f}, {0.5f, 0.5f}, {0.5f, 0.0f}, {0.25f, 0.75f}};
    for (int i = 0; i < 8; ++i) offsets.emplace_back(sub_pixel(random) / 256.0f, sub_pixel(random) / 256.0f);
    offsets.emplace_back(0.3141f, 0.2718f);  // between fixed-point steps
    for (const glm::vec2& offset : offsets)
        for (float radius : {150.0f, 1000.0f})     // inside the guard band, and clipped by it
            for (float phase : {0.0f, 0.0123f}) {  // with and without exactly horizontal and vertical edges
                Scene scene = pixel_space_scene(width, height);
                scene.objects.push_back(object_with(CullFace::back));
                const Drawn drawn = draw(scene, {fan(glm::vec2(31.0f, 23.0f) + offset, 720, radius, phase)});
                INFO("offset (" << offset.x << ", " << offset.y << ") radius " << radius << " phase " << phase);
                for (std::size_t i = 0; i < drawn.counts.front.size(); ++i) {
                    INFO("pixel " << i % width << ", " << i / width);
                    REQUIRE(drawn.counts.front[i] == 1);
                    REQUIRE(drawn.counts.back[i] == 0);
                    REQUIRE(drawn.gbuffer.covered(i));
                }
            }
}

TEST_CASE("Two triangles far beyond the guard band still tile the frame exactly once", "[raster]") {
    Scene scene = pixel_space_scene(40, 30);
    scene.objects.push_back(object_with(CullFace::none));
    const float f = 1e5f;
    const Drawn drawn = draw(scene, {triangle_mesh({{-f, -f, -1}, {f, -f, -1}, {f, f, -1}, {-f, f, -1}},
                                                   {{0, 1, 2}, {0, 2, 3}})});
    for (std::size_t i = 0; i < drawn.counts.front.size(); ++i) REQUIRE(drawn.counts.front[i] == 1);
}

TEST_CASE("A tessellated sphere is covered once by front faces and once by back faces inside its outline", "[raster]") {
    const int width = 160, height = 120;
    for (int segments : {10, 48}) {
        Scene scene = camera_scene(width, height);
        scene.objects.push_back(object_with(CullFace::none));
        Mesh sphere = make_sphere(segments);
        const Drawn drawn = draw(scene, {sphere});
        // The outline lies between the circles of the inscribed and the circumscribed balls.
        const double tan_half = std::tan(glm::radians(22.5));
        auto radius_pixels = [&](double r) { return std::tan(std::asin(r / 5.0)) / tan_half * height / 2.0; };
        const double outer = radius_pixels(1.0), inner = radius_pixels(1.0 - sphere_max_deviation(segments));
        std::size_t inside = 0;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const std::size_t i = std::size_t(y * width + x);
                const double r = glm::length(glm::dvec2(x + 0.5 - width / 2.0, y + 0.5 - height / 2.0));
                INFO("segments " << segments << " pixel " << x << ", " << y << " at " << r << " px");
                REQUIRE(drawn.counts.front[i] <= 1);
                REQUIRE(drawn.counts.front[i] == drawn.counts.back[i]);
                REQUIRE(drawn.gbuffer.covered(i) == (drawn.counts.front[i] == 1));
                if (r < inner - 0.01) REQUIRE(drawn.counts.front[i] == 1);
                if (r > outer + 0.01) REQUIRE(drawn.counts.front[i] == 0);
                inside += drawn.counts.front[i];
            }
        REQUIRE(inside > 0);
    }
}

TEST_CASE("A closed mesh (spot) is covered by as many back faces as front faces at every pixel", "[raster]") {
    const Mesh spot = obj_with_normals("spot.obj");
    for (const glm::vec3& direction : {glm::vec3(0, 0, 1), glm::vec3(1, 0.5f, -0.3f)}) {
        Scene scene = framing_scene(spot, 200, 150, direction);
        scene.objects.push_back(object_with(CullFace::none));
        const Drawn all = draw(scene, {spot});
        scene.objects[0].cull = CullFace::back;
        const Drawn culled = draw(scene, {spot});
        std::size_t covered = 0;
        for (std::size_t i = 0; i < all.counts.front.size(); ++i) {
            INFO("pixel " << i % 200 << ", " << i / 200);
            REQUIRE(all.counts.front[i] == all.counts.back[i]);
            // Culled back faces take nothing away: no background inside the silhouette.
            REQUIRE(culled.gbuffer.covered(i) == (all.counts.front[i] > 0));
            REQUIRE(culled.counts.back[i] == 0);
            covered += culled.gbuffer.covered(i);
        }
        REQUIRE(covered > 3000);
    }
}

TEST_CASE("Open meshes like the bunny and the teapot have no cracks or double coverage away from their boundary edges", "[raster]") {
    for (const char* name : {"stanford-bunny.obj", "teapot.obj"}) {
        const Mesh mesh = obj_with_normals(name);
        for (const glm::vec3& direction : {glm::vec3(0, 0.2f, 1), glm::vec3(-1, 0.7f, 0.4f)}) {
            const int width = 400, height = 300;
            Scene scene = framing_scene(mesh, width, height, direction);
            scene.objects.push_back(object_with(CullFace::none));
            const Drawn all = draw(scene, {mesh});
            scene.objects[0].cull = CullFace::back;
            const Drawn culled = draw(scene, {mesh});
            const std::vector<Mesh> meshes{mesh};
            const ViewGeometry view = transform_to_view(scene, meshes, material_per_object(1));
            // front − back is the degree of the projection: it changes only across the image of a
            // boundary edge, so any crack or doubly covered pixel elsewhere breaks its constancy.
            const std::vector<bool> boundary = near_boundary_edges(view, 0, 1.5);
            auto degree = [&](std::size_t i) { return long(all.counts.front[i]) - long(all.counts.back[i]); };
            std::size_t compared = 0, covered = 0;
            for (int y = 0; y < height; ++y)
                for (int x = 0; x < width; ++x) {
                    const std::size_t i = std::size_t(y * width + x);
                    INFO(name << " pixel " << x << ", " << y);
                    REQUIRE(culled.gbuffer.covered(i) == (all.counts.front[i] > 0));
                    covered += culled.gbuffer.covered(i);
                    if (boundary[i]) continue;
                    if (x + 1 < width && !boundary[i + 1]) {
                        REQUIRE(degree(i) == degree(i + 1));
                        ++compared;
                    }
                    if (y + 1 < height && !boundary[i + std::size_t(width)]) REQUIRE(degree(i) == degree(i + std::size_t(width)));
                }
            REQUIRE(compared > std::size_t(width * height / 2));
            REQUIRE(covered > std::size_t(width * height / 10));
        }
    }
}

TEST_CASE("The G-buffer does not depend on the number of threads", "[raster]") {
    const Mesh bunny = obj_with_normals("stanford-bunny.obj");
    Scene scene = framing_scene(bunny, 320, 240, {0.3f, 0.2f, 1.0f});
    scene.objects.push_back(object_with(CullFace::none));
    const Drawn one = draw(scene, {bunny}, 1);
    for (int threads : {2, 3, 8}) {
        const Drawn many = draw(scene, {bunny}, threads);
        INFO(threads << " threads");
        REQUIRE(std::memcmp(one.gbuffer.pos_x.data(), many.gbuffer.pos_x.data(), one.gbuffer.pixel_count() * 4) == 0);
        REQUIRE(std::memcmp(one.gbuffer.normal_z.data(), many.gbuffer.normal_z.data(), one.gbuffer.pixel_count() * 4) == 0);
        REQUIRE(one.gbuffer.material == many.gbuffer.material);
        REQUIRE(one.counts.front == many.counts.front);
    }
}

TEST_CASE("A triangle crossing the near plane renders exactly the part beyond it", "[raster][clip]") {
    const int width = 64, height = 64;
    const double near = 1.0, tan_half = std::tan(glm::radians(45.0));
    Scene scene = camera_scene(width, height, {0, 0, 0}, {0, 0, -1}, 90.0f, float(near), 50.0f);
    scene.objects.push_back(object_with(CullFace::none));
    const std::vector<glm::dvec3> corners{{-1.3, -1.1, -3.0}, {2.1, -0.7, -2.5}, {0.2, 1.4, 1.0}};  // the last behind the eye
    const Mesh mesh = triangle_mesh({glm::vec3(corners[0]), glm::vec3(corners[1]), glm::vec3(corners[2])}, {{0, 1, 2}});
    const Drawn drawn = draw(scene, {mesh});

    // The visible polygon: the triangle cut at z = −near in eye space, projected to the window.
    std::vector<glm::dvec2> polygon;
    for (int k = 0; k < 3; ++k) {
        const glm::dvec3 a = corners[std::size_t(k)], b = corners[std::size_t((k + 1) % 3)];
        auto project = [&](const glm::dvec3& p) {
            return glm::dvec2((p.x / -p.z / tan_half + 1.0) * 0.5 * width, (1.0 - p.y / -p.z / tan_half) * 0.5 * height);
        };
        const bool a_in = a.z <= -near, b_in = b.z <= -near;
        if (a_in) polygon.push_back(project(a));
        if (a_in != b_in) polygon.push_back(project(a + (b - a) * ((-near - a.z) / (b.z - a.z))));
    }
    REQUIRE(polygon.size() == 4);
    // Signed distance to the polygon's edges (it turns counter-clockwise on the screen: y down
    // makes the cross product negative inside).
    auto distance_inside = [&](const glm::dvec2& p) {
        double least = 1e30;
        for (std::size_t k = 0; k < polygon.size(); ++k) {
            const glm::dvec2 a = polygon[k], b = polygon[(k + 1) % polygon.size()];
            const double cross = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
            least = std::min(least, -cross / glm::length(b - a));
        }
        return least;
    };
    std::size_t visible = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::size_t i = std::size_t(y * width + x);
            const double d = distance_inside({x + 0.5, y + 0.5});
            INFO("pixel " << x << ", " << y << " distance " << d);
            if (d > 0.01) REQUIRE(drawn.counts.front[i] + drawn.counts.back[i] == 1);
            if (d < -0.01) REQUIRE(drawn.counts.front[i] + drawn.counts.back[i] == 0);
            if (drawn.gbuffer.covered(i)) {
                REQUIRE(drawn.gbuffer.pos_z[i] <= -near * (1 - 1e-5));
                ++visible;
            }
        }
    REQUIRE(visible > 200);
}

TEST_CASE("A triangle behind the camera or before the near plane renders nothing", "[raster][clip]") {
    Scene scene = camera_scene(64, 64, {0, 0, 0}, {0, 0, -1}, 90.0f, 1.0f, 50.0f);
    scene.objects.push_back(object_with(CullFace::none));
    // Behind the eye: dividing by its negative w would mirror it onto the screen.
    const Mesh behind = triangle_mesh({{-1, -1, 2}, {1, -1, 2}, {0, 1, 2}}, {{0, 1, 2}});
    const Mesh too_close = triangle_mesh({{-0.4f, -0.4f, -0.5f}, {0.4f, -0.4f, -0.5f}, {0, 0.4f, -0.5f}}, {{0, 1, 2}});
    const Mesh beyond_far = triangle_mesh({{-100, -100, -60}, {100, -100, -60}, {0, 100, -60}}, {{0, 1, 2}});
    for (const Mesh* mesh : {&behind, &too_close, &beyond_far}) {
        const Drawn drawn = draw(scene, {*mesh});
        REQUIRE(covered_count(drawn.gbuffer) == 0);
        for (std::size_t i = 0; i < drawn.counts.front.size(); ++i)
            REQUIRE(drawn.counts.front[i] + drawn.counts.back[i] == 0);
    }
}

TEST_CASE("Faces are culled as the object says and a kept back face is lit from the viewer's side", "[raster]") {
    const Mesh plane = make_plane();  // facing +y
    for (bool from_above : {true, false})
        for (CullFace cull : {CullFace::back, CullFace::front, CullFace::none})
            for (bool two_side : {true, false}) {
                Scene scene = camera_scene(32, 32, {0.0f, from_above ? 4.0f : -4.0f, 0.0f}, {0, 0, 0});
                scene.camera.up = {0, 0, -1};
                scene.light_model.two_side = two_side;
                scene.objects.push_back(object_with(cull));
                const Drawn drawn = draw(scene, {plane});
                const bool expect_drawn = cull == CullFace::none || (cull == CullFace::back) == from_above;
                INFO("from above " << from_above << " cull " << int(cull) << " two-sided " << two_side);
                const std::size_t center = 16 * 32 + 16;
                REQUIRE(drawn.gbuffer.covered(center) == expect_drawn);
                const auto& facing_counts = from_above ? drawn.counts.front : drawn.counts.back;
                REQUIRE((facing_counts[center] == 1) == expect_drawn);
                if (!expect_drawn) continue;
                const glm::vec3 pos(drawn.gbuffer.pos_x[center], drawn.gbuffer.pos_y[center], drawn.gbuffer.pos_z[center]);
                const glm::vec3 n(drawn.gbuffer.normal_x[center], drawn.gbuffer.normal_y[center], drawn.gbuffer.normal_z[center]);
                const bool faces_viewer = glm::dot(n, -pos) > 0.0f;
                REQUIRE(faces_viewer == (from_above || two_side));
            }
}

TEST_CASE("A mirroring transform keeps outward faces in front", "[raster]") {
    Transform mirror;
    mirror.scale = {-1, 1, 1};
    Scene scene = camera_scene(48, 48);
    scene.objects.push_back(object_with(CullFace::back, mirror));
    const Drawn drawn = draw(scene, {make_sphere(24)});
    std::size_t covered = 0;
    for (std::size_t i = 0; i < drawn.counts.front.size(); ++i) {
        REQUIRE(drawn.counts.back[i] == 0);
        covered += drawn.gbuffer.covered(i);
        if (!drawn.gbuffer.covered(i)) continue;
        // The visible side is the near one, and its normals face the viewer.
        const glm::vec3 pos(drawn.gbuffer.pos_x[i], drawn.gbuffer.pos_y[i], drawn.gbuffer.pos_z[i]);
        const glm::vec3 n(drawn.gbuffer.normal_x[i], drawn.gbuffer.normal_y[i], drawn.gbuffer.normal_z[i]);
        REQUIRE(pos.z > -5.0f);
        REQUIRE(glm::dot(n, -pos) > 0.0f);
    }
    REQUIRE(covered > 100);
}

TEST_CASE("Triangles touching a non-finite vertex are dropped and nothing else changes", "[raster]") {
    Scene scene = camera_scene(48, 48);
    scene.objects.push_back(object_with(CullFace::none));
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const Mesh clean = triangle_mesh({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, {{0, 1, 2}, {0, 2, 3}});
    Mesh dirty = clean;
    dirty.positions.push_back({nan, 0, 0});
    dirty.positions.push_back({0, inf, 0});
    dirty.normals.resize(dirty.positions.size(), glm::vec3(0, 0, 1));
    dirty.triangles.push_back({0, 4, 2});
    dirty.triangles.push_back({5, 1, 3});
    const Drawn a = draw(scene, {clean}), b = draw(scene, {dirty});
    REQUIRE(covered_count(a.gbuffer) > 100);
    REQUIRE(a.gbuffer.material == b.gbuffer.material);
    REQUIRE(std::memcmp(a.gbuffer.pos_z.data(), b.gbuffer.pos_z.data(), a.gbuffer.pixel_count() * 4) == 0);
    for (std::size_t i = 0; i < b.gbuffer.pixel_count(); ++i) {
        REQUIRE(std::isfinite(b.gbuffer.pos_x[i]));
        REQUIRE(std::isfinite(b.gbuffer.normal_x[i]));
    }
}
