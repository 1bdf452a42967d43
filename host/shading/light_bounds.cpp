// Stage 4, shading: the bound of one light over one tile; see light_bounds.h.
#include "shading/light_bounds.h"

#include <algorithm>
#include <cmath>

namespace phongcl {

namespace {

// The bounds are worked out in double from float data the kernel also rounds its own way
// (normals through rsqrt, L through rsqrt, attenuation through a float division), so every
// cone is widened by this angle and every bound scaled up by kBoundScale. Both dwarf float
// rounding (about 1e-7 relative) and cost nothing measurable in culled lights.
constexpr double kAngleSlack = 1e-5;
constexpr double kLowerCosMargin = 1e-5;
constexpr double kBoundScale = 1.0 + 1e-5;

glm::dvec3 to_d(const phongcl_float4& v) { return {v.s[0], v.s[1], v.s[2]}; }

// The cone widened by an angle given as its cosine and sine (angles add).
Cone widened(const Cone& cone, double cos_b, double sin_b) {
    if (cone.full) return cone;
    Cone out = cone;
    out.cos = cone.cos * cos_b - cone.sin * sin_b;
    out.sin = cone.sin * cos_b + cone.cos * sin_b;
    if (out.sin < 0.0 || out.cos <= -1.0) return Cone::everything();  // past pi
    return out;
}

Cone widened(const Cone& cone, const Cone& by) {
    if (by.full) return Cone::everything();
    return widened(cone, by.cos, by.sin);
}

// |U − a| above which a tile's normals or mirrored views count as spread (about 6 degrees).
constexpr double kWideChord = 0.1;

const double kSlackCos = std::cos(kAngleSlack), kSlackSin = std::sin(kAngleSlack);

Cone with_slack(const Cone& cone) { return widened(cone, kSlackCos, kSlackSin); }

// The largest cosine between the unit `direction` and any direction of the cone:
// cos(max(0, angle(axis, direction) − angle)).
double largest_cos(const Cone& cone, const glm::dvec3& direction) {
    if (cone.full) return 1.0;
    const double d = std::clamp(glm::dot(cone.axis, direction), -1.0, 1.0);
    if (d >= cone.cos) return 1.0;
    const double sin_d = std::sqrt(std::max(0.0, 1.0 - d * d));
    return d * cone.cos + sin_d * cone.sin;
}

// Directions from the points of a box (bounded by its sphere) toward a point, or from the
// point toward the box when `toward_box`; everything when the point is inside the sphere.
Cone directions_between(const glm::dvec3& center, double radius, const glm::dvec3& point, bool toward_box) {
    const glm::dvec3 v = point - center;
    const double distance = glm::length(v);
    if (!(distance > radius)) return Cone::everything();
    const double sin_angle = radius / distance;
    return Cone::around((toward_box ? -v : v) / distance, std::sqrt(std::max(0.0, 1.0 - sin_angle * sin_angle)));
}

double distance_to_box(const glm::dvec3& point, const glm::dvec3& lo, const glm::dvec3& hi) {
    return glm::length(glm::clamp(point, lo, hi) - point);
}

}  // namespace

Cone Cone::everything() {
    Cone c;
    c.full = true;
    c.cos = -1.0;
    return c;
}

Cone Cone::around(const glm::dvec3& axis, double cos_angle) {
    Cone c;
    c.axis = axis;
    c.cos = std::clamp(cos_angle, -1.0, 1.0);
    c.sin = std::sqrt(std::max(0.0, 1.0 - c.cos * c.cos));
    c.full = c.cos <= -1.0;
    return c;
}

void TileBounds::merge(const TileBounds& other) {
    if (!other.lit) return;
    if (!lit) {
        *this = other;
        return;
    }
    position_min = glm::min(position_min, other.position_min);
    position_max = glm::max(position_max, other.position_max);
    normal_min = glm::min(normal_min, other.normal_min);
    normal_max = glm::max(normal_max, other.normal_max);
    ambient_max = glm::max(ambient_max, other.ambient_max);
    diffuse_max = glm::max(diffuse_max, other.diffuse_max);
    specular_max = glm::max(specular_max, other.specular_max);
    shininess_min = std::min(shininess_min, other.shininess_min);
    plane_offset_min = std::min(plane_offset_min, other.plane_offset_min);
    plane_offset_max = std::max(plane_offset_max, other.plane_offset_max);
    diffuse_min = glm::min(diffuse_min, other.diffuse_min);
    mirror_min = glm::min(mirror_min, other.mirror_min);
    mirror_max = glm::max(mirror_max, other.mirror_max);
    mirror_offset_min = std::min(mirror_offset_min, other.mirror_offset_min);
}

namespace {

// The cone of unit vectors in a box of them: a·u is linear, so its least value over the box
// (at a corner) bounds the angle to the axis for every unit vector inside.
Cone cone_of_box(const glm::dvec3& lo, const glm::dvec3& hi) {
    const glm::dvec3 middle = 0.5 * (lo + hi);
    const double length = glm::length(middle);
    if (!(length > 1e-6)) return Cone::everything();
    const glm::dvec3 a = middle / length;
    double cos_angle = 0.0;
    for (int i = 0; i < 3; ++i) cos_angle += std::min(a[i] * lo[i], a[i] * hi[i]);
    return Cone::around(a, cos_angle);
}

double chord_of(const Cone& cone) { return cone.full ? 2.0 : std::sqrt(std::max(0.0, 2.0 - 2.0 * cone.cos)); }

// x^e for x in [0, 1] and a whole e, by squaring.
double whole_power(double x, unsigned e) {
    double result = 1.0;
    for (; e != 0; e >>= 1, x *= x)
        if (e & 1u) result *= x;
    return result;
}

// max over the tile's pixels of U·(p_L − P)/|p_L − P| for the per-pixel unit vectors U (N or
// M) of a cone with the given least U·P: U·(p_L − P) ≤ a·p_L + |U − a| |p_L| − min U·P, over
// the nearest distance. Far from the tile (or for a tilted floor, which a box cannot tell)
// this is the light's height over the pixels' planes divided by its distance.
double largest_cos_by_offset(const Cone& cone, double chord, double offset_min, const PreparedTile& tile,
                             const glm::dvec3& light_position, double light_distance, double d_min) {
    if (cone.full || !(d_min > 0.0)) return 1.0;
    const double along = glm::dot(cone.axis, light_position) + chord * light_distance - offset_min + tile.offset_slack;
    return std::clamp(along / d_min, 0.0, 1.0);
}

}  // namespace

PreparedTile prepare_tile(const TileBounds& t) {
    PreparedTile p;
    p.lit = t.lit;
    if (!t.lit) return p;
    p.lo = t.position_min;
    p.hi = t.position_max;
    p.center = 0.5 * (p.lo + p.hi);
    p.radius = 0.5 * glm::length(p.hi - p.lo);
    p.offset_slack = 1e-5 * std::max(glm::length(glm::abs(p.lo)), glm::length(glm::abs(p.hi)));
    // The kernel's distance and radius are off by a few float roundings of the coordinates
    // (about 2e-6 of them in all) and its shrink of 1e-5: 1% and offset_slack cover both.
    p.near_distance = kNearRadii * p.radius * 1.01 + p.offset_slack;
    p.normals = with_slack(cone_of_box(t.normal_min, t.normal_max));
    p.normal_chord = chord_of(p.normals);
    p.plane_offset_min = t.plane_offset_min;
    p.plane_offset_max = t.plane_offset_max;
    p.mirrors = with_slack(cone_of_box(t.mirror_min, t.mirror_max));
    p.mirror_chord = chord_of(p.mirrors);
    p.mirror_offset_min = t.mirror_offset_min;
    p.ka = t.ambient_max;
    p.kd = t.diffuse_max;
    p.kd_min = t.diffuse_min;
    p.ks = t.specular_max;
    p.whole_shininess = unsigned(std::clamp(std::floor(t.shininess_min), 0.0, 1024.0));
    p.spread = p.normal_chord > kWideChord || p.mirror_chord > kWideChord;
    return p;
}

glm::dvec3 light_bound(const PhongclLight& light, LightLoop kind, const PreparedTile& tile, const CullingModel& model) {
    if (!tile.lit) return glm::dvec3(0.0);
    const glm::dvec3 light_position = to_d(light.position);

    double weight = 1.0;  // att·spot
    double n_dot_l = 1.0, highlight_base = 1.0;
    bool ambient_in_loop = false;
    if (kind == LightLoop::directional) {
        // One direction; the host folded any spot factor into the colours.
        n_dot_l = largest_cos(tile.normals, light_position);
        highlight_base = largest_cos(tile.mirrors, light_position);
    } else {
        ambient_in_loop = kind == LightLoop::spot || model.point_ambient_in_loop;
        const double d_min = distance_to_box(light_position, tile.lo, tile.hi);
        const double kc = light.attenuation.s[0], kl = light.attenuation.s[1], kq = light.attenuation.s[2];
        const double denominator = kc + kl * d_min + kq * d_min * d_min;
        weight = denominator > 0.0 ? std::min(1.0 / denominator, double(PHONGCL_ATTENUATION_MAX))
                                   : double(PHONGCL_ATTENUATION_MAX);
        const double light_distance = glm::length(light_position);
        n_dot_l = largest_cos_by_offset(tile.normals, tile.normal_chord, tile.plane_offset_min, tile, light_position,
                                        light_distance, d_min);
        highlight_base = largest_cos_by_offset(tile.mirrors, tile.mirror_chord, tile.mirror_offset_min, tile,
                                               light_position, light_distance, d_min);
        // Near the tile, or over a curved one (its N or M spread wide, so the offsets bound
        // little), the cones are worked out too.
        const bool near = d_min < tile.near_distance || tile.spread;
        if (kind == LightLoop::spot || near) {
            const Cone to_light = directions_between(tile.center, tile.radius, light_position, false);
            if (kind == LightLoop::spot) {
                // −L·S over the directions from the light to the box; zero outside the cone.
                // The kernel's float −L·S is off by a few 1e-8 however small the angle, where
                // the angular slack moves a cosine near 1 by almost nothing: hence 1e-6 on c.
                const Cone from_light = with_slack(directions_between(tile.center, tile.radius, light_position, true));
                const double c = std::min(1.0, largest_cos(from_light, to_d(light.spot)) + 1e-6);
                if (c < light.spot.s[3]) return glm::dvec3(0.0);
                const double exponent = light.attenuation.s[3];
                const double x = std::max(c, 0.0);
                weight *= exponent == 0.0 ? 1.0
                          : exponent == std::floor(exponent) ? whole_power(x, unsigned(std::min(exponent, 1024.0)))
                                                               : std::pow(x, exponent);
            }
            if (near) {
                const glm::dvec3 axis = to_light.full ? glm::dvec3(0.0, 0.0, 1.0) : to_light.axis;
                n_dot_l = std::min(n_dot_l, largest_cos(widened(tile.normals, to_light), axis));
                highlight_base = std::min(highlight_base, largest_cos(widened(tile.mirrors, to_light), axis));
            }
        }
    }

    glm::dvec3 bound = ambient_in_loop ? to_d(light.ambient) * tile.ka : glm::dvec3(0.0);
    if (n_dot_l > 0.0) {
        double highlight = 1.0;  // Blinn's N·H is bounded by 1 only
        if (!model.blinn) {
            // x^q falls as q grows on [0, 1]: the smallest shininess bounds every material.
            highlight = whole_power(std::clamp(highlight_base, 0.0, 1.0), tile.whole_shininess);
            if (model.power != PowerApproximation::exact) highlight = std::min(1.0, highlight + model.power_error);
        }
        bound += to_d(light.diffuse) * tile.kd * n_dot_l + to_d(light.specular) * tile.ks * highlight;
    }
    return bound * weight * kBoundScale;
}

glm::dvec3 light_lower_bound(const PhongclLight& light, LightLoop kind, const PreparedTile& tile) {
    if (!tile.lit || kind != LightLoop::point || tile.normals.full) return glm::dvec3(0.0);
    const glm::dvec3 p = to_d(light.position);
    // The farthest point of the box, and the least N·(p_L − P): N·p_L ≥ a·p_L − |N − a| |p_L|
    // and N·P ≤ max N·P.
    const double d_max = glm::length(glm::max(glm::abs(p - tile.lo), glm::abs(p - tile.hi)));
    const double height =
        glm::dot(tile.normals.axis, p) - tile.normal_chord * glm::length(p) - tile.plane_offset_max - tile.offset_slack;
    if (!(height > 0.0) || !(d_max > 0.0)) return glm::dvec3(0.0);
    // Less a margin for the kernel's float N·L, whose rounding is absolute near 0.
    const double n_dot_l = std::min(1.0, height / d_max) - kLowerCosMargin;
    if (!(n_dot_l > 0.0)) return glm::dvec3(0.0);
    const double kc = light.attenuation.s[0], kl = light.attenuation.s[1], kq = light.attenuation.s[2];
    const double denominator = kc + kl * d_max + kq * d_max * d_max;
    const double attenuation = denominator > 0.0 ? std::min(1.0 / denominator, double(PHONGCL_ATTENUATION_MAX))
                                                 : double(PHONGCL_ATTENUATION_MAX);
    return to_d(light.diffuse) * tile.kd_min * (n_dot_l * attenuation / kBoundScale);
}

glm::dvec3 light_bound(const PhongclLight& light, LightLoop kind, const TileBounds& tile, const CullingModel& model) {
    return light_bound(light, kind, prepare_tile(tile), model);
}

}  // namespace phongcl
