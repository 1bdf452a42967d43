// Stage 3, the G-buffer: vertices and faces packed as one-row G-buffers, for Gouraud and flat shading.
#include "gbuffer/shading_points.h"

#include <cmath>
#include <unordered_map>

namespace phongcl {
namespace {

bool lights_back_faces(const ViewGeometry& view, const ViewObject& object) {
    return view.two_side && object.cull != CullFace::back;
}

}  // namespace

VertexShadingPoints pack_vertex_points(const ViewGeometry& view) {
    VertexShadingPoints out;
    out.front_corners.resize(view.objects.size());
    out.back_corners.resize(view.objects.size());

    // One point per (vertex, material) pair of an object's faces on one side, numbered in order
    // of first use; every object's front points come first, then the back points of the
    // objects that light back faces, object by object.
    struct Point {
        std::size_t object;
        std::uint32_t vertex;
        std::uint32_t material;
        bool back;  // lit with the normal negated
    };
    std::vector<Point> points;
    auto number_corners = [&](std::size_t o, bool back, std::vector<glm::uvec3>& corners) {
        const ViewObject& object = view.objects[o];
        const Mesh& mesh = *object.mesh;
        constexpr std::uint32_t kNone = ~0u;
        std::vector<std::uint32_t> first_point(mesh.positions.size(), kNone);
        std::unordered_map<std::uint64_t, std::uint32_t> other_points;  // (vertex, material) beyond the first
        auto point_of = [&](std::uint32_t vertex, std::uint32_t material) {
            std::uint32_t& first = first_point[vertex];
            if (first == kNone) {
                first = static_cast<std::uint32_t>(points.size());
                points.push_back({o, vertex, material, back});
                return first;
            }
            if (points[first].material == material) return first;
            const std::uint64_t key = std::uint64_t(vertex) << 32 | material;
            auto [it, added] = other_points.emplace(key, static_cast<std::uint32_t>(points.size()));
            if (added) points.push_back({o, vertex, material, back});
            return it->second;
        };
        corners.resize(mesh.triangles.size());
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            const std::uint32_t material = object.face_material(t, !back, view.two_side);
            const glm::uvec3 tri = mesh.triangles[t];
            corners[t] = glm::uvec3(point_of(tri.x, material), point_of(tri.y, material), point_of(tri.z, material));
        }
    };
    for (std::size_t o = 0; o < view.objects.size(); ++o) number_corners(o, false, out.front_corners[o]);
    for (std::size_t o = 0; o < view.objects.size(); ++o)
        if (lights_back_faces(view, view.objects[o])) number_corners(o, true, out.back_corners[o]);

    out.points.resize(static_cast<int>(points.size()), 1);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Point& p = points[i];
        const ViewObject& object = view.objects[p.object];
        const glm::vec3 n = object.normal_view[p.vertex];
        out.points.set(i, object.pos_view[p.vertex], p.back ? -n : n, p.material);
    }
    return out;
}

FaceShadingPoints pack_face_points(const ViewGeometry& view) {
    FaceShadingPoints out;
    std::size_t total = 0;
    for (const ViewObject& object : view.objects) {
        out.first_face.push_back(total);
        total += object.mesh->triangles.size();
    }
    out.points.resize(static_cast<int>(total), 1);
    for (std::size_t o = 0; o < view.objects.size(); ++o) {
        const ViewObject& object = view.objects[o];
        const Mesh& mesh = *object.mesh;
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            const glm::uvec3 tri = mesh.triangles[t];
            const glm::vec3 p0 = object.pos_view[tri.x], p1 = object.pos_view[tri.y], p2 = object.pos_view[tri.z];
            const glm::vec3 centroid = (p0 + p1 + p2) / 3.0f;
            glm::vec3 n = glm::cross(p1 - p0, p2 - p0);
            const float length = glm::length(n);
            if (length > 0.0f && std::isfinite(length)) {
                n = (object.mirrored ? -n : n) / length;
            } else {
                n = object.normal_view[tri.x] + object.normal_view[tri.y] + object.normal_view[tri.z];
                const float mean_length = glm::length(n);
                n = mean_length > 0.0f && std::isfinite(mean_length) ? n / mean_length : glm::vec3(0, 0, 1);
            }
            bool front_face = true;
            if (lights_back_faces(view, object)) {
                const glm::vec3 toward_viewer = view.camera.orthographic ? glm::vec3(0, 0, 1) : -centroid;
                front_face = glm::dot(n, toward_viewer) >= 0.0f;
                if (!front_face) n = -n;
            }
            out.points.set(out.first_face[o] + t, centroid, n, object.face_material(t, front_face, view.two_side));
        }
    }
    return out;
}

}  // namespace phongcl
