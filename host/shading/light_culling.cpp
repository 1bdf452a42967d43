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
// Lights per block of a bounding pass: one per lane of the float kernel.
constexpr std::size_t kBlock = 16;

glm::dvec3 to_d(const phongcl_float4& v) { return {v.s[0], v.s[1], v.s[2]}; }

bool all_zero(const glm::dvec3& v) { return v.x == 0.0 && v.y == 0.0 && v.z == 0.0; }

double largest_channel(const glm::dvec3& v) { return std::max(v.x, std::max(v.y, v.z)); }

// The float at or above v: a bound stays a bound.
float rounded_up(double v) {
    const float f = float(v);
    return double(f) < v ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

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

const float* HostLightBounder::bound(const BoundingPass& pass, const LightArray& lights, const CullingModel& model) {
    std::vector<float>& out = out_;
    out.assign(pass.blocks.size() * 3 * kBlock, 0.0f);
    const std::vector<PhongclLight>& all = *lights.lights;
    constexpr std::size_t kChunk = 64;  // blocks per task
    auto bound_chunk = [&](std::size_t chunk, int) {
        for (std::size_t b = chunk * kChunk; b < std::min(pass.blocks.size(), (chunk + 1) * kChunk); ++b) {
            const cl_uint4 block = pass.blocks[b];
            const PreparedTile& tile = (*pass.tiles)[block.s[0]];
            const std::vector<cl_uint>& set = pass.sets[block.s[1]];
            for (std::size_t j = 0; j < kBlock; ++j) {
                const std::size_t k = std::size_t(block.s[2]) * kBlock + j;
                if (k >= set.size()) break;
                const glm::dvec3 v = light_bound(all[set[k]], lights.kind_of(set[k]), tile, model);
                for (int c = 0; c < 3; ++c) out[(b * 3 + std::size_t(c)) * kBlock + j] = rounded_up(v[c]);
            }
        }
    };
    const std::size_t chunks = (pass.blocks.size() + kChunk - 1) / kChunk;
    if (pool_)
        pool_->run(chunks, bound_chunk);
    else
        for (std::size_t c = 0; c < chunks; ++c) bound_chunk(c, 0);
    return out.data();
}

namespace {

// A pass under construction: the blocks of each tile are consecutive, from first_block[tile].
struct PassLayout {
    BoundingPass pass;
    std::vector<std::size_t> first_block;

    void add_tile(std::size_t tile, std::size_t set) {
        first_block[tile] = pass.blocks.size();
        const std::size_t n = pass.sets[set].size();
        for (std::size_t b = 0; b * kBlock < n; ++b)
            pass.blocks.push_back(cl_uint4{{cl_uint(tile), cl_uint(set), cl_uint(b), 0}});
    }
};

// The nonzero bounds of `set` over `tile` as evaluated by the pass, in set order.
void append_bounds(std::vector<Bounded>& entries, const float* out, std::size_t first_block,
                   const std::vector<cl_uint>& set) {
    for (std::size_t k = 0; k < set.size(); ++k) {
        const std::size_t b = first_block + k / kBlock, j = k % kBlock;
        const glm::dvec3 v(out[(b * 3 + 0) * kBlock + j], out[(b * 3 + 1) * kBlock + j], out[(b * 3 + 2) * kBlock + j]);
        if (!all_zero(v)) entries.push_back({set[k], v, largest_channel(v)});
    }
}

}  // namespace

TileLightLists cull_lights(const LightArray& lights, const std::vector<TileBounds>& tiles, const TileGrid& grid,
                           const CullingModel& model, double error_budget, WorkerPool* pool,
                           double give_up_fraction, LightBounder* bounder) {
    if (!(error_budget >= 0.0) || error_budget == std::numeric_limits<double>::infinity())
        throw InternalError("cull_lights: the error budget must be finite and >= 0");
    if (tiles.size() != grid.tile_count()) throw InternalError("cull_lights: one bound per tile");
    HostLightBounder host_bounder(pool);
    if (!bounder) bounder = &host_bounder;
    const std::vector<PhongclLight>& all = *lights.lights;
    const std::size_t light_count = std::size_t(lights.directional) + lights.point + lights.spot;
    const unsigned coarse_x = (grid.tiles_x + kCoarseFactor - 1) / kCoarseFactor;
    const unsigned coarse_y = (grid.tiles_y + kCoarseFactor - 1) / kCoarseFactor;
    auto run = [&](std::size_t count, const std::function<void(std::size_t, int)>& work) {
        if (pool)
            pool->run(count, work);
        else
            for (std::size_t c = 0; c < count; ++c) work(c, 0);
    };
    // Directional lights are few and never worth a kernel: bounded here, ahead of the rest
    // (they come first in the array, so the entries stay in index order).
    auto bound_directional = [&](const std::vector<cl_uint>& which, const PreparedTile& tile,
                                 std::vector<Bounded>& entries) {
        for (cl_uint i : which) {
            const glm::dvec3 b = light_bound(all[i], LightLoop::directional, tile, model);
            if (!all_zero(b)) entries.push_back({i, b, largest_channel(b)});
        }
    };

    // Pass 1: each coarse tile drops what it can with half the budget.
    const std::size_t coarse_count = std::size_t(coarse_x) * coarse_y;
    std::vector<PreparedTile> coarse(coarse_count);
    for (std::size_t c = 0; c < coarse_count; ++c) {
        const unsigned x0 = unsigned(c % coarse_x) * kCoarseFactor, y0 = unsigned(c / coarse_x) * kCoarseFactor;
        const unsigned x1 = std::min(grid.tiles_x, x0 + kCoarseFactor), y1 = std::min(grid.tiles_y, y0 + kCoarseFactor);
        TileBounds merged;
        for (unsigned y = y0; y < y1; ++y)
            for (unsigned x = x0; x < x1; ++x) merged.merge(tiles[std::size_t(y) * grid.tiles_x + x]);
        coarse[c] = prepare_tile(merged);
    }
    std::vector<cl_uint> every_directional, every_positional;
    for (std::size_t i = 0; i < light_count; ++i)
        (i < lights.directional ? every_directional : every_positional).push_back(cl_uint(i));
    PassLayout coarse_layout;
    coarse_layout.pass.tiles = &coarse;
    coarse_layout.pass.sets = {every_positional};
    coarse_layout.first_block.assign(coarse_count, 0);
    for (std::size_t c = 0; c < coarse_count; ++c)
        if (coarse[c].lit) coarse_layout.add_tile(c, 0);
    const float* bounds = bounder->bound(coarse_layout.pass, lights, model);

    std::vector<std::vector<cl_uint>> directional_survivors(coarse_count);
    PassLayout fine_layout;  // its sets are the coarse tiles' positional survivors
    fine_layout.pass.sets.resize(coarse_count);
    std::vector<glm::dvec3> coarse_spent(coarse_count, glm::dvec3(0.0));
    run(coarse_count, [&](std::size_t c, int) {
        if (!coarse[c].lit) return;
        std::vector<Bounded> entries;
        bound_directional(every_directional, coarse[c], entries);
        append_bounds(entries, bounds, coarse_layout.first_block[c], every_positional);
        drop_within_budget(entries, coarse_spent[c], 0.5 * error_budget);
        for (const Bounded& e : entries)
            (e.index < lights.directional ? directional_survivors[c] : fine_layout.pass.sets[c]).push_back(e.index);
    });

    // Pass 2: each fine tile bounds only what its coarse tile kept, with the rest of the budget.
    std::vector<PreparedTile> prepared(grid.tile_count());
    for (std::size_t t = 0; t < grid.tile_count(); ++t) prepared[t] = prepare_tile(tiles[t]);
    fine_layout.pass.tiles = &prepared;
    std::vector<std::vector<cl_uint>> kept(grid.tile_count());
    std::vector<double> dropped_sum(grid.tile_count(), 0.0);
    auto coarse_of = [&](std::size_t t) {
        return std::size_t((t / grid.tiles_x) / kCoarseFactor) * coarse_x + (t % grid.tiles_x) / kCoarseFactor;
    };
    auto cull_fine_tiles = [&](const std::vector<std::size_t>& which) {
        fine_layout.pass.blocks.clear();
        fine_layout.first_block.assign(grid.tile_count(), 0);
        for (std::size_t t : which) fine_layout.add_tile(t, coarse_of(t));
        bounds = bounder->bound(fine_layout.pass, lights, model);
        constexpr std::size_t kChunk = 16;
        run((which.size() + kChunk - 1) / kChunk, [&](std::size_t chunk, int) {
            std::vector<Bounded> entries;
            for (std::size_t k = chunk * kChunk; k < std::min(which.size(), (chunk + 1) * kChunk); ++k) {
                const std::size_t t = which[k], c = coarse_of(t);
                entries.clear();
                bound_directional(directional_survivors[c], prepared[t], entries);
                append_bounds(entries, bounds, fine_layout.first_block[t], fine_layout.pass.sets[c]);
                glm::dvec3 spent = coarse_spent[c];
                drop_within_budget(entries, spent, error_budget);
                dropped_sum[t] = largest_channel(spent);
                kept[t].clear();
                kept[t].reserve(entries.size());
                for (const Bounded& e : entries) kept[t].push_back(e.index);
            }
        });
    };
    std::vector<std::size_t> lit_tiles;
    for (std::size_t t = 0; t < grid.tile_count(); ++t)
        if (tiles[t].lit) lit_tiles.push_back(t);

    TileLightLists out;
    // Whether it pays is judged before the fine tiles are done: on the coarse tiles (which keep
    // at least what their fine tiles do), then on a sample of one lit fine tile in 64.
    if (give_up_fraction < 1.0 && light_count > 0 && !lit_tiles.empty()) {
        std::size_t coarse_kept = 0, lit_coarse = 0;
        for (std::size_t c = 0; c < coarse_count; ++c)
            if (coarse[c].lit) {
                coarse_kept += directional_survivors[c].size() + fine_layout.pass.sets[c].size();
                ++lit_coarse;
            }
        if (double(coarse_kept) > 0.97 * double(lit_coarse * light_count)) {
            out.gave_up = true;
            return out;
        }
        std::vector<std::size_t> sample;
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
