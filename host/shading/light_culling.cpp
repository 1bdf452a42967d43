// Stage 4, shading: tiled light culling; see light_culling.h for the guarantee.
#include "shading/light_culling.h"

#include "support/worker_pool.h"

#include <algorithm>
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

// The unit normals lie in the tile's box of normals; a·n is linear, so its minimum over the
// box (at a corner) bounds the angle to the axis for every unit normal inside.
Cone normal_cone(const TileBounds& tile) {
    const glm::dvec3 middle = 0.5 * (tile.normal_min + tile.normal_max);
    const double length = glm::length(middle);
    if (!(length > 1e-6)) return Cone::everything();
    const glm::dvec3 a = middle / length;
    double cos_angle = 0.0;
    for (int i = 0; i < 3; ++i) cos_angle += std::min(a[i] * tile.normal_min[i], a[i] * tile.normal_max[i]);
    return Cone::around(a, cos_angle);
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
        throw std::invalid_argument("make_tile_grid: an empty frame or tile");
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
}

std::vector<TileBounds> merge_item_bounds(const std::vector<PhongclItemBounds>& items, const TileGrid& grid) {
    std::vector<TileBounds> tiles(grid.tile_count());
    for (std::size_t item = 0; item < items.size() && item < grid.items; ++item) {
        const PhongclItemBounds& b = items[item];
        if (b.position_min.s[3] == 0.0f) continue;  // nothing lit
        TileBounds t;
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
        tiles[grid.tile_of_item(item)].merge(t);
    }
    return tiles;
}

glm::dvec3 light_bound(const PhongclLight& light, LightLoop kind, const TileBounds& tile, const CullingModel& model) {
    if (!tile.lit) return glm::dvec3(0.0);
    const glm::dvec3 center = 0.5 * (tile.position_min + tile.position_max);
    const double radius = 0.5 * glm::length(tile.position_max - tile.position_min);
    const glm::dvec3 light_position = to_d(light.position);

    // att·spot, and the directions L from the tile's points toward the light.
    double weight = 1.0;
    Cone to_light;
    bool ambient_in_loop = false;
    if (kind == LightLoop::directional) {
        to_light = Cone::around(light_position, 1.0);  // one direction; the host folded att·spot into the colours
    } else {
        ambient_in_loop = kind == LightLoop::spot || model.point_ambient_in_loop;
        const double d = distance_to_box(light_position, tile.position_min, tile.position_max);
        const double kc = light.attenuation.s[0], kl = light.attenuation.s[1], kq = light.attenuation.s[2];
        const double denominator = kc + kl * d + kq * d * d;
        weight = denominator > 0.0 ? std::min(1.0 / denominator, double(PHONGCL_ATTENUATION_MAX))
                                   : double(PHONGCL_ATTENUATION_MAX);
        to_light = directions_between(center, radius, light_position, false);
        if (kind == LightLoop::spot) {
            // −L·S over the directions from the light to the box; zero outside the cone.
            const Cone from_light = with_slack(directions_between(center, radius, light_position, true));
            // The kernel's float −L·S is off by a few 1e-8 however small the angle, where the
            // angular slack moves a cosine near 1 by almost nothing: hence also 1e-6 on c.
            const double c = std::min(1.0, largest_cos(from_light, to_d(light.spot)) + 1e-6);
            if (c < light.spot.s[3]) return glm::dvec3(0.0);
            const double exponent = light.attenuation.s[3];
            weight *= exponent == 0.0 ? 1.0 : std::pow(std::max(c, 0.0), exponent);
        }
    }

    const Cone normals = normal_cone(tile);
    // max N·L: the normal cone widened by the spread of L ...
    double n_dot_l = largest_cos(with_slack(widened(normals, to_light)),
                                 to_light.full ? glm::dvec3(0.0, 0.0, 1.0) : to_light.axis);
    // ... or, for a positional light, N·(p_L − s) / |p_L − s| bounded above and below apart:
    // over a floor the light's height over the nearest point's distance, h/d, where the cone
    // of L from a tile as wide as the distance says nearly 1 (so with att ~ 1/d² the bound
    // falls as 1/d³, and far lights' tails along a tile's edges stay summable).
    if (kind != LightLoop::directional && !normals.full && n_dot_l > 0.0) {
        const Cone n = with_slack(normals);
        const double d_min = distance_to_box(light_position, tile.position_min, tile.position_max);
        if (!n.full && d_min > 0.0) {
            double height = glm::dot(n.axis, light_position);  // max over the box of a·(p_L − s)
            for (int i = 0; i < 3; ++i)
                height -= std::min(n.axis[i] * tile.position_min[i], n.axis[i] * tile.position_max[i]);
            const glm::dvec3 far_corner = glm::max(glm::abs(light_position - tile.position_min),
                                                   glm::abs(light_position - tile.position_max));
            // n = cos φ a + sin φ e with φ ≤ θn: n·w ≤ max(a·w, cos θn a·w) + sin θn |w|.
            double along = (height >= 0.0 ? height : n.cos * height) + n.sin * glm::length(far_corner);
            // The box is blind to a tilted plane; the pixels' own N·P are not:
            // N·(p_L − P) ≤ a·p_L + |N − a| |p_L| − min N·P, with |N − a| ≤ 2 sin(θn/2). The
            // float N·P is off by a few ulps of |P|, hence the slack on it.
            const double extent = std::max(glm::length(glm::abs(tile.position_min)), glm::length(glm::abs(tile.position_max)));
            const double chord = std::sqrt(std::max(0.0, 2.0 - 2.0 * n.cos));
            along = std::min(along, glm::dot(n.axis, light_position) + chord * glm::length(light_position) -
                                        tile.plane_offset_min + 1e-5 * extent);
            n_dot_l = std::min(n_dot_l, std::max(along, 0.0) / d_min);
        }
    }
    glm::dvec3 bound = ambient_in_loop ? to_d(light.ambient) * tile.ambient_max : glm::dvec3(0.0);
    if (n_dot_l > 0.0) {
        double highlight = 1.0;  // Blinn: N·H is bounded by 1 only
        if (!model.blinn) {
            // R·V = L·M with M = 2(N·V)N − V: V mirrored about N. Turning N by δ turns M by
            // 2δ and turning V by ε turns M by ε, so M stays within θv + 2θn of the mirror of
            // the view axis about the normal axis.
            Cone view = Cone::around({0.0, 0.0, 1.0}, 1.0);
            if (model.local_viewer) view = directions_between(center, radius, glm::dvec3(0.0), false);
            Cone mirrored = Cone::everything();
            if (!normals.full && !view.full) {
                const glm::dvec3 a = normals.axis, v = view.axis;
                mirrored = Cone::around(2.0 * glm::dot(a, v) * a - v, 1.0);
                mirrored = widened(widened(widened(mirrored, view), normals), normals);
            }
            const double base = largest_cos(with_slack(widened(mirrored, to_light)),
                                            to_light.full ? glm::dvec3(0.0, 0.0, 1.0) : to_light.axis);
            const double q = tile.shininess_min;
            // x^q falls as q grows on [0, 1], so the smallest shininess bounds every material.
            highlight = q == 0.0 ? 1.0 : std::pow(std::clamp(base, 0.0, 1.0), q);
            if (model.power != PowerApproximation::exact) highlight = std::min(1.0, highlight + model.power_error);
        }
        bound += to_d(light.diffuse) * tile.diffuse_max * n_dot_l + to_d(light.specular) * tile.specular_max * highlight;
    }
    return bound * weight * kBoundScale;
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

// Drops from `entries` the prefix of smallest bounds whose sum, added to `spent`, stays within
// `budget` in every channel; returns what remains, and adds the dropped sum to `spent`.
std::vector<Bounded> drop_within_budget(std::vector<Bounded> entries, glm::dvec3& spent, double budget) {
    if (budget <= 0.0) return entries;
    std::sort(entries.begin(), entries.end(), [](const Bounded& a, const Bounded& b) { return a.key < b.key; });
    std::size_t dropped = 0;
    for (; dropped < entries.size(); ++dropped) {
        const glm::dvec3 next = spent + entries[dropped].bound;
        if (next.x > budget || next.y > budget || next.z > budget) break;
        spent = next;
    }
    entries.erase(entries.begin(), entries.begin() + std::ptrdiff_t(dropped));
    std::sort(entries.begin(), entries.end(), [](const Bounded& a, const Bounded& b) { return a.index < b.index; });
    return entries;
}

}  // namespace

