// Stage 4, shading: tiled light culling; see light_culling.h for the guarantee.
#include "shading/light_culling.h"

#include "errors.h"
#include "support/worker_pool.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace phongcl {

namespace {

// Fine tiles per coarse tile along each axis.
constexpr unsigned kCoarseFactor = 8;

// The bounds are worked out in double from float data the kernel also rounds its own way
// (normals through rsqrt, L through rsqrt, attenuation through a float division), so every
// cone is widened by this angle and every bound scaled up by kBoundScale. Both dwarf float
// rounding (about 1e-7 relative) and cost nothing measurable in culled lights.
constexpr double kAngleSlack = 1e-5;
constexpr double kBoundScale = 1.0 + 1e-5;

glm::dvec3 to_d(const phongcl_float4& v) { return {v.s[0], v.s[1], v.s[2]}; }

// A cone of directions: every direction within `angle` of the unit `axis`, with the angle's
// cosine and sine kept instead of the angle, so composing cones needs no trigonometry.
struct Cone {
    glm::dvec3 axis{0.0, 0.0, 1.0};
    double cos = 1.0, sin = 0.0;
    bool full = false;  // every direction

    static Cone everything() {
        Cone c;
        c.full = true;
        c.cos = -1.0;
        return c;
    }
    static Cone around(const glm::dvec3& axis, double cos_angle) {
        Cone c;
        c.axis = axis;
        c.cos = std::clamp(cos_angle, -1.0, 1.0);
        c.sin = std::sqrt(std::max(0.0, 1.0 - c.cos * c.cos));
        c.full = c.cos <= -1.0;
        return c;
    }
};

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

bool all_zero(const glm::dvec3& v) { return v.x == 0.0 && v.y == 0.0 && v.z == 0.0; }

double largest_channel(const glm::dvec3& v) { return std::max(v.x, std::max(v.y, v.z)); }

}  // namespace

std::size_t TileGrid::tile_of_item(std::size_t item) const {
    const std::size_t first = item * PHONGCL_PIXELS_PER_ITEM;
    const std::size_t row = first / std::size_t(width), column = first % std::size_t(width);
    return (row / tile_size) * tiles_x + column / tile_size;
}

TileGrid make_tile_grid(int width, int height, unsigned tile_size) {
    if (width <= 0 || height <= 0 || tile_size == 0)
        throw InternalError("make_tile_grid: an empty frame or tile");
    TileGrid grid;
    grid.width = width;
    grid.height = height;
    grid.tile_size = tile_size;
    grid.tiles_x = (unsigned(width) + tile_size - 1) / tile_size;
    grid.tiles_y = (unsigned(height) + tile_size - 1) / tile_size;
    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    grid.items = (pixels + PHONGCL_PIXELS_PER_ITEM - 1) / PHONGCL_PIXELS_PER_ITEM;
    return grid;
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
    mirror_min = glm::min(mirror_min, other.mirror_min);
    mirror_max = glm::max(mirror_max, other.mirror_max);
    mirror_offset_min = std::min(mirror_offset_min, other.mirror_offset_min);
}

namespace {

void keep_min(phongcl_float4& a, const phongcl_float4& b) {
    for (int i = 0; i < 4; ++i) a.s[i] = std::min(a.s[i], b.s[i]);
}
void keep_max(phongcl_float4& a, const phongcl_float4& b) {
    for (int i = 0; i < 4; ++i) a.s[i] = std::max(a.s[i], b.s[i]);
}

}  // namespace

