// Stage 2, geometry: the procedural primitives a scene names instead of an OBJ file.
#include "geometry/primitives.h"

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>

namespace phongcl {
namespace {

// One square face, center c, spanned by u and v (u × v = the outward normal), cut into n².
void add_square(Mesh& mesh, const glm::vec3& c, const glm::vec3& u, const glm::vec3& v, int n) {
    const glm::vec3 normal = glm::cross(u, v);
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const float s = -1.0f + 2.0f * float(i) / float(n);
            const float t = -1.0f + 2.0f * float(j) / float(n);
            mesh.positions.push_back(c + s * u + t * v);
            mesh.normals.push_back(normal);
        }
    const auto row = static_cast<std::uint32_t>(n + 1);
    for (std::uint32_t j = 0; j < std::uint32_t(n); ++j)
        for (std::uint32_t i = 0; i < std::uint32_t(n); ++i) {
            const std::uint32_t a = base + j * row + i;  // (s, t); b = (s+1, t), d = (s, t+1)
            const std::uint32_t b = a + 1, d = a + row, e = d + 1;
            mesh.triangles.emplace_back(a, b, e);  // (u) × (u + v) = u × v: outward
            mesh.triangles.emplace_back(a, e, d);  // (u + v) × (v) = u × v
        }
}

}  // namespace

Mesh make_sphere(int segments) {
    segments = std::clamp(segments, kMinSphereSegments, kMaxSphereSegments);
    const int rings = std::max(2, segments / 2);
    const double pi = glm::pi<double>();
    Mesh mesh;
    mesh.positions.emplace_back(0.0f, 1.0f, 0.0f);
    for (int r = 1; r < rings; ++r) {
        const double polar = pi * r / rings;  // from +y
        for (int s = 0; s < segments; ++s) {
            const double azimuth = 2.0 * pi * s / segments;  // from +z toward +x
            mesh.positions.emplace_back(float(std::sin(polar) * std::sin(azimuth)), float(std::cos(polar)),
                                        float(std::sin(polar) * std::cos(azimuth)));
        }
    }
    mesh.positions.emplace_back(0.0f, -1.0f, 0.0f);
    for (const glm::vec3& p : mesh.positions) mesh.normals.push_back(glm::normalize(p));

    // Seen from outside, azimuth grows counter-clockwise about +y, so going down a ring and then
    // along it turns left: (upper s, lower s, lower s+1) is counter-clockwise.
    const auto seg = static_cast<std::uint32_t>(segments);
    auto ring_vertex = [seg](int ring, std::uint32_t s) { return 1 + std::uint32_t(ring - 1) * seg + s % seg; };
    const auto south = static_cast<std::uint32_t>(mesh.positions.size() - 1);
    for (std::uint32_t s = 0; s < seg; ++s) mesh.triangles.emplace_back(0u, ring_vertex(1, s), ring_vertex(1, s + 1));
    for (int r = 1; r + 1 < rings; ++r)
        for (std::uint32_t s = 0; s < seg; ++s) {
            const std::uint32_t a = ring_vertex(r, s), b = ring_vertex(r, s + 1);
            const std::uint32_t c = ring_vertex(r + 1, s), d = ring_vertex(r + 1, s + 1);
            mesh.triangles.emplace_back(a, c, d);
            mesh.triangles.emplace_back(a, d, b);
        }
    for (std::uint32_t s = 0; s < seg; ++s)
        mesh.triangles.emplace_back(south, ring_vertex(rings - 1, s + 1), ring_vertex(rings - 1, s));
    return mesh;
}

Mesh make_plane(int subdivisions) {
    Mesh mesh;
    add_square(mesh, glm::vec3(0.0f), glm::vec3(0, 0, 1), glm::vec3(1, 0, 0),
               std::clamp(subdivisions, 1, kMaxPlaneSubdivisions));
    return mesh;
}

Mesh make_box(int subdivisions) {
    const int n = std::clamp(subdivisions, 1, kMaxPlaneSubdivisions);
    const glm::vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    Mesh mesh;
    add_square(mesh, x, y, z, n);
    add_square(mesh, -x, z, y, n);
    add_square(mesh, y, z, x, n);
    add_square(mesh, -y, x, z, n);
    add_square(mesh, z, x, y, n);
    add_square(mesh, -z, y, x, n);
    return mesh;
}

}  // namespace phongcl