TileLightLists cull_lights(const LightArray& lights, const std::vector<TileBounds>& tiles, const TileGrid& grid,
                           const CullingModel& model, double error_budget, WorkerPool* pool,
                           double give_up_fraction) {
    if (!(error_budget >= 0.0) || error_budget == std::numeric_limits<double>::infinity())
        throw std::invalid_argument("cull_lights: the error budget must be finite and >= 0");
    if (tiles.size() != grid.tile_count()) throw std::invalid_argument("cull_lights: one bound per tile");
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
        TileBounds region;
        for (unsigned y = y0; y < y1; ++y)
            for (unsigned x = x0; x < x1; ++x) region.merge(tiles[std::size_t(y) * grid.tiles_x + x]);
        if (!region.lit) return;
        coarse_lit[coarse] = 1;
        std::vector<Bounded> entries;
        for (std::size_t i = 0; i < light_count; ++i) {
            const glm::dvec3 b = light_bound(all[i], lights.kind_of(i), region, model);
            if (!all_zero(b)) entries.push_back({cl_uint(i), b, largest_channel(b)});
        }
        survivors[coarse] = drop_within_budget(std::move(entries), coarse_spent[coarse], 0.5 * error_budget);
    };
    auto run = [&](std::size_t count, const std::function<void(std::size_t, int)>& work) {
        if (pool)
            pool->run(count, work);
        else
            for (std::size_t c = 0; c < count; ++c) work(c, 0);
    };
    run(coarse_count, cull_coarse_tile);

    // Pass 2: each fine tile bounds only what its coarse tile kept, with the rest of the budget.
    std::vector<std::vector<cl_uint>> kept(grid.tile_count());
    std::vector<double> dropped_sum(grid.tile_count(), 0.0);
    auto cull_fine_tile = [&](std::size_t t) {
        const std::size_t coarse =
            std::size_t((t / grid.tiles_x) / kCoarseFactor) * coarse_x + (t % grid.tiles_x) / kCoarseFactor;
        std::vector<Bounded> entries;
        entries.reserve(survivors[coarse].size());
        for (const Bounded& s : survivors[coarse]) {
            const glm::dvec3 b = light_bound(all[s.index], lights.kind_of(s.index), tiles[t], model);
            if (!all_zero(b)) entries.push_back({s.index, b, largest_channel(b)});
        }
        glm::dvec3 spent = coarse_spent[coarse];
        entries = drop_within_budget(std::move(entries), spent, error_budget);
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
    // Whether it pays is judged on a sample of one lit tile in 16 before the rest is done.
    if (give_up_fraction < 1.0 && light_count > 0 && !lit_tiles.empty()) {
        std::vector<std::size_t> sample;
        for (std::size_t k = 0; k < lit_tiles.size(); k += 16) sample.push_back(lit_tiles[k]);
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
