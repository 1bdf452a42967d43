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

    // First pass: one point per (vertex, material) pair, numbered in order of first use.
    struct Point {
        std::size_t object;
        std::uint32_t vertex;
        std::uint32_t material;
    };
    std::vector<Point> points;
    for (std::size_t o = 0; o < view.objects.size(); ++o) {
        const ViewObject& object = view.objects[o];
        const Mesh& mesh = *object.mesh;
        constexpr std::uint32_t kNone = ~0u;
        std::vector<std::uint32_t> first_point(mesh.positions.size(), kNone);
        std::unordered_map<std::uint64_t, std::uint32_t> other_points;  // (vertex, material) beyond the first
        auto point_of = [&](std::uint32_t vertex, std::uint32_t material) {
            std::uint32_t& first = first_point[vertex];
            if (first == kNone) {
                first = static_cast<std::uint32_t>(points.size());
                points.push_back({o, vertex, material});
                return first;
            }
            if (points[first].material == material) return first;
            const std::uint64_t key = std::uint64_t(vertex) << 32 | material;
            auto [it, added] = other_points.emplace(key, static_cast<std::uint32_t>(points.size()));
            if (added) points.push_back({o, vertex, material});
            return it->second;
        };
        auto& corners = out.front_corners[o];
        corners.resize(mesh.triangles.size());
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            const std::uint32_t material = object.triangle_material(t);
            const glm::uvec3 tri = mesh.triangles[t];
            corners[t] = glm::uvec3(point_of(tri.x, material), point_of(tri.y, material), point_of(tri.z, material));
        }
    }
    // Back copies follow all front points: the same (vertex, material) pairs, normals negated.
    std::vector<std::size_t> points_of_object(view.objects.size(), 0);
    for (const Point& p : points) ++points_of_object[p.object];
    std::vector<std::uint32_t> back_base(view.objects.size(), 0);
    std::size_t total = points.size();
    for (std::size_t o = 0; o < view.objects.size(); ++o) {
        if (!lights_back_faces(view, view.objects[o])) continue;
        back_base[o] = static_cast<std::uint32_t>(total);
        total += points_of_object[o];
    }

    out.points.resize(static_cast<int>(total), 1);
    std::vector<std::uint32_t> back_of(points.size(), 0);
    std::vector<std::uint32_t> next_back(back_base);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Point& p = points[i];
        const ViewObject& object = view.objects[p.object];
        const glm::vec3 pos = object.pos_view[p.vertex], n = object.normal_view[p.vertex];
        out.points.set(i, pos, n, p.material);
        if (lights_back_faces(view, object)) {
            back_of[i] = next_back[p.object]++;
            out.points.set(back_of[i], pos, -n, p.material);
        }
    }
    for (std::size_t o = 0; o < view.objects.size(); ++o) {
        if (!lights_back_faces(view, view.objects[o])) continue;
        const auto& front = out.front_corners[o];
        auto& back = out.back_corners[o];
        back.resize(front.size());
        for (std::size_t t = 0; t < front.size(); ++t)
            back[t] = glm::uvec3(back_of[front[t].x], back_of[front[t].y], back_of[front[t].z]);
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
            if (lights_back_faces(view, object)) {
                const glm::vec3 toward_viewer = view.camera.orthographic ? glm::vec3(0, 0, 1) : -centroid;
                if (glm::dot(n, toward_viewer) < 0.0f) n = -n;
            }
            out.points.set(out.first_face[o] + t, centroid, n, object.triangle_material(t));
        }
    }
    return out;
}

}  // namespace phongcl
