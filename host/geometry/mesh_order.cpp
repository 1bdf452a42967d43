// Stage 2, geometry: reordering a mesh's triangles and vertices for memory locality.
#include "geometry/mesh_order.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace phongcl {
namespace {

// Spreads the low 10 bits of v so that two zero bits separate each.
std::uint32_t spread_bits(std::uint32_t v) {
    v &= 0x3FFu;
    v = (v | (v << 16)) & 0x030000FFu;
    v = (v | (v << 8)) & 0x0300F00Fu;
    v = (v | (v << 4)) & 0x030C30C3u;
    v = (v | (v << 2)) & 0x09249249u;
    return v;
}

}  // namespace

void order_for_locality(Mesh& mesh) {
    const std::size_t triangle_count = mesh.triangles.size();
    if (triangle_count < 2) return;
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const glm::vec3& p : mesh.positions)
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const glm::vec3 extent = glm::max(hi - lo, glm::vec3(1e-30f));

    std::vector<std::uint32_t> key(triangle_count);
    for (std::size_t t = 0; t < triangle_count; ++t) {
        const glm::uvec3 tri = mesh.triangles[t];
        const glm::vec3 centroid = (mesh.positions[tri.x] + mesh.positions[tri.y] + mesh.positions[tri.z]) / 3.0f;
        const glm::vec3 cell = glm::clamp((centroid - lo) / extent, 0.0f, 1.0f) * 1023.0f;  // NaN clamps to 0
        key[t] = spread_bits(std::uint32_t(cell.x)) | spread_bits(std::uint32_t(cell.y)) << 1 |
                 spread_bits(std::uint32_t(cell.z)) << 2;
    }
    std::vector<std::uint32_t> order(triangle_count);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });

    constexpr std::uint32_t kUnused = ~0u;
    std::vector<std::uint32_t> new_index(mesh.positions.size(), kUnused);
    std::vector<std::uint32_t> old_of_new;
    old_of_new.reserve(mesh.positions.size());
    std::vector<glm::uvec3> triangles(triangle_count);
    std::vector<std::uint32_t> triangle_material(mesh.triangle_material.empty() ? 0 : triangle_count);
    for (std::size_t i = 0; i < triangle_count; ++i) {
        const glm::uvec3 tri = mesh.triangles[order[i]];
        for (int k = 0; k < 3; ++k) {
            std::uint32_t& index = new_index[tri[k]];
            if (index == kUnused) {
                index = static_cast<std::uint32_t>(old_of_new.size());
                old_of_new.push_back(tri[k]);
            }
            triangles[i][k] = index;
        }
        if (!triangle_material.empty()) triangle_material[i] = mesh.triangle_material[order[i]];
    }
    // Vertices no triangle uses keep their relative order at the end.
    for (std::uint32_t v = 0; v < mesh.positions.size(); ++v)
        if (new_index[v] == kUnused) old_of_new.push_back(v);

    std::vector<glm::vec3> positions(old_of_new.size()), normals(mesh.normals.empty() ? 0 : old_of_new.size());
    for (std::size_t v = 0; v < old_of_new.size(); ++v) {
        positions[v] = mesh.positions[old_of_new[v]];
        if (!normals.empty()) normals[v] = mesh.normals[old_of_new[v]];
    }
    mesh.positions = std::move(positions);
    mesh.normals = std::move(normals);
    mesh.triangles = std::move(triangles);
    mesh.triangle_material = std::move(triangle_material);
}

}  // namespace phongcl
