// Stage 2, geometry: how finely to cut a sphere so its outline is true to half a pixel.
//
// The rule: a UV sphere with n segments is a convex polyhedron inscribed in the unit sphere
// that contains the ball of radius 1 − δ(n), where δ(n) = 1 − (the least distance from the
// center to the plane of any of its faces). Its silhouette therefore lies between the
// silhouettes of those two balls, at most δ(n)·r world units inside the true one. A world
// length at eye distance d covers at most k/d pixels, k = (H / (2·tan(fovy/2))) ·
// (1 + tan²(fovy/2)·(1 + aspect²)): the focal length in pixels times the stretch 1/cos²α of a
// perspective image at its corner, the worst place in the frame. With d the distance from the
// eye to the sphere's nearest point (at least the near plane), n is the least even count with
// δ(n)·r·k/d ≤ 0.5 pixel (orthographic: k/d becomes the pixels per unit of the ortho bounds).
// The error falls as (π/n)², so a sphere filling a 1080-line frame needs about 100 segments.
#pragma once

#include "scene/scene.h"

#include <glm/glm.hpp>

namespace phongcl {

// The silhouette error a rendered sphere may have, in pixels.
inline constexpr double kSphereSilhouetteTolerancePixels = 0.5;

// δ(n) for a unit sphere cut by make_sphere(n): 1 − the least distance from the center to a face.
double sphere_max_deviation(int segments);

// The largest number of pixels one world unit can span on the surface of a sphere of radius
// `radius` centered at `center_world`, anywhere in the frame.
double max_pixels_per_unit(const Camera& camera, int width, int height, const glm::vec3& center_world,
                           float radius);

// The segments make_sphere needs for the sphere of this object transform to be within
// kSphereSilhouetteTolerancePixels of the true sphere in this view; at most kMaxSphereSegments.
int sphere_segments_for_view(const Camera& camera, int width, int height, const Transform& transform);

}  // namespace phongcl
