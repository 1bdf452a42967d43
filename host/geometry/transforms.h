// Stage 2, geometry: the modeling, viewing and projection transforms, as OpenGL defines them.
//
// Spaces, in pipeline order: object (a mesh's own coordinates) → world (the scene's) → view
// (eye space: camera at the origin looking down −z, +y up) → clip (homogeneous, before the
// divide) → NDC (x, y, z in [−1, 1]) → window (pixels, row 0 at the top; depth in [0, 1]).
#pragma once

#include "scene/camera_matrices.h"  // view_from_world, clip_from_view
#include "scene/scene.h"

#include <glm/glm.hpp>

namespace phongcl {

// M = T · Rz · Ry · Rx · S (scene.h's order): scale first, then rotate about x, y, z, then translate.
glm::mat4 world_from_object(const Transform& transform);

// The matrix that carries normals along with `view_from_object`: the inverse transpose of its
// upper 3×3, so a non-uniform scale tilts normals the way it tilts the surface.
glm::mat3 normal_view_from_object(const glm::mat4& view_from_object);

// True when the transform mirrors (negative determinant): it turns counter-clockwise triangles
// clockwise, so the rasterizer swaps its notion of front to keep outward faces in front.
bool is_mirroring(const glm::mat4& transform);

// The camera of one render: what the rasterizer needs, and what a saved G-buffer records.
struct CameraTransforms {
    glm::mat4 view_from_world{1.0f};
    glm::mat4 clip_from_view{1.0f};
    float near = 0.1f;  // eye-space distances of the near and far planes
    float far = 100.0f;
    bool orthographic = false;
};

// The camera's transforms for an image of width × height pixels. Throws InputError naming the
// scene file and the camera key when the camera is degenerate (eye on the target, up along the
// view direction, near ≤ 0 or far ≤ near, fovy outside (0, 180), empty ortho bounds).
CameraTransforms camera_transforms(const Scene& scene);

}  // namespace phongcl
