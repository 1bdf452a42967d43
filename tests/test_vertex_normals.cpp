// Tests for stage 2, geometry: vertex normals computed from faces.
#include "geometry/primitives.h"
#include "geometry/vertex_normals.h"
#include "support/scene_fixtures.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>

#include <cmath>
#include <limits>

using namespace phongcl;

namespace {

// The cube [−1,1]³ on 8 shared vertices; `flip_diagonals` cuts each face along its other diagonal.
Mesh shared_vertex_cube(bool flip_diagonals) {
    Mesh mesh;
    for (int i = 0; i < 8; ++i)
        mesh.positions.emplace_back(i & 1 ? 1.0f : -1.0f, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : -1.0f);
    // Each face as a counter-clockwise quad seen from outside.
    const std::uint32_t quads[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3},
                                       {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
    for (const auto& q : quads) {
        if (flip_diagonals) {
            mesh.triangles.emplace_back(q[1], q[2], q[3]);
            mesh.triangles.emplace_back(q[1], q[3], q[0]);
        } else {
            mesh.triangles.emplace_back(q[0], q[1], q[2]);
            mesh.triangles.emplace_back(q[0], q[2], q[3]);
        }
    }
    return mesh;
}

void require_unit_and_finite(const Mesh& mesh) {
    REQUIRE(mesh.normals.size() == mesh.positions.size());
    for (const glm::vec3& n : mesh.normals) {
        REQUIRE(std::isfinite(n.x));
        REQUIRE(std::isfinite(n.y));
        REQUIRE(std::isfinite(n.z));
        REQUIRE(glm::length(n) == Approx(1.0f).margin(1e-6));
    }
}

}  // namespace

TEST_CASE("Cube corner normals are the unit diagonal whichever way the faces are split", "[normals]") {
    for (bool flip : {false, true}) {
        Mesh cube = shared_vertex_cube(flip);
        // Every face's triangles turn counter-clockwise seen from outside.
        for (const glm::uvec3& t : cube.triangles) {
            const glm::vec3 a = cube.positions[t.x], b = cube.positions[t.y], c = cube.positions[t.z];
            REQUIRE(glm::dot(glm::cross(b - a, c - a), a + b + c) > 0.0f);
        }
        compute_vertex_normals(cube);
        require_unit_and_finite(cube);
        REQUIRE(cube.positions.size() == 8);
        for (std::size_t v = 0; v < 8; ++v) {
            // Angle weighting: each of the three faces contributes 90°, so the sum is symmetric.
            const glm::vec3 expected = glm::normalize(cube.positions[v]);
            INFO("vertex " << v << " flip " << flip);
            REQUIRE(glm::length(cube.normals[v] - expected) < 1e-6f);
        }
    }
}

TEST_CASE("A crease angle below the cube's 90 degree edges splits each corner into three face normals", "[normals]") {
    Mesh cube = shared_vertex_cube(false);
    const Mesh original = cube;
    compute_vertex_normals(cube, 60.0f);
    require_unit_and_finite(cube);
    REQUIRE(cube.positions.size() == 24);
    REQUIRE(cube.triangles.size() == original.triangles.size());
    for (std::size_t f = 0; f < cube.triangles.size(); ++f) {
        const glm::uvec3 t = cube.triangles[f], o = original.triangles[f];
        const glm::vec3 face = glm::normalize(glm::cross(original.positions[o.y] - original.positions[o.x],
                                                         original.positions[o.z] - original.positions[o.x]));
        for (int k = 0; k < 3; ++k) {
            REQUIRE(cube.positions[t[k]] == original.positions[o[k]]);
            REQUIRE(glm::length(cube.normals[t[k]] - face) < 1e-6f);
        }
    }
}

TEST_CASE("A crease angle above the cube's edges keeps the corners smooth", "[normals]") {
    Mesh cube = shared_vertex_cube(false);
    compute_vertex_normals(cube, 120.0f);
    REQUIRE(cube.positions.size() == 8);
    for (std::size_t v = 0; v < 8; ++v)
        REQUIRE(glm::length(cube.normals[v] - glm::normalize(cube.positions[v])) < 1e-6f);
}

TEST_CASE("Sphere vertex normals computed from faces point outward within a fraction of a degree of radial", "[normals]") {
    for (int segments : {16, 64}) {
        Mesh sphere = make_sphere(segments);
        sphere.normals.clear();
        compute_vertex_normals(sphere);
        require_unit_and_finite(sphere);
        // The angle-weighted mean of the faces around a vertex is radial by symmetry in
        // longitude; the bands above and below differ slightly, by well under a tenth of the
        // longitude step 2π/n.
        const double bound = 0.1 * 2.0 * 3.14159265358979 / segments;
        for (std::size_t v = 0; v < sphere.positions.size(); ++v) {
            INFO("segments " << segments << " vertex " << v);
            REQUIRE(testing::angle_between(glm::dvec3(sphere.normals[v]), glm::dvec3(sphere.positions[v])) < bound);
        }
    }
}

TEST_CASE("Degenerate faces contribute nothing and never produce NaN", "[normals]") {
    // A tetrahedron, counter-clockwise outward.
    Mesh clean;
    clean.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    clean.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    Mesh dirty = clean;
    dirty.positions.push_back({0.5f, 0.0f, 0.0f});  // 4: on edge 0–1, used only by a collinear face
    dirty.positions.push_back({7.0f, 7.0f, 7.0f});  // 5: used only by a face with a repeated vertex
    const float nan = std::numeric_limits<float>::quiet_NaN();
    dirty.positions.push_back({nan, 0.0f, 0.0f});   // 6: not a number
    dirty.triangles.push_back({0, 4, 1});  // collinear: zero area
    dirty.triangles.push_back({0, 0, 2});  // repeated vertex
    dirty.triangles.push_back({5, 5, 5});  // a point
    dirty.triangles.push_back({6, 1, 2});  // non-finite

    for (float crease : {180.0f, 30.0f}) {
        Mesh a = clean, b = dirty;
        compute_vertex_normals(a, crease);
        compute_vertex_normals(b, crease);
        INFO("crease " << crease);
        require_unit_and_finite(b);
        // The tetrahedron's own vertices get exactly the normals they get without the junk.
        for (std::size_t f = 0; f < clean.triangles.size(); ++f)
            for (int k = 0; k < 3; ++k) REQUIRE(b.normals[b.triangles[f][k]] == a.normals[a.triangles[f][k]]);
        // Outward: a vertex normal points away from the centroid.
        const glm::vec3 centroid(0.25f);
        for (std::size_t f = 0; f < clean.triangles.size(); ++f)
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t v = b.triangles[f][k];
                REQUIRE(glm::dot(b.normals[v], b.positions[v] - centroid) > 0.0f);
            }
        REQUIRE(b.normals[b.triangles[6].x] == kFallbackNormal);
    }
}

TEST_CASE("A 300,000-triangle fan with a crease angle gets its normals in n log n", "[normals][robust]") {
    // Every corner at the hub used to sum over all 300,000 corners there: 9·10^10 steps.
    const int triangles = 300000;
    Mesh fan;
    fan.positions.emplace_back(0.0f, 0.0f, 0.0f);
    for (int i = 0; i <= triangles; ++i) {
        const double angle = 6.283185307179586 * i / (triangles + 1);
        fan.positions.emplace_back(float(std::cos(angle)), float(std::sin(angle)), 0.0f);
    }
    for (int i = 1; i <= triangles; ++i) fan.triangles.emplace_back(0u, std::uint32_t(i), std::uint32_t(i + 1));
    const auto start = std::chrono::steady_clock::now();
    compute_vertex_normals(fan, 30.0f);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    REQUIRE(fan.normals.size() == fan.positions.size());
    CHECK(fan.positions.size() == std::size_t(triangles) + 2);  // one plane: no vertex splits
    for (const glm::vec3& n : fan.normals) REQUIRE(n == glm::vec3(0, 0, 1));
    CHECK(seconds < 20.0);  // well under a second on two cores
}
