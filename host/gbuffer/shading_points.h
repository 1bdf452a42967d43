// Stage 3, the G-buffer: vertices and faces packed as one-row G-buffers, for Gouraud and flat shading.
//
// The Shader interface shades any G-buffer, so lighting a list of points is shading a G-buffer
// one pixel high. Gouraud shading, as OpenGL's fixed function does it:
//
//     VertexShadingPoints vertices = pack_vertex_points(view);
//     shader.shade(vertices.points, inputs, request, vertex_colors);     // one color per point
//     rasterizer.draw_vertex_colors(view, vertices, point_colors_of(vertex_colors), background, frame);
//
// and flat shading the same way with pack_face_points and Rasterizer::draw_face_colors.
#pragma once

#include "gbuffer/gbuffer.h"
#include "geometry/view_geometry.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <vector>

namespace phongcl {

struct VertexShadingPoints {
    // One row: each point's eye-space position, unit normal and material index. A vertex
    // shared by triangles of different materials becomes one point per material.
    GBuffer points;
    // Per object, per triangle: the points its three corners are lit at (parallel to the mesh's
    // triangles, corners in the same order).
    std::vector<std::vector<glm::uvec3>> front_corners;
    // The points of the object's kept back faces under two-sided lighting: the same vertices
    // with their normals flipped and the back material (OpenGL lights both sides of every
    // vertex and picks per face). Empty for an object that culls back faces, or when the light
    // model is one-sided.
    std::vector<std::vector<glm::uvec3>> back_corners;
};

VertexShadingPoints pack_vertex_points(const ViewGeometry& view);

struct FaceShadingPoints {
    // One row, one point per triangle of every object, in order: the triangle's eye-space
    // centroid, its unit geometric normal (outward; toward the viewer on a back face the object
    // keeps under two-sided lighting) and the material of the face the viewer sees. A degenerate triangle gets the mean of
    // its vertex normals.
    GBuffer points;
    std::vector<std::size_t> first_face;  // per object: the point of its triangle 0
};

FaceShadingPoints pack_face_points(const ViewGeometry& view);

// The colors lit at a list of shading points, one entry per point in each plane: what the
// rasterizer interpolates (Gouraud) or fills (flat). It only points at planes someone else owns
// (the color planes of a shaded one-row image, say), so handing colors over copies nothing,
// and the rasterizer needs to know nothing of how they were lit.
struct PointColors {
    const float* red = nullptr;
    const float* green = nullptr;
    const float* blue = nullptr;
    std::size_t count = 0;
};

}  // namespace phongcl
