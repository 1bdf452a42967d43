// Stage 4, shading: the bound of what one light can add to any pixel of a tile, the heart of
// light culling (light_culling.h says how the bounds become per-tile lists and why the error
// stays within the budget).
//
// This is the double-precision version, written to be read against the equation; the binning
// evaluates the same bound in float, 16 lights at a time, in kernels/bound_tile_lights.cl,
// and the tests hold that one to this one.
#pragma once

#include "kernels/phongcl_shared.h"
#include "shading/power_approximation.h"

#include <glm/glm.hpp>

namespace phongcl {

// What the lit pixels of a tile span.
struct TileBounds {
    bool lit = false;  // some pixel is lit; a tile without one needs no lights at all
    glm::dvec3 position_min{0.0}, position_max{0.0};
    glm::dvec3 normal_min{0.0}, normal_max{0.0};  // of the unit normals
    double plane_offset_min = 0.0;                // the least N·P over the pixels (N unit, P position)
    double plane_offset_max = 0.0;                // the largest N·P
    glm::dvec3 mirror_min{0.0}, mirror_max{0.0};  // of M = 2(N·V)N − V, the view mirrored about N
    double mirror_offset_min = 0.0;               // the least M·P
    glm::dvec3 ambient_max{0.0}, diffuse_max{0.0}, specular_max{0.0};
    glm::dvec3 diffuse_min{0.0};
    double shininess_min = 0.0;

    void merge(const TileBounds& other);
};

// How the equation is evaluated, as far as the bounds need to know.
struct CullingModel {
    bool local_viewer = false;
    bool blinn = false;
    // Whether the kernel sums point lights' ambient per pixel (else the host folded it, and
    // dropping a point light does not drop its ambient).
    bool point_ambient_in_loop = true;
    PowerApproximation power = PowerApproximation::exact;
    // For an approximate power: its largest error over the scene's shininess values, added
    // to the highlight's bound.
    double power_error = 0.0;
};

// The kernel loop a light is summed in (they differ in what the host folded into the light).
enum class LightLoop { directional, point, spot };

// A cone of directions: every direction within `angle` of the unit `axis`, with the angle's
// cosine and sine kept instead of the angle, so composing cones needs no trigonometry.
struct Cone {
    glm::dvec3 axis{0.0, 0.0, 1.0};
    double cos = 1.0, sin = 0.0;
    bool full = false;  // every direction

    static Cone everything();
    static Cone around(const glm::dvec3& axis, double cos_angle);
};

// Everything about a tile that the bound needs, worked out once per tile, not per light.
struct PreparedTile {
    bool lit = false;
    glm::dvec3 lo{0.0}, hi{0.0}, center{0.0};
    double radius = 0.0;
    // Lights nearer than this also get the cones' bound (see kNearRadii): a little beyond
    // kNearRadii radii, so that wherever the float kernel takes them, this does too.
    double near_distance = 0.0;
    double offset_slack = 0.0;  // on N·P and M·P, which the kernel rounds in float
    Cone normals;               // with slack
    double normal_chord = 2.0;  // |N − a| for every N of the cone
    double plane_offset_min = 0.0, plane_offset_max = 0.0;
    Cone mirrors;               // of M, with slack
    double mirror_chord = 2.0;
    double mirror_offset_min = 0.0;
    glm::dvec3 ka{0.0}, kd{0.0}, ks{0.0};
    glm::dvec3 kd_min{0.0};
    unsigned whole_shininess = 0;  // floor of the smallest shininess: x^q ≤ x^floor(q) on [0, 1]
    // The cones are worked out for lights at any distance, not only near ones: the tile's
    // normals or mirrored views spread, so the offset bounds say little.
    bool spread = false;
};

PreparedTile prepare_tile(const TileBounds& tile);

// Below this distance, in tile radii, the cones of L from the tile are wide enough that the
// offset bounds are weak, and both are worked out (each is an upper bound: the least wins).
// The kernel decides it in float, from a shrunk distance to a box rounded outward and a
// radius rounded up, so it may take the cones a hair beyond this distance; the double
// version takes them out to PreparedTile::near_distance, which covers that, and so is never
// the larger of the two where they choose differently.
constexpr double kNearRadii = 4.0;

// An upper bound, per channel, of what `light` (packed as the kernel reads it) adds to the
// unclamped sum at any lit pixel of the tile: 0 exactly when it adds nothing there.
glm::dvec3 light_bound(const PhongclLight& light, LightLoop kind, const PreparedTile& tile, const CullingModel& model);
glm::dvec3 light_bound(const PhongclLight& light, LightLoop kind, const TileBounds& tile, const CullingModel& model);

// A lower bound, per channel, of what `light` adds at every lit pixel of the tile: for a point
// light its diffuse term alone, with the attenuation at the box's farthest point, N·L from the
// light's least height over the pixels' tangent planes over that distance, and the tile's
// least kd (the ambient and the highlight are ≥ 0 and left out); 0 for the other kinds and
// where that height is not positive. For a far light it comes within about 3·(tile size) /
// (distance) of light_bound, so dropped lights can be charged to the budget by the width of
// their range rather than by their upper bound (light_culling.h).
glm::dvec3 light_lower_bound(const PhongclLight& light, LightLoop kind, const PreparedTile& tile);

}  // namespace phongcl