std::vector<TileBounds> merge_item_bounds(const PhongclItemBounds* items, std::size_t count, const TileGrid& grid) {
    // Merged in float as the kernel wrote them (exact: min and max round nothing), then
    // widened to double once per tile.
    std::vector<PhongclItemBounds> merged(grid.tile_count());
    std::vector<char> lit(grid.tile_count(), 0);
    for (std::size_t item = 0; item < count && item < grid.items; ++item) {
        const PhongclItemBounds& b = items[item];
        if (b.position_min.s[3] == 0.0f) continue;  // nothing lit
        const std::size_t tile = grid.tile_of_item(item);
        PhongclItemBounds& m = merged[tile];
        if (!lit[tile]) {
            m = b;
            lit[tile] = 1;
            continue;
        }
        keep_min(m.position_min, b.position_min);
        keep_max(m.position_max, b.position_max);
        keep_min(m.normal_min, b.normal_min);
        keep_max(m.normal_max, b.normal_max);
        keep_max(m.ambient_max, b.ambient_max);
        keep_max(m.diffuse_max, b.diffuse_max);
        m.specular_max.s[3] = std::min(m.specular_max.s[3], b.specular_max.s[3]);  // the least shininess
        for (int i = 0; i < 3; ++i) m.specular_max.s[i] = std::max(m.specular_max.s[i], b.specular_max.s[i]);
        keep_min(m.mirror_min, b.mirror_min);
        keep_max(m.mirror_max, b.mirror_max);
    }
    std::vector<TileBounds> tiles(grid.tile_count());
    for (std::size_t tile = 0; tile < grid.tile_count(); ++tile) {
        if (!lit[tile]) continue;
        const PhongclItemBounds& b = merged[tile];
        TileBounds& t = tiles[tile];
        t.lit = true;
        t.position_min = to_d(b.position_min);
        t.position_max = to_d(b.position_max);
        t.normal_min = to_d(b.normal_min);
        t.normal_max = to_d(b.normal_max);
        t.ambient_max = to_d(b.ambient_max);
        t.diffuse_max = to_d(b.diffuse_max);
        t.specular_max = to_d(b.specular_max);
        t.shininess_min = b.specular_max.s[3];
        t.plane_offset_min = b.normal_min.s[3];
        t.mirror_min = to_d(b.mirror_min);
        t.mirror_max = to_d(b.mirror_max);
        t.mirror_offset_min = b.mirror_min.s[3];
    }
    return tiles;
}

