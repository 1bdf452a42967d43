// Tests for stage 2, geometry: reordering meshes for memory locality.
#include "geometry/mesh_order.h"
#include "geometry/vertex_normals.h"
#include "support/simple_obj.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <vector>

using namespace phongcl;

namespace {

// A triangle as its three corners (position, normal, material), rotated so the smallest
// corner comes first: the same triangle with the same winding gives the same key.
using Corner = std::array<float, 6>;
using Key = std::pair<std::array<Corner, 3>, std::uint32_t>;

std::vector<Key> triangle_keys(const Mesh& mesh) {
    std::vector<Key> keys;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        std::array<Corner, 3> corners;
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 p = mesh.positions[mesh.triangles[t][k]], n = mesh.normals[mesh.triangles[t][k]];
            corners[std::size_t(k)] = {p.x, p.y, p.z, n.x, n.y, n.z};
        }
        std::rotate(corners.begin(), std::min_element(corners.begin(), corners.end()), corners.end());
        keys.emplace_back(corners, mesh.triangle_material.empty() ? 0u : mesh.triangle_material[t]);
    }
    std::sort(keys.begin(), keys.end());
    return keys;
}

double mean_vertex_jump(const Mesh& mesh) {
    double sum = 0.0;
    for (std::size_t t = 1; t < mesh.triangles.size(); ++t)
        sum += std::abs(double(mesh.triangles[t].x) - double(mesh.triangles[t - 1].x));
    return sum / double(mesh.triangles.size() - 1);
}

}  // namespace

TEST_CASE("Reordering the bunny for locality keeps every triangle, winding, normal and material", "[geometry]") {
    Mesh mesh = testing::read_obj_positions(std::string(PHONGCL_SCENE_DIR) + "/meshes/stanford-bunny.obj");
    compute_vertex_normals(mesh);
    mesh.materials.resize(3);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) mesh.triangle_material.push_back(std::uint32_t(t % 3));
    mesh.positions.push_back({9, 9, 9});  // a vertex no triangle uses
    mesh.normals.push_back({0, 1, 0});
    Mesh ordered = mesh;
    order_for_locality(ordered);
    REQUIRE(ordered.positions.size() == mesh.positions.size());
    REQUIRE(ordered.triangles.size() == mesh.triangles.size());
    REQUIRE(triangle_keys(ordered) == triangle_keys(mesh));
    REQUIRE(ordered.positions.back() == glm::vec3(9, 9, 9));
    // Neighbouring triangles now use neighbouring vertices: the jump from one triangle's first
    // vertex to the next one's shrinks by more than an order of magnitude.
    REQUIRE(mean_vertex_jump(ordered) * 10.0 < mean_vertex_jump(mesh));
}
