// Stage 2, geometry: clipping triangles in homogeneous clip space, before the perspective divide.
//
// Blinn & Newell: a point (x, y, z, w) is inside a plane when a linear function of it is ≥ 0,
// so clipping happens where straight lines are still straight and w > 0 is not yet assumed.
// The near (z ≥ −w) and far (z ≤ w) planes are clipped exactly, so nothing behind the camera
// ever reaches the divide. The sides use a guard band: the rasterizer only scans pixels inside
// the viewport, so triangles may poke out of it; only beyond |x|, |y| = kGuardBand·w (eight times
// the viewport's half-size from its center) are they clipped, against those guard planes, which
// keeps every window coordinate within 4.5 × the image size and the rasterizer's fixed-point
// edge functions far from overflow. Almost no triangle reaches the guard planes.
#pragma once

#include <glm/glm.hpp>

#include <array>

namespace phongcl {

inline constexpr float kGuardBand = 8.0f;

// Outcode bits: the planes a clip-space point lies outside of.
enum ClipPlaneBit : unsigned {
    kClipNear = 1u << 0,    // z < −w
    kClipFar = 1u << 1,     // z > w
    kClipLeft = 1u << 2,    // x < −kGuardBand·w
    kClipRight = 1u << 3,   // x > kGuardBand·w
    kClipBottom = 1u << 4,  // y < −kGuardBand·w
    kClipTop = 1u << 5,     // y > kGuardBand·w
    kClipPlanes = 0x3Fu,    // the planes triangles are clipped against
    // Outside the viewport itself (|x| or |y| > w): never clipped against, only used to drop a
    // triangle whose three vertices are all beyond the same side.
    kViewLeft = 1u << 6,
    kViewRight = 1u << 7,
    kViewBottom = 1u << 8,
    kViewTop = 1u << 9,
};

unsigned clip_outcode(const glm::vec4& clip);

// The most attributes a clipped vertex carries (eye-space position and normal).
inline constexpr int kMaxClipAttributes = 6;
// A triangle clipped by six planes has at most 3 + 6 vertices.
inline constexpr int kMaxClipVertices = 9;

struct ClipVertex {
    glm::vec4 clip;
    std::array<float, kMaxClipAttributes> attributes;
};

using ClipPolygon = std::array<ClipVertex, kMaxClipVertices>;

// Sutherland–Hodgman against every plane in `planes` (ClipPlaneBit values), in bit order.
// Attributes are interpolated linearly in clip space, where they are affine, like the position.
// Each new point is computed from the edge's inside end toward its outside end, so the two
// triangles sharing an edge cut it at bit-identical points and stay watertight. Returns the
// polygon's vertex count: 0 when nothing is left, else 3 to kMaxClipVertices, in the
// triangle's winding order.
int clip_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, unsigned planes,
                  int attribute_count, ClipPolygon& out);

}  // namespace phongcl