namespace {

// Everything about a tile that light_bound needs, worked out once per tile, not per light.
struct PreparedTile {
    bool lit = false;
    glm::dvec3 lo{0.0}, hi{0.0}, center{0.0};
    double radius = 0.0;
    double offset_slack = 0.0;  // on N·P and M·P, which the kernel rounds in float
    Cone normals;               // with slack
    double normal_chord = 2.0;  // |N − a| for every N of the cone
    double plane_offset_min = 0.0;
    Cone mirrors;               // of M, with slack
    double mirror_chord = 2.0;
    double mirror_offset_min = 0.0;
    glm::dvec3 ka{0.0}, kd{0.0}, ks{0.0};
    unsigned whole_shininess = 0;  // floor of the smallest shininess: x^q ≤ x^floor(q) on [0, 1]
};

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

PreparedTile prepare(const TileBounds& t) {
    PreparedTile p;
    p.lit = t.lit;
    if (!t.lit) return p;
    p.lo = t.position_min;
    p.hi = t.position_max;
    p.center = 0.5 * (p.lo + p.hi);
    p.radius = 0.5 * glm::length(p.hi - p.lo);
    p.offset_slack = 1e-5 * std::max(glm::length(glm::abs(p.lo)), glm::length(glm::abs(p.hi)));
    p.normals = with_slack(cone_of_box(t.normal_min, t.normal_max));
    p.normal_chord = chord_of(p.normals);
    p.plane_offset_min = t.plane_offset_min;
    p.mirrors = with_slack(cone_of_box(t.mirror_min, t.mirror_max));
    p.mirror_chord = chord_of(p.mirrors);
    p.mirror_offset_min = t.mirror_offset_min;
    p.ka = t.ambient_max;
    p.kd = t.diffuse_max;
    p.ks = t.specular_max;
    p.whole_shininess = unsigned(std::clamp(std::floor(t.shininess_min), 0.0, 1024.0));
    return p;
}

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

// Below this distance, in tile radii, the cones of L from the tile are wide enough that the
// offset bounds are weak, and both are worked out (each is an upper bound: the least wins).
constexpr double kNearRadii = 4.0;
// |U − a| above which a tile's normals or mirrored views count as spread (about 6 degrees).
constexpr double kWideChord = 0.1;

glm::dvec3 bound_on(const PhongclLight& light, LightLoop kind, const PreparedTile& tile, const CullingModel& model) {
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
        const bool near = d_min < kNearRadii * tile.radius || tile.normal_chord > kWideChord ||
                          tile.mirror_chord > kWideChord;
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

}  // namespace

glm::dvec3 light_bound(const PhongclLight& light, LightLoop kind, const TileBounds& tile, const CullingModel& model) {
    return bound_on(light, kind, prepare(tile), model);
}

LightLoop LightArray::kind_of(std::size_t index) const {
    if (index < directional) return LightLoop::directional;
    if (index < std::size_t(directional) + point) return LightLoop::point;
    return LightLoop::spot;
}

namespace {

struct Bounded {
    cl_uint index;
    glm::dvec3 bound;
    double key;  // the largest channel: lights are dropped in increasing order of it
};

// Drops from `entries` (in index order) the lights of smallest bound while their sum, added to
// `spent`, stays within `budget` in every channel, and adds the dropped sum to `spent`; the
// rest stay in index order. The same lights as sorting by bound and dropping a prefix, in
// linear time: bounds are bucketed by powers of two below the budget, whole buckets go from
// the smallest up, and only the bucket where the budget runs out is sorted.
void drop_within_budget(std::vector<Bounded>& entries, glm::dvec3& spent, double budget) {
    if (budget <= 0.0 || entries.empty()) return;
    constexpr int kBuckets = 64;
    // Scratch kept per thread: this runs once per tile, thousands of times a frame.
    thread_local std::vector<int> bucket;
    thread_local std::vector<char> dropped;
    bucket.assign(entries.size(), -1);  // -1: larger than the budget, never dropped
    std::array<glm::dvec3, kBuckets> sums{};
    std::array<std::size_t, kBuckets> counts{};
    for (std::size_t k = 0; k < entries.size(); ++k) {
        if (entries[k].key > budget) continue;
        const int halvings = std::min(kBuckets - 1, int(std::floor(std::log2(budget / entries[k].key))));
        bucket[k] = halvings;
        sums[std::size_t(halvings)] += entries[k].bound;
        ++counts[std::size_t(halvings)];
    }
    auto fits = [&](const glm::dvec3& next) { return next.x <= budget && next.y <= budget && next.z <= budget; };
    dropped.assign(entries.size(), 0);
    int whole = kBuckets;  // buckets [whole, kBuckets) are dropped entirely
    while (whole > 0 && fits(spent + sums[std::size_t(whole - 1)])) {
        --whole;
        spent += sums[std::size_t(whole)];
    }
    for (std::size_t k = 0; k < entries.size(); ++k) dropped[k] = bucket[k] >= whole;
    if (whole > 0 && counts[std::size_t(whole - 1)] > 0) {
        std::vector<std::size_t> boundary;
        for (std::size_t k = 0; k < entries.size(); ++k)
            if (bucket[k] == whole - 1) boundary.push_back(k);
        std::sort(boundary.begin(), boundary.end(),
                  [&](std::size_t x, std::size_t y) { return entries[x].key < entries[y].key; });
        for (std::size_t k : boundary) {
            if (!fits(spent + entries[k].bound)) break;
            spent += entries[k].bound;
            dropped[k] = 1;
        }
    }
    std::size_t kept = 0;
    for (std::size_t k = 0; k < entries.size(); ++k)
        if (!dropped[k]) entries[kept++] = entries[k];
    entries.resize(kept);
}

}  // namespace

TileLightLists cull_lights(const LightArray& lights, const std::vector<TileBounds>& tiles, const TileGrid& grid,
                           const CullingModel& model, double error_budget, WorkerPool* pool,
                           double give_up_fraction) {
    if (!(error_budget >= 0.0) || error_budget == std::numeric_limits<double>::infinity())
        throw InternalError("cull_lights: the error budget must be finite and >= 0");
    if (tiles.size() != grid.tile_count()) throw InternalError("cull_lights: one bound per tile");
    const std::vector<PhongclLight>& all = *lights.lights;
    const std::size_t light_count = std::size_t(lights.directional) + lights.point + lights.spot;
    const unsigned coarse_x = (grid.tiles_x + kCoarseFactor - 1) / kCoarseFactor;
    const unsigned coarse_y = (grid.tiles_y + kCoarseFactor - 1) / kCoarseFactor;

    // Pass 1: each coarse tile drops what it can with half the budget.
    const std::size_t coarse_count = std::size_t(coarse_x) * coarse_y;
    std::vector<std::vector<Bounded>> survivors(coarse_count);
    std::vector<glm::dvec3> coarse_spent(coarse_count, glm::dvec3(0.0));
    std::vector<char> coarse_lit(coarse_count, 0);
    auto region_of = [&](std::size_t coarse, unsigned& x0, unsigned& y0, unsigned& x1, unsigned& y1) {
        x0 = unsigned(coarse % coarse_x) * kCoarseFactor;
        y0 = unsigned(coarse / coarse_x) * kCoarseFactor;
        x1 = std::min(grid.tiles_x, x0 + kCoarseFactor);
        y1 = std::min(grid.tiles_y, y0 + kCoarseFactor);
    };
    auto cull_coarse_tile = [&](std::size_t coarse, int) {
        unsigned x0, y0, x1, y1;
        region_of(coarse, x0, y0, x1, y1);
        TileBounds merged;
        for (unsigned y = y0; y < y1; ++y)
            for (unsigned x = x0; x < x1; ++x) merged.merge(tiles[std::size_t(y) * grid.tiles_x + x]);
        const PreparedTile region = prepare(merged);
        if (!region.lit) return;
        coarse_lit[coarse] = 1;
        std::vector<Bounded> entries;
        for (std::size_t i = 0; i < light_count; ++i) {
            const glm::dvec3 b = bound_on(all[i], lights.kind_of(i), region, model);
            if (!all_zero(b)) entries.push_back({cl_uint(i), b, largest_channel(b)});
        }
        drop_within_budget(entries, coarse_spent[coarse], 0.5 * error_budget);
        survivors[coarse] = std::move(entries);
    };
    auto run = [&](std::size_t count, const std::function<void(std::size_t, int)>& work) {
        if (pool)
            pool->run(count, work);
        else
            for (std::size_t c = 0; c < count; ++c) work(c, 0);
    };
    run(coarse_count, cull_coarse_tile);

    // Pass 2: each fine tile bounds only what its coarse tile kept, with the rest of the budget.
    std::vector<PreparedTile> prepared(grid.tile_count());
    for (std::size_t t = 0; t < grid.tile_count(); ++t) prepared[t] = prepare(tiles[t]);
    std::vector<std::vector<cl_uint>> kept(grid.tile_count());
    std::vector<double> dropped_sum(grid.tile_count(), 0.0);
    auto cull_fine_tile = [&](std::size_t t) {
        const std::size_t coarse =
            std::size_t((t / grid.tiles_x) / kCoarseFactor) * coarse_x + (t % grid.tiles_x) / kCoarseFactor;
        std::vector<Bounded> entries;
        entries.reserve(survivors[coarse].size());
        for (const Bounded& s : survivors[coarse]) {
            const glm::dvec3 b = bound_on(all[s.index], lights.kind_of(s.index), prepared[t], model);
            if (!all_zero(b)) entries.push_back({s.index, b, largest_channel(b)});
        }
        glm::dvec3 spent = coarse_spent[coarse];
        drop_within_budget(entries, spent, error_budget);
        dropped_sum[t] = largest_channel(spent);
        kept[t].clear();
        kept[t].reserve(entries.size());
        for (const Bounded& e : entries) kept[t].push_back(e.index);
    };
    std::vector<std::size_t> lit_tiles;
    for (std::size_t t = 0; t < grid.tile_count(); ++t)
        if (tiles[t].lit) lit_tiles.push_back(t);
    constexpr std::size_t kChunk = 16;
    auto cull_fine_tiles = [&](const std::vector<std::size_t>& which) {
        run((which.size() + kChunk - 1) / kChunk, [&](std::size_t chunk, int) {
            for (std::size_t k = chunk * kChunk; k < std::min(which.size(), (chunk + 1) * kChunk); ++k)
                cull_fine_tile(which[k]);
        });
    };

    TileLightLists out;
    // Whether it pays is judged before the fine tiles are done: on the coarse tiles (which keep
    // at least what their fine tiles do), then on a sample of one lit fine tile in 64.
    if (give_up_fraction < 1.0 && light_count > 0 && !lit_tiles.empty()) {
        std::vector<std::size_t> sample;
        std::size_t coarse_kept = 0, lit_coarse = 0;
        for (std::size_t c = 0; c < coarse_count; ++c)
            if (coarse_lit[c]) {
                coarse_kept += survivors[c].size();
                ++lit_coarse;
            }
        if (double(coarse_kept) > 0.97 * double(lit_coarse * light_count)) {
            out.gave_up = true;
            return out;
        }
        for (std::size_t k = 0; k < lit_tiles.size(); k += 64) sample.push_back(lit_tiles[k]);
        cull_fine_tiles(sample);
        std::size_t sampled_kept = 0;
        for (std::size_t t : sample) sampled_kept += kept[t].size();
        if (double(sampled_kept) / double(sample.size() * light_count) > give_up_fraction) {
            out.gave_up = true;
            return out;
        }
    }
    cull_fine_tiles(lit_tiles);

    out.ranges.resize(grid.tile_count());
    std::size_t total = 0;
    for (const std::vector<cl_uint>& k : kept) total += k.size();
    out.indices.reserve(total);
    for (std::size_t t = 0; t < grid.tile_count(); ++t) {
        cl_uint4 range{{cl_uint(out.indices.size()), 0, 0, 0}};
        for (cl_uint i : kept[t]) {
            ++range.s[1 + int(lights.kind_of(i))];
            out.indices.push_back(i);
        }
        out.ranges[t] = range;
        if (tiles[t].lit) ++out.lit_tiles;
        out.largest_dropped_bound = std::max(out.largest_dropped_bound, dropped_sum[t]);
    }
    if (out.lit_tiles > 0) {
        out.mean_kept = double(total) / double(out.lit_tiles);
        out.mean_kept_fraction = light_count ? out.mean_kept / double(light_count) : 0.0;
    }
    if (out.indices.empty()) out.indices.push_back(0);  // a kernel argument cannot be empty
    return out;
}

}  // namespace phongcl
