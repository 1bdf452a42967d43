// Stage 2, geometry: how finely to cut a sphere so its outline is true to half a pixel.
#include "geometry/sphere_tessellation.h"

#include "geometry/primitives.h"

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace phongcl {

double sphere_max_deviation(int segments) {
    segments = std::clamp(segments, kMinSphereSegments, kMaxSphereSegments);
    const int rings = std::max(2, segments / 2);
    const double pi = glm::pi<double>();
    // A band between polar angles φ1 and φ2 and one longitude step is a planar isosceles
    // trapezoid (a triangle at the poles). Its plane contains the midpoints of its two
    // horizontal edges, which lie in the band's mid-meridian at (c·sin φ, cos φ), c = cos(π/n);
    // the plane's distance from the center is that line's distance from the origin.
    const double c = std::cos(pi / segments);
    double least = std::numeric_limits<double>::infinity();
    for (int r = 0; r < rings; ++r) {
        const double phi1 = pi * r / rings, phi2 = pi * (r + 1) / rings;
        const double u1 = c * std::sin(phi1), z1 = std::cos(phi1);
        const double u2 = c * std::sin(phi2), z2 = std::cos(phi2);
        const double distance = std::abs(u1 * z2 - z1 * u2) / std::hypot(u2 - u1, z2 - z1);
        least = std::min(least, distance);
    }
    return 1.0 - least;
}

double max_pixels_per_unit(const Camera& camera, int width, int height, const glm::vec3& center_world,
                           float radius) {
    if (camera.ortho) {
        const glm::vec4& b = *camera.ortho;
        return std::max(double(width) / std::abs(double(b.y) - b.x), double(height) / std::abs(double(b.w) - b.z));
    }
    const double tan_half = std::tan(double(camera.fovy) * glm::pi<double>() / 360.0);
    const double aspect = double(width) / double(height);
    const double focal_pixels = double(height) / (2.0 * tan_half);
    const double corner_stretch = 1.0 + tan_half * tan_half * (1.0 + aspect * aspect);
    const double distance = std::max(double(glm::length(center_world - camera.eye)) - double(radius),
                                     double(camera.near));
    return focal_pixels * corner_stretch / distance;
}

int sphere_segments_for_view(const Camera& camera, int width, int height, const Transform& transform) {
    const float radius = std::max({std::abs(transform.scale.x), std::abs(transform.scale.y), std::abs(transform.scale.z)});
    const double pixels = double(radius) * max_pixels_per_unit(camera, width, height, transform.translate, radius);
    for (int n = 8; n < kMaxSphereSegments; n += 2)
        if (sphere_max_deviation(n) * pixels <= kSphereSilhouetteTolerancePixels) return n;
    return kMaxSphereSegments;
}

}  // namespace phongcl
