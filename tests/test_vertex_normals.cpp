// Tests for stage 2, geometry: vertex normals computed from faces.
#include "geometry/primitives.h"
#include "geometry/vertex_normals.h"
#include "support/scene_fixtures.h"

#include <catch2/catch.hpp>

#include <cmath>

#include <cmath>
#include <limits>
#include <vector>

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
    // No clock here (speed is the benchmarks' to show): the quadratic sums would take this far
    // past CTest's time limit for the entry, which fails it.
    compute_vertex_normals(fan, 30.0f);
    REQUIRE(fan.normals.size() == fan.positions.size());
    CHECK(fan.positions.size() == std::size_t(triangles) + 2);  // one plane: no vertex splits
    for (const glm::vec3& n : fan.normals) REQUIRE(n == glm::vec3(0, 0, 1));
}

TEST_CASE("A 300,000-triangle cone apex with a crease angle gets every face's creased normal", "[normals][robust]") {
    // The apex of a 45° cone over the unit circle: every face around it has its own normal, and
    // a 30° crease takes about a quarter of them into each corner's sum. Summing them one by
    // one for each corner took 300,000 × 300,000 steps (minutes); the cap tree takes a second.
    const int triangles = 300000;
    const double two_pi = 6.283185307179586;
    Mesh cone;
    cone.positions.emplace_back(0.0f, 0.0f, 1.0f);
    for (int i = 0; i < triangles; ++i) {
        const double azimuth = two_pi * i / triangles;
        cone.positions.emplace_back(float(std::cos(azimuth)), float(std::sin(azimuth)), 0.0f);
    }
    for (int i = 0; i < triangles; ++i)
        cone.triangles.emplace_back(0u, std::uint32_t(1 + i), std::uint32_t(1 + (i + 1) % triangles));
    compute_vertex_normals(cone, 30.0f);
    require_unit_and_finite(cone);
    // The two faces at a rim vertex lie within the crease of each other, so both corners there
    // share one sum and the rim is not split (the apex is, into as many copies as its corners
    // have distinct normals).
    for (int i = 0; i < triangles; ++i) {
        REQUIRE(cone.triangles[std::size_t(i)].y == std::uint32_t(1 + i));
        REQUIRE(cone.triangles[std::size_t(i)].z == std::uint32_t(1 + (i + 1) % triangles));
    }
    // Face normals are n(φ) = (cos φ, sin φ, 1)/√2; n(φ)·n(φ') ≥ cos 30° where cos Δφ ≥
    // (cos 30° − ½)/½, so |Δφ| ≤ Φ = acos(√3 − 1). The faces there have equal apex angles, so the
    // corner's normal is their mean, ∝ (sin Φ/Φ · cos φ, sin Φ/Φ · sin φ, 1), toward the axis.
    const double window = std::acos(std::sqrt(3.0) - 1.0);
    const double shrink = std::sin(window) / window;
    // The faces' own normals from the float positions, which carry their rounding (rim points
    // 2π/n apart differ only in their last bits), and the angle at a corner, as the definition.
    const glm::dvec3 apex(0.0, 0.0, 1.0);
    const auto position = [&](std::size_t v) { return glm::dvec3(cone.positions[v]); };
    const auto face_normal = [&](std::size_t f) {
        const glm::dvec3 p1 = position(1 + f), p2 = position(1 + (f + 1) % std::size_t(triangles));
        const glm::dvec3 cross = glm::cross(p1 - apex, p2 - apex);
        return cross / glm::length(cross);
    };
    const auto angle = [](glm::dvec3 a, glm::dvec3 b) { return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)); };
    const auto apex_angle = [&](std::size_t f) {
        return angle(position(1 + f) - apex, position(1 + (f + 1) % std::size_t(triangles)) - apex);
    };
    std::vector<glm::dvec3> face_normals(std::size_t(triangles), glm::dvec3(0.0));
    std::vector<double> apex_angles(std::size_t(triangles), 0.0);
    for (std::size_t f = 0; f < face_normals.size(); ++f) {
        face_normals[f] = face_normal(f);
        apex_angles[f] = apex_angle(f);
    }
    for (int i = 0; i < triangles; i += 1999) {
        const double azimuth = two_pi * (i + 0.5) / triangles;
        const glm::dvec3 expected =
            glm::normalize(glm::dvec3(shrink * std::cos(azimuth), shrink * std::sin(azimuth), 1.0));
        const glm::uvec3 t = cone.triangles[std::size_t(i)];
        INFO("face " << i);
        REQUIRE(cone.positions[t.x] == glm::vec3(0.0f, 0.0f, 1.0f));
        // The definition, summed here face by face: the faces within 30° of this one's normal.
        glm::dvec3 creased(0.0);
        for (std::size_t g = 0; g < face_normals.size(); ++g)
            if (glm::dot(face_normals[std::size_t(i)], face_normals[g]) >= std::cos(30.0 * two_pi / 360.0))
                creased += apex_angles[g] * face_normals[g];
        REQUIRE(glm::length(glm::dvec3(cone.normals[t.x]) - glm::normalize(creased)) < 1e-6);
        // The analytic mean: within the tilt that the float positions' rounding gives a face's
        // own normal, far from the face normal itself (2.7° away).
        REQUIRE(glm::length(glm::dvec3(cone.normals[t.x]) - expected) < 5e-3);
        REQUIRE(glm::length(face_normals[std::size_t(i)] - expected) > 0.04);
        // A rim corner is the angle-weighted mean of its two faces: vertex 1 + i is corner y of
        // face i and corner z of the face before.
        const std::size_t before = std::size_t((i + triangles - 1) % triangles);
        const glm::dvec3 rim = position(1 + std::size_t(i));
        const glm::dvec3 next = position(1 + (std::size_t(i) + 1) % std::size_t(triangles)), last = position(1 + before);
        const glm::dvec3 rim_expected = glm::normalize(angle(next - rim, apex - rim) * face_normal(std::size_t(i)) +
                                                       angle(apex - rim, last - rim) * face_normal(before));
        REQUIRE(glm::length(glm::dvec3(cone.normals[t.y]) - rim_expected) < 1e-6);
    }
}
