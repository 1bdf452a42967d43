// Test support: small scenes and meshes built in code.
#pragma once

#include "scene/mesh.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

namespace phongcl::testing {

inline Scene camera_scene(int width, int height, const glm::vec3& eye = {0, 0, 5},
                          const glm::vec3& target = {0, 0, 0}, float fovy = 45.0f, float near = 0.1f,
                          float far = 100.0f) {
    Scene scene;
    scene.source = "test-scene.json";
    scene.image.width = width;
    scene.image.height = height;
    scene.camera.eye = eye;
    scene.camera.target = target;
    scene.camera.fovy = fovy;
    scene.camera.near = near;
    scene.camera.far = far;
    return scene;
}

// An orthographic camera at the origin looking down −z whose eye space is pixel space:
// x in [0, width] left to right, y in [0, height] bottom to top, so a point (x, y) lands on
// window column x and row height − y.
inline Scene pixel_space_scene(int width, int height) {
    Scene scene = camera_scene(width, height, {0, 0, 0}, {0, 0, -1}, 45.0f, 0.5f, 10.0f);
    scene.camera.ortho = glm::vec4(0.0f, float(width), 0.0f, float(height));
    return scene;
}

inline Object object_with(CullFace cull, const Transform& transform = {}) {
    Object object;
    object.mesh = "test";
    object.cull = cull;
    object.transform = transform;
    return object;
}

// Object i uses G-buffer material i.
inline std::vector<std::vector<std::uint32_t>> material_per_object(std::size_t count) {
    std::vector<std::vector<std::uint32_t>> rows;
    for (std::size_t i = 0; i < count; ++i) rows.push_back({static_cast<std::uint32_t>(i)});
    return rows;
}

inline Mesh triangle_mesh(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles) {
    Mesh mesh;
    mesh.positions = positions;
    mesh.triangles = triangles;
    mesh.normals.assign(positions.size(), glm::vec3(0, 0, 1));
    return mesh;
}

inline double angle_between(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

}  // namespace phongcl::testing
