// Tests for stage 2, geometry: procedural primitives and the sphere's tessellation rule.
#include "geometry/primitives.h"
#include "geometry/sphere_tessellation.h"
#include "support/scene_fixtures.h"

#include <catch2/catch.hpp>

#include <glm/gtc/constants.hpp>

#include <map>
#include <utility>

using namespace phongcl;

namespace {

// Σ p0·(p1×p2)/6: the enclosed volume, positive only when every face turns outward.
double signed_volume(const Mesh& mesh) {
    double volume = 0.0;
    for (const glm::uvec3& t : mesh.triangles)
        volume += glm::dot(glm::dvec3(mesh.positions[t.x]),
                           glm::cross(glm::dvec3(mesh.positions[t.y]), glm::dvec3(mesh.positions[t.z]))) / 6.0;
    return volume;
}

double surface_area(const Mesh& mesh) {
    double area = 0.0;
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
        area += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
    return area;
}

void require_outward_faces(const Mesh& mesh) {
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
        REQUIRE(glm::dot(glm::cross(b - a, c - a), a + b + c) > 0.0f);
    }
}

// Every directed edge appears once and its reverse once: closed and consistently oriented.
void require_closed_by_index(const Mesh& mesh) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (const glm::uvec3& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
    for (const auto& [edge, count] : directed) {
        REQUIRE(count == 1);
        REQUIRE(directed.count({edge.second, edge.first}) == 1);
    }
}

// 1 − the least distance from the origin to any face plane, measured on the mesh itself.
double measured_deviation(const Mesh& mesh) {
    double least = 1.0;
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
        const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
        least = std::min(least, glm::dot(n, a));
    }
    return 1.0 - least;
}

}  // namespace

TEST_CASE("The sphere is closed, outward, on the unit sphere, with its positions as normals", "[primitives]") {
    for (int segments : {3, 8, 33, 64}) {
        const Mesh sphere = make_sphere(segments);
        const int rings = std::max(2, segments / 2);
        INFO("segments " << segments);
        REQUIRE(sphere.positions.size() == std::size_t(2 + segments * (rings - 1)));
        REQUIRE(sphere.triangles.size() == std::size_t(2 * segments * (rings - 1)));
        for (std::size_t v = 0; v < sphere.positions.size(); ++v) {
            REQUIRE(glm::length(sphere.positions[v]) == Approx(1.0f).margin(1e-6));
            REQUIRE(glm::length(sphere.normals[v] - sphere.positions[v]) < 1e-6f);
        }
        require_outward_faces(sphere);
        require_closed_by_index(sphere);
        REQUIRE(signed_volume(sphere) > 0.0);
        REQUIRE(signed_volume(sphere) < 4.0 / 3.0 * glm::pi<double>());
    }
    REQUIRE(signed_volume(make_sphere(256)) == Approx(4.0 / 3.0 * glm::pi<double>()).epsilon(1e-3));
}

TEST_CASE("The plane is the 2x2 square in the xz plane facing +y", "[primitives]") {
    for (int n : {1, 3}) {
        const Mesh plane = make_plane(n);
        REQUIRE(plane.positions.size() == std::size_t((n + 1) * (n + 1)));
        REQUIRE(plane.triangles.size() == std::size_t(2 * n * n));
        REQUIRE(surface_area(plane) == Approx(4.0));
        for (std::size_t v = 0; v < plane.positions.size(); ++v) {
            REQUIRE(plane.positions[v].y == 0.0f);
            REQUIRE(std::abs(plane.positions[v].x) <= 1.0f);
            REQUIRE(std::abs(plane.positions[v].z) <= 1.0f);
            REQUIRE(plane.normals[v] == glm::vec3(0, 1, 0));
        }
        for (const glm::uvec3& t : plane.triangles) {
            const glm::vec3 a = plane.positions[t.x], b = plane.positions[t.y], c = plane.positions[t.z];
            REQUIRE(glm::cross(b - a, c - a).y > 0.0f);
        }
    }
}

TEST_CASE("The box is the 2x2x2 cube, outward, with hard face normals", "[primitives]") {
    for (int n : {1, 2}) {
        const Mesh box = make_box(n);
        REQUIRE(surface_area(box) == Approx(24.0));
        REQUIRE(signed_volume(box) == Approx(8.0));
        require_outward_faces(box);
        for (const glm::uvec3& t : box.triangles) {
            const glm::vec3 a = box.positions[t.x], b = box.positions[t.y], c = box.positions[t.z];
            const glm::vec3 face = glm::normalize(glm::cross(b - a, c - a));
            for (int k = 0; k < 3; ++k) REQUIRE(box.normals[t[k]] == face);
        }
    }
}

TEST_CASE("The sphere's deviation formula matches the deviation measured on the mesh and falls with n", "[primitives]") {
    double previous = 1.0;
    for (int segments = 4; segments <= 256; segments += 6) {
        INFO("segments " << segments);
        const double formula = sphere_max_deviation(segments);
        REQUIRE(formula == Approx(measured_deviation(make_sphere(segments))).margin(2e-7));
        REQUIRE(formula < previous);
        previous = formula;
    }
    // It behaves as (π/n)²: doubling n divides it by about four.
    REQUIRE(sphere_max_deviation(64) / sphere_max_deviation(128) == Approx(4.0).epsilon(0.02));
}

TEST_CASE("The view picks the fewest segments that keep the silhouette within half a pixel", "[primitives]") {
    Camera camera;
    camera.eye = {0, 0, 5};
    camera.fovy = 45.0f;
    Transform transform;
    for (int height : {120, 480, 1080, 2160}) {
        const int width = height * 16 / 9;
        const int n = sphere_segments_for_view(camera, width, height, transform);
        const double pixels = max_pixels_per_unit(camera, width, height, transform.translate, 1.0f);
        INFO("height " << height << " segments " << n);
        REQUIRE(n % 2 == 0);
        REQUIRE(sphere_max_deviation(n) * pixels <= kSphereSilhouetteTolerancePixels);
        if (n > 8) REQUIRE(sphere_max_deviation(n - 2) * pixels > kSphereSilhouetteTolerancePixels);
    }
    // Twice the resolution needs about √2 times the segments; a sphere twice as large, more.
    const int at_1080 = sphere_segments_for_view(camera, 1920, 1080, transform);
    REQUIRE(sphere_segments_for_view(camera, 3840, 2160, transform) == Approx(at_1080 * std::sqrt(2.0)).epsilon(0.1));
    transform.scale = glm::vec3(2.0f);
    REQUIRE(sphere_segments_for_view(camera, 1920, 1080, transform) > at_1080);
    // An eye inside the sphere sees it at the near plane: the most segments there are.
    transform.scale = glm::vec3(10.0f);
    REQUIRE(sphere_segments_for_view(camera, 1920, 1080, transform) == kMaxSphereSegments);
}
