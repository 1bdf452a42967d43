// Stage 4, shading: tiled light culling; see light_culling.h for the guarantee.
#include "shading/light_culling.h"

#include "errors.h"
#include "support/worker_pool.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace phongcl {

namespace {

// Lights per block of a bounding pass: one per lane of the float kernel.
constexpr std::size_t kBlock = 16;
// A block's bounds as a pass returns them: three channels of upper bounds, then three of
// lower, then the summary (light_culling.h).
constexpr std::size_t kFloatsPerBlock = kBoundRows * kBlock;
constexpr std::size_t kSummary = 6 * kBlock;
static_assert(sizeof(PhongclBlockBounds) == kFloatsPerBlock * sizeof(float), "the kernel's output is the host's");

glm::dvec3 to_d(const phongcl_float4& v) { return {v.s[0], v.s[1], v.s[2]}; }

bool all_zero(const glm::dvec3& v) { return v.x == 0.0 && v.y == 0.0 && v.z == 0.0; }

double largest_channel(const glm::dvec3& v) { return std::max(v.x, std::max(v.y, v.z)); }

// The float at or above v: a bound stays a bound.
float rounded_up(double v) {
    const float f = float(v);
    return double(f) < v ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}
float rounded_down(double v) {
    const float f = float(v);
    return double(f) > v ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}

}  // namespace

std::size_t TileGrid::tile_of_item(std::size_t item) const {
    const std::size_t first = item * PHONGCL_PIXELS_PER_ITEM;
    const std::size_t row = first / std::size_t(width), column = first % std::size_t(width);
    return (row / tile_size) * tiles_x + column / tile_size;
}

TileGrid make_tile_grid(int width, int height, unsigned tile_size) {
    if (width <= 0 || height < 0 || tile_size == 0)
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

TileBounds tile_bounds_of_record(const PhongclItemBounds& b) {
    TileBounds t;
    if (b.position_min.s[3] == 0.0f) return t;  // nothing lit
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
    t.plane_offset_max = b.normal_max.s[3];
    t.diffuse_min = to_d(b.diffuse_min);
    t.mirror_min = to_d(b.mirror_min);
    t.mirror_max = to_d(b.mirror_max);
    t.mirror_offset_min = b.mirror_min.s[3];
    return t;
}

std::vector<TileBounds> tile_bounds_of_records(const PhongclItemBounds* records, const TileGrid& grid) {
    std::vector<TileBounds> tiles(grid.tile_count());
    for (std::size_t t = 0; t < tiles.size(); ++t) tiles[t] = tile_bounds_of_record(records[t]);
    return tiles;
}

std::vector<TileBounds> merge_item_bounds(const PhongclItemBounds* items, std::size_t count, const TileGrid& grid,
                                         WorkerPool* pool) {
    // Merged in float as the kernel wrote them (exact: min and max round nothing), then
    // widened to double once per tile. A work-item belongs to the tile of its first pixel, so
    // the items of one row of tiles are consecutive and the rows merge apart, in parallel.
    count = std::min(count, grid.items);
    const std::size_t row_pixels = std::size_t(grid.width) * grid.tile_size;
    std::vector<TileBounds> tiles(grid.tile_count());
    auto merge_row = [&](std::size_t tile_row, int) {
        const std::size_t first = (tile_row * row_pixels + PHONGCL_PIXELS_PER_ITEM - 1) / PHONGCL_PIXELS_PER_ITEM;
        const std::size_t last = std::min(count, ((tile_row + 1) * row_pixels + PHONGCL_PIXELS_PER_ITEM - 1) /
                                                     PHONGCL_PIXELS_PER_ITEM);
        thread_local std::vector<PhongclItemBounds> merged;
        thread_local std::vector<char> lit;
        merged.resize(grid.tiles_x);
        lit.assign(grid.tiles_x, 0);
        const std::size_t row_start = tile_row * grid.tiles_x;
        for (std::size_t item = first; item < last; ++item) {
            const PhongclItemBounds& b = items[item];
            if (b.position_min.s[3] == 0.0f) continue;  // nothing lit
            const std::size_t column = grid.tile_of_item(item) - row_start;
            PhongclItemBounds& m = merged[column];
            if (!lit[column]) {
                m = b;
                lit[column] = 1;
                continue;
            }
            keep_min(m.position_min, b.position_min);
            keep_max(m.position_max, b.position_max);
            keep_min(m.normal_min, b.normal_min);
            keep_max(m.normal_max, b.normal_max);
            keep_max(m.ambient_max, b.ambient_max);
            keep_max(m.diffuse_max, b.diffuse_max);
            keep_min(m.diffuse_min, b.diffuse_min);
            m.specular_max.s[3] = std::min(m.specular_max.s[3], b.specular_max.s[3]);  // the least shininess
            for (int i = 0; i < 3; ++i) m.specular_max.s[i] = std::max(m.specular_max.s[i], b.specular_max.s[i]);
            keep_min(m.mirror_min, b.mirror_min);
            keep_max(m.mirror_max, b.mirror_max);
        }
        for (std::size_t column = 0; column < grid.tiles_x; ++column)
            if (lit[column]) tiles[row_start + column] = tile_bounds_of_record(merged[column]);
    };
    run_chunks(pool, grid.tiles_y, merge_row);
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
};

// floor(log2(x)) for a positive, normal x, from its bits: the buckets below need only that it
// grows with x.
int binary_exponent(double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return int((bits >> 52) & 0x7FF) - 1023;
}

// A tile's candidates: a few lights bounded here (directional ones, in index order, all
// before the rest, with no lower bound) and a set whose bounds a pass evaluated, from its
// block `first_block` (kFloatsPerBlock floats a block, light_culling.h).
struct Candidates {
    const std::vector<Bounded>* here = nullptr;
    const float* pass = nullptr;
    std::size_t first_block = 0;
    const std::vector<cl_uint>* set = nullptr;
    bool summarized = false;  // the pass gave each block's summary

    std::size_t size() const { return here->size() + set->size(); }
    std::size_t set_blocks() const { return (set->size() + kBlock - 1) / kBlock; }
    const float* block(std::size_t b) const { return pass + (first_block + b) * kFloatsPerBlock; }
    std::size_t lanes(std::size_t b) const { return std::min(kBlock, set->size() - b * kBlock); }
};

// What lane j of a pass's block adds lies in [lower, lower + width]; in double, where the
// difference of the two floats is exact but where the lower bound is negligible against the
// upper one.
void lane_range(const float* block, std::size_t j, glm::dvec3& width, glm::dvec3& lower) {
    lower = glm::dvec3(block[3 * kBlock + j], block[4 * kBlock + j], block[5 * kBlock + j]);
    width = glm::dvec3(block[j], block[kBlock + j], block[2 * kBlock + j]) - lower;
}

// Drops whole blocks of the set before the selection reads the rest lane by lane, where the
// pass gave summaries. A block goes whole when its largest key (the widest channel of a lane's
// range) is under a threshold T such that the ranges of all the candidates whose key is under
// T fit together in what the budget has left, in every channel: dropping in increasing width
// then drops every one of them, whatever the others are. T is the largest of a few rungs,
// room / n · 4^t, for which the summaries say so: a block adds its summed widths where its
// largest key is under the rung, else the least of those and its lanes times the rung (each
// lane under the rung adds less than it). In space order (the coarse pass) most of a tile's
// blocks are far from it and go whole, and only their summaries are read: their lights'
// ranges summed in float, rounded outward by 2^-20. So the same lights go as without this
// step, but where the room left after them is within about a millionth of the spent budget
// of a light's width: that light may stay.
//
// The threshold decides which lights go, never whether the budget holds: a block whose lanes
// are all under 2T adds at most twice what the certificate counted for it, so even blocks
// under a doubled threshold would spend at most twice the room, the whole budget the fine
// pass checks against. Hence no test of the guarantee can tell T from 2T; only the order
// (the same lights as the full sort) could.
//
// Adds the whole blocks' widths and lower bounds to `spent` and `spent_lower`, and leaves in
// `left` the others (indices into the set's blocks, ascending).
void drop_whole_blocks(const Candidates& candidates, glm::dvec3& spent, glm::dvec3& spent_lower, double budget,
                       std::vector<std::uint32_t>& left) {
    const std::size_t blocks = candidates.set_blocks();
    left.resize(blocks);
    for (std::size_t b = 0; b < blocks; ++b) left[b] = std::uint32_t(b);
    constexpr int kRungs = 6;
    // Under 1e-30 the summaries' absolute margin of 1e-38 is no longer negligible; such a
    // room drops next to nothing anyway.
    constexpr double kLeastRung = 1e-30;
    const glm::dvec3 room = glm::dvec3(budget) - spent;
    double rung[kRungs];
    rung[0] = std::min(room.x, std::min(room.y, room.z)) / double(std::max<std::size_t>(candidates.size(), 1));
    if (!candidates.summarized || blocks == 0 || !(rung[0] >= kLeastRung)) return;
    for (int t = 1; t < kRungs; ++t) rung[t] = 4.0 * rung[t - 1];
    glm::dvec3 under[kRungs] = {};
    for (const Bounded& h : *candidates.here) {
        const double key = largest_channel(h.bound);
        for (int t = 0; t < kRungs; ++t) under[t] += key < rung[t] ? h.bound : glm::dvec3(0.0);
    }
    for (std::size_t b = 0; b < blocks; ++b) {
        const float* summary = candidates.block(b) + kSummary;
        const double largest = summary[0], lanes = double(candidates.lanes(b));
        const glm::dvec3 width =
            glm::dvec3(summary[1], summary[2], summary[3]) - glm::dvec3(summary[4], summary[5], summary[6]);
        for (int t = 0; t < kRungs; ++t)
            under[t] += largest < rung[t] ? width : glm::min(width, glm::dvec3(lanes * rung[t]));
    }
    double threshold = 0.0;
    const glm::dvec3 allowed = room * (1.0 - 1e-9);  // the margin: these sums' own rounding
    for (int t = kRungs - 1; t >= 0 && threshold == 0.0; --t)
        if (under[t].x <= allowed.x && under[t].y <= allowed.y && under[t].z <= allowed.z) threshold = rung[t];
    if (threshold == 0.0) return;
    // A whole block adds its summary's sums: what its lights add lies in [lower, upper] (the
    // upper sums rounded up, the lower ones down, so this range holds the exact one).
    glm::dvec3 upper(0.0), lower(0.0);
    std::size_t kept_blocks = 0;
    for (std::size_t b = 0; b < blocks; ++b) {
        const float* summary = candidates.block(b) + kSummary;
        if (!(double(summary[0]) < threshold)) {
            left[kept_blocks++] = std::uint32_t(b);
            continue;
        }
        upper += glm::dvec3(summary[1], summary[2], summary[3]);
        lower += glm::dvec3(summary[4], summary[5], summary[6]);
    }
    left.resize(kept_blocks);
    spent += upper - lower;
    spent_lower += lower;
}

// The lights of `candidates` kept once those of narrowest range are dropped while the sum of
// their ranges' widths, added to `spent`, stays within `budget` in every channel (the dropped
// widths are added to `spent`, their lower bounds to `spent_lower`), in the candidates' order.
// The same lights as sorting by width and dropping a prefix, in linear time: where the pass
// gave summaries, whole blocks of narrow lights go first (drop_whole_blocks); the rest's
// widths are bucketed by powers of two below the budget, whole buckets go from the narrowest
// up, and only the bucket where the budget runs out is sorted. The bounds are read once; each
// candidate's bucket is kept for the passes after. A light whose upper bound is 0 adds nothing
// and always goes.
//
// This runs for every (tile, candidate) pair of the binning, so its first loop is written for
// speed: the buckets are 16-bit (a char-typed store may alias anything, and made the compiler
// reload every pointer after each one), and the pass's floats are read block by block.
void select_within_budget(const Candidates& candidates, glm::dvec3& spent, glm::dvec3& spent_lower, double budget,
                          std::vector<cl_uint>& kept) {
    kept.clear();
    using Code = std::int16_t;
    // A zero bound (or a lane past the set's end); one over the budget.
    constexpr Code kNothing = -2, kAlwaysKept = -1;
    const std::vector<Bounded>& here = *candidates.here;
    const std::size_t offset = here.size(), n = candidates.set->size();
    if (budget <= 0.0) {
        for (std::size_t k = 0; k < offset; ++k) {
            const glm::dvec3& b = here[k].bound;
            if (std::max(b.x, std::max(b.y, b.z)) > 0.0) kept.push_back(here[k].index);
        }
        const float* block = candidates.pass + candidates.first_block * kFloatsPerBlock;
        for (std::size_t start = 0; start < n; start += kBlock, block += kFloatsPerBlock)
            for (std::size_t j = 0; j < std::min(kBlock, n - start); ++j)
                if (std::max(block[j], std::max(block[kBlock + j], block[2 * kBlock + j])) > 0.0f)
                    kept.push_back((*candidates.set)[start + j]);
        return;
    }
    // Scratch kept per thread: this runs once per tile, thousands of times a frame. Position k
    // of the codes counts `here` first, then the lanes of the blocks left, 16 a block.
    thread_local std::vector<std::uint32_t> left;
    drop_whole_blocks(candidates, spent, spent_lower, budget, left);
    thread_local std::vector<Code> codes_storage;
    codes_storage.resize(offset + left.size() * kBlock);
    Code* const codes = codes_storage.data();
    auto range_at = [&](std::size_t k, glm::dvec3& width, glm::dvec3& lower) {
        if (k < offset) {
            width = here[k].bound;
            lower = glm::dvec3(0.0);
        } else {
            lane_range(candidates.block(left[(k - offset) / kBlock]), (k - offset) % kBlock, width, lower);
        }
    };
    constexpr int kBuckets = 64;
    const int top = binary_exponent(budget);
    // Two sets of sums, for even and odd candidates: neighbours often share a bucket, and one
    // set would chain every add on the last one's store. Added together before use.
    std::array<glm::dvec3, kBuckets> widths[2] = {}, lowers[2] = {};
    std::array<std::uint32_t, kBuckets> counts{};
    auto add = [&](std::size_t k, bool adds, const glm::dvec3& width, const glm::dvec3& lower, double key,
                   int exponent) {
        if (!adds) {
            codes[k] = kNothing;
        } else if (key > budget) {
            codes[k] = kAlwaysKept;  // never dropped
        } else {
            const int b = key > 0.0 ? std::min(kBuckets - 1, top - exponent) : kBuckets - 1;
            codes[k] = Code(b);
            widths[k & 1][std::size_t(b)] += width;
            lowers[k & 1][std::size_t(b)] += lower;
            ++counts[std::size_t(b)];
        }
    };
    for (std::size_t k = 0; k < offset; ++k) {
        const glm::dvec3& b = here[k].bound;
        const double key = std::max(b.x, std::max(b.y, b.z));
        add(k, key > 0.0, b, glm::dvec3(0.0), key, key > 0.0 ? binary_exponent(key) : 0);
    }
    for (std::size_t r = 0; r < left.size(); ++r) {
        const float* block = candidates.block(left[r]);
        const std::size_t lanes = candidates.lanes(left[r]), first = offset + r * kBlock;
        for (std::size_t j = 0; j < lanes; ++j) {
            glm::dvec3 width, lower;
            lane_range(block, j, width, lower);
            const double key = std::max(width.x, std::max(width.y, width.z));
            add(first + j, std::max(block[j], std::max(block[kBlock + j], block[2 * kBlock + j])) > 0.0f, width, lower,
                key, key > 0.0 ? binary_exponent(key) : 0);
        }
        for (std::size_t j = lanes; j < kBlock; ++j) codes[first + j] = kNothing;
    }
    for (int b = 0; b < kBuckets; ++b) {
        widths[0][std::size_t(b)] += widths[1][std::size_t(b)];
        lowers[0][std::size_t(b)] += lowers[1][std::size_t(b)];
    }
    auto fits = [&](const glm::dvec3& next) { return next.x <= budget && next.y <= budget && next.z <= budget; };
    int whole = kBuckets;  // buckets [whole, kBuckets) are dropped entirely; most are empty
    while (whole > 0 && (counts[std::size_t(whole - 1)] == 0 || fits(spent + widths[0][std::size_t(whole - 1)]))) {
        --whole;
        if (counts[std::size_t(whole)] == 0) continue;
        spent += widths[0][std::size_t(whole)];
        spent_lower += lowers[0][std::size_t(whole)];
    }
    // The bucket where the budget runs out, in the candidates' order, and which of its lights go.
    struct Boundary {
        double key;
        glm::dvec3 width, lower;
        std::size_t order;
    };
    thread_local std::vector<Boundary> boundary;
    thread_local std::vector<char> dropped;
    boundary.clear();
    const int edge = whole - 1;
    const std::size_t count = codes_storage.size();
    if (edge >= 0 && counts[std::size_t(edge)] > 0) {
        for (std::size_t k = 0; k < count; ++k)
            if (codes[k] == edge) {
                glm::dvec3 width, lower;
                range_at(k, width, lower);
                boundary.push_back({std::max(width.x, std::max(width.y, width.z)), width, lower, boundary.size()});
            }
        dropped.assign(boundary.size(), 0);
        // A large edge bucket (thousands of lights at 65,536 of them) is split once more by its
        // keys' leading mantissa bits, which order keys of one power of two: the narrowest
        // parts go whole while they fit, and only the part where the budget runs out is
        // sorted. The same lights go as with the whole bucket sorted.
        thread_local std::vector<Boundary> part_sorted;
        std::vector<Boundary>* sorted = &boundary;
        constexpr std::size_t kSortedWhole = 64;
        if (edge < kBuckets - 1 && boundary.size() > kSortedWhole) {  // the last bucket spans many powers
            constexpr int kParts = 64;
            auto part_of = [](double key) {
                std::uint64_t bits;
                std::memcpy(&bits, &key, sizeof bits);
                return int((bits >> 46) & (kParts - 1));
            };
            std::array<glm::dvec3, kParts> part_widths{}, part_lowers{};
            for (const Boundary& b : boundary) {
                part_widths[std::size_t(part_of(b.key))] += b.width;
                part_lowers[std::size_t(part_of(b.key))] += b.lower;
            }
            int part = 0;
            for (; part < kParts && fits(spent + part_widths[std::size_t(part)]); ++part) {
                spent += part_widths[std::size_t(part)];
                spent_lower += part_lowers[std::size_t(part)];
            }
            part_sorted.clear();
            for (const Boundary& b : boundary) {
                const int p = part_of(b.key);
                if (p < part) dropped[b.order] = 1;
                else if (p == part) part_sorted.push_back(b);
            }
            sorted = &part_sorted;
        }
        std::sort(sorted->begin(), sorted->end(), [](const Boundary& x, const Boundary& y) { return x.key < y.key; });
        for (const Boundary& b : *sorted) {
            if (!fits(spent + b.width)) break;
            spent += b.width;
            spent_lower += b.lower;
            dropped[b.order] = 1;
        }
    }
    // The kept ones, in the candidates' order; for the pass's set without a branch on each, since
    // whether a light stays is no pattern a predictor learns.
    std::size_t next_boundary = 0;
    auto stays = [&](int code) {
        if (code == kAlwaysKept) return true;  // before the edge, which is -1 when every bucket went
        if (code == edge) return !dropped[next_boundary++];  // a few a tile
        return code >= 0 && code < edge;
    };
    for (std::size_t k = 0; k < offset; ++k)
        if (stays(codes[k])) kept.push_back(here[k].index);
    const std::size_t before = kept.size();
    kept.resize(before + left.size() * kBlock);
    cl_uint* out = kept.data() + before;
    const cl_uint* const ids = candidates.set->data();
    std::size_t m = 0;
    for (std::size_t r = 0; r < left.size(); ++r) {
        const std::size_t lanes = candidates.lanes(left[r]), first = std::size_t(left[r]) * kBlock;
        for (std::size_t j = 0; j < lanes; ++j) {
            out[m] = ids[first + j];
            m += stays(codes[offset + r * kBlock + j]) ? 1 : 0;
        }
    }
    kept.resize(before + m);
}

// The coarse pass's lights in an order that keeps each block of 16 together in space (a Morton
// code of their positions, 10 bits an axis over the lights' cube): the light bounds kernel
// works out the cones of directions for a whole block when any lane is near its tile, and
// with the lights in index order, spread over the scene, nearly every block has one such lane.
std::vector<cl_uint> in_space_order(const std::vector<PhongclLight>& all, std::vector<cl_uint> which) {
    if (which.size() <= kBlock) return which;
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (cl_uint i : which) {
        lo = glm::min(lo, to_d(all[i].position));
        hi = glm::max(hi, to_d(all[i].position));
    }
    const double side = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    const double scale = side > 0.0 && std::isfinite(side) ? 1023.0 / side : 0.0;
    auto spread = [](std::uint64_t v) {  // the bits of v, two zeros after each
        v = (v | (v << 16)) & 0x030000FFu;
        v = (v | (v << 8)) & 0x0300F00Fu;
        v = (v | (v << 4)) & 0x030C30C3u;
        return (v | (v << 2)) & 0x09249249u;
    };
    auto cell = [&](double x, double from) { return std::uint64_t(std::clamp((x - from) * scale, 0.0, 1023.0)); };
    const std::size_t n = which.size();
    std::vector<std::uint32_t> codes(n), other_codes(n);
    for (std::size_t k = 0; k < n; ++k) {
        const glm::dvec3 p = to_d(all[which[k]].position);
        codes[k] = std::uint32_t(spread(cell(p.x, lo.x)) | spread(cell(p.y, lo.y)) << 1 | spread(cell(p.z, lo.z)) << 2);
    }
    // A radix sort, 10 bits of the 30 a pass, each stable, so equal codes keep index order:
    // a tenth of what std::sort took on 4,096 lights (0.23 ms).
    std::vector<cl_uint> other(n);
    for (int shift = 0; shift < 30; shift += 10) {
        std::array<std::size_t, 1025> start{};
        for (std::size_t k = 0; k < n; ++k) ++start[((codes[k] >> shift) & 1023u) + 1];
        for (std::size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
        for (std::size_t k = 0; k < n; ++k) {
            const std::size_t to = start[(codes[k] >> shift) & 1023u]++;
            other[to] = which[k];
            other_codes[to] = codes[k];
        }
        which.swap(other);
        codes.swap(other_codes);
    }
    return which;
}

// Distinct light indices below `count` in ascending order, as the shading sums them: marked in
// a bitmap and read back word by word (a tile keeps a hundred or so of thousands).
void sort_indices(std::vector<cl_uint>& indices, std::size_t count) {
    thread_local std::vector<std::uint64_t> marks;
    marks.assign((count + 63) / 64, 0);
    for (cl_uint i : indices) marks[i / 64] |= std::uint64_t(1) << (i % 64);
    std::size_t k = 0;
    for (std::size_t w = 0; w < marks.size(); ++w)
        for (std::uint64_t word = marks[w]; word != 0; word &= word - 1)
            indices[k++] = cl_uint(w * 64 + std::size_t(__builtin_ctzll(word)));
}

}  // namespace

const float* HostLightBounder::bound(const BoundingPass& pass, const LightArray& lights, const CullingModel& model) {
    std::vector<float>& out = out_;
    out.assign(pass.blocks.size() * kFloatsPerBlock, 0.0f);
    const std::vector<PhongclLight>& all = *lights.lights;
    constexpr std::size_t kChunk = 64;  // blocks per task
    auto bound_chunk = [&](std::size_t chunk, int) {
        for (std::size_t b = chunk * kChunk; b < std::min(pass.blocks.size(), (chunk + 1) * kChunk); ++b) {
            const cl_uint4 block = pass.blocks[b];
            const PreparedTile& tile = (*pass.tiles)[block.s[0]];
            const std::vector<cl_uint>& set = pass.sets[block.s[1]];
            float* const rows = out.data() + b * kFloatsPerBlock;
            double largest_key = 0.0;
            glm::dvec3 upper_sum(0.0), lower_sum(0.0);
            for (std::size_t j = 0; j < kBlock; ++j) {
                const std::size_t k = std::size_t(block.s[2]) * kBlock + j;
                if (k >= set.size()) break;
                const LightLoop kind = lights.kind_of(set[k]);
                const glm::dvec3 v = light_bound(all[set[k]], kind, tile, model);
                const glm::dvec3 w = glm::min(light_lower_bound(all[set[k]], kind, tile), v);
                double key = 0.0;
                for (std::size_t c = 0; c < 3; ++c) {
                    rows[c * kBlock + j] = rounded_up(v[c]);
                    rows[(3 + c) * kBlock + j] = rounded_down(w[c]);
                    key = std::max(key, double(rows[c * kBlock + j]) - double(rows[(3 + c) * kBlock + j]));
                }
                largest_key = std::max(largest_key, key);
                for (std::size_t c = 0; c < 3; ++c) {
                    upper_sum[int(c)] += double(rows[c * kBlock + j]);
                    lower_sum[int(c)] += double(rows[(3 + c) * kBlock + j]);
                }
            }
            // Sums of at most 16 doubles, rounded outward to float by far more than their own
            // rounding.
            rows[kSummary] = rounded_up(largest_key);
            for (std::size_t c = 0; c < 3; ++c) {
                rows[kSummary + 1 + c] = rounded_up(upper_sum[int(c)] * (1.0 + 1e-12));
                rows[kSummary + 4 + c] = rounded_down(lower_sum[int(c)] * (1.0 - 1e-12));
            }
        }
    };
    const std::size_t chunks = (pass.blocks.size() + kChunk - 1) / kChunk;
    run_chunks(pool_, chunks, bound_chunk);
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

}  // namespace

TileLightLists cull_lights(const LightArray& lights, const std::vector<TileBounds>& tiles, const TileGrid& grid,
                           const CullingModel& model, double error_budget, WorkerPool* pool,
                           double give_up_fraction, LightBounder* bounder, const BandCounter& counter) {
    CullingScratch scratch;
    TileLightLists out;
    cull_lights(lights, tiles, grid, model, error_budget, pool, give_up_fraction, bounder, counter, scratch, out);
    return out;
}

void cull_lights(const LightArray& lights, const std::vector<TileBounds>& tiles, const TileGrid& grid,
                 const CullingModel& model, double error_budget, WorkerPool* pool, double give_up_fraction,
                 LightBounder* bounder, const BandCounter& counter, CullingScratch& scratch, TileLightLists& out) {
    // `out` starts as a fresh one, but for its arrays' storage.
    {
        TileLightLists reset;
        reset.ranges = std::move(out.ranges);
        reset.indices = std::move(out.indices);
        reset.dropped = std::move(out.dropped);
        reset.dropped_midpoint = std::move(out.dropped_midpoint);
        reset.ranges.clear();
        reset.indices.clear();
        reset.dropped.clear();
        reset.dropped_midpoint.clear();
        out = std::move(reset);
    }
    if (!(error_budget >= 0.0) || error_budget == std::numeric_limits<double>::infinity())
        throw InternalError("cull_lights: the error budget must be finite and >= 0");
    if (tiles.size() != grid.tile_count()) throw InternalError("cull_lights: one bound per tile");
    HostLightBounder host_bounder(pool);
    if (!bounder) bounder = &host_bounder;
    const std::vector<PhongclLight>& all = *lights.lights;
    const std::size_t light_count = std::size_t(lights.directional) + lights.point + lights.spot;
    const unsigned coarse_x = (grid.tiles_x + kCoarseFactor - 1) / kCoarseFactor;
    const unsigned coarse_y = (grid.tiles_y + kCoarseFactor - 1) / kCoarseFactor;
    auto run = [&](std::size_t count, const WorkerPool::Work& work) { run_chunks(pool, count, work); };
    // Directional lights are few and never worth a kernel: bounded here, ahead of the rest
    // (they come first in the array, so the entries stay in index order).
    auto bound_directional = [&](const std::vector<cl_uint>& which, const PreparedTile& tile,
                                 std::vector<Bounded>& entries) {
        for (cl_uint i : which) {
            const glm::dvec3 b = light_bound(all[i], LightLoop::directional, tile, model);
            if (!all_zero(b)) entries.push_back({i, b});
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
    every_positional = in_space_order(all, std::move(every_positional));
    PassLayout coarse_layout;
    coarse_layout.pass.tiles = &coarse;
    coarse_layout.pass.sets = {every_positional};
    coarse_layout.pass.summaries = true;
    coarse_layout.first_block.assign(coarse_count, 0);
    for (std::size_t c = 0; c < coarse_count; ++c)
        if (coarse[c].lit) coarse_layout.add_tile(c, 0);
    const float* bounds = bounder->bound(coarse_layout.pass, lights, model);

    std::vector<std::vector<cl_uint>> directional_survivors(coarse_count);
    PassLayout fine_layout;  // its sets are the coarse tiles' positional survivors
    fine_layout.pass.sets.resize(coarse_count);
    // Per coarse tile, what its dropped lights add lies in [lower, lower + width] (summed).
    std::vector<glm::dvec3> coarse_spent(coarse_count, glm::dvec3(0.0)), coarse_lower(coarse_count, glm::dvec3(0.0));
    run(coarse_count, [&](std::size_t c, int) {
        if (!coarse[c].lit) return;
        std::vector<Bounded> here;
        bound_directional(every_directional, coarse[c], here);
        std::vector<cl_uint> kept;
        select_within_budget({&here, bounds, coarse_layout.first_block[c], &every_positional, true}, coarse_spent[c],
                             coarse_lower[c], 0.5 * error_budget, kept);
        sort_indices(kept, light_count);  // so the fine tiles' lists come out in index order
        for (cl_uint i : kept) (i < lights.directional ? directional_survivors[c] : fine_layout.pass.sets[c]).push_back(i);
    });

    // Pass 2: each fine tile bounds only what its coarse tile kept, with the rest of the budget.
    std::vector<PreparedTile>& prepared = scratch.fine_tiles;
    prepared.resize(grid.tile_count());  // each one written below
    constexpr std::size_t kPrepareChunk = 64;
    run((grid.tile_count() + kPrepareChunk - 1) / kPrepareChunk, [&](std::size_t chunk, int) {
        for (std::size_t t = chunk * kPrepareChunk; t < std::min(grid.tile_count(), (chunk + 1) * kPrepareChunk); ++t)
            prepared[t] = prepare_tile(tiles[t]);
    });
    fine_layout.pass.tiles = &prepared;
    fine_layout.pass.same_lights = true;  // after the coarse pass, with the same lights
    std::vector<std::vector<cl_uint>>& kept = scratch.kept;
    kept.resize(grid.tile_count());
    for (std::vector<cl_uint>& k : kept) k.clear();  // the tiles not lit keep nothing
    // The fine pass's pairs in the scratch's storage, and back there however this returns.
    struct Lent {
        std::vector<cl_uint4>& from;
        std::vector<cl_uint4>& to;
        Lent(std::vector<cl_uint4>& from_, std::vector<cl_uint4>& to_) : from(from_), to(to_) { to.swap(from); }
        ~Lent() { to.swap(from); }
    } lent(scratch.fine_blocks, fine_layout.pass.blocks);
    std::vector<glm::dvec3> dropped_sum(grid.tile_count(), glm::dvec3(0.0)),
        dropped_lower(grid.tile_count(), glm::dvec3(0.0));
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
            std::vector<Bounded> here;
            for (std::size_t k = chunk * kChunk; k < std::min(which.size(), (chunk + 1) * kChunk); ++k) {
                const std::size_t t = which[k], c = coarse_of(t);
                here.clear();
                bound_directional(directional_survivors[c], prepared[t], here);
                glm::dvec3 spent = coarse_spent[c], spent_lower = coarse_lower[c];
                select_within_budget({&here, bounds, fine_layout.first_block[t], &fine_layout.pass.sets[c]}, spent,
                                     spent_lower, error_budget, kept[t]);
                dropped_sum[t] = spent;
                dropped_lower[t] = spent_lower;
            }
        });
    };
    std::vector<std::size_t> lit_tiles;
    for (std::size_t t = 0; t < grid.tile_count(); ++t)
        if (tiles[t].lit) lit_tiles.push_back(t);

    // Whether it pays is judged before the fine tiles are done: on the coarse tiles (which keep
    // at least what their fine tiles do), then on a sample of one lit fine tile in 64. Both
    // from counts over the whole frame, so every band of a split frame judges as one process.
    const bool judged = give_up_fraction < 1.0 && light_count > 0;
    if (judged) {
        std::uint64_t coarse_kept = 0, lit_coarse = 0;
        for (std::size_t c = 0; c < coarse_count; ++c)
            if (coarse[c].lit) {
                coarse_kept += directional_survivors[c].size() + fine_layout.pass.sets[c].size();
                ++lit_coarse;
            }
        const BandTotals totals = count_over_bands(counter, {coarse_kept, lit_coarse, lit_tiles.size()});
        const std::uint64_t frame_coarse_kept = totals.frame[0], frame_lit_coarse = totals.frame[1];
        if (totals.frame[2] > 0) {
            if (double(frame_coarse_kept) > 0.97 * double(frame_lit_coarse * light_count)) {
                out.gave_up = true;
                return;
            }
            // Every 64th lit tile of the frame, counting from its first: the lit tiles of the
            // bands above come first.
            const std::uint64_t lit_above = totals.above[2];
            std::vector<std::size_t> sample;
            for (std::size_t k = std::size_t((64 - lit_above % 64) % 64); k < lit_tiles.size(); k += 64)
                sample.push_back(lit_tiles[k]);
            cull_fine_tiles(sample);
            std::uint64_t sampled_kept = 0;
            for (std::size_t t : sample) sampled_kept += kept[t].size();
            const BandTotals sampled = count_over_bands(counter, {sampled_kept, sample.size()});
            if (double(sampled.frame[0]) / double(sampled.frame[1] * light_count) > give_up_fraction) {
                out.gave_up = true;
                return;
            }
        }
    }
    cull_fine_tiles(lit_tiles);

    out.ranges.resize(grid.tile_count());
    out.dropped.resize(grid.tile_count());
    out.dropped_midpoint.resize(grid.tile_count());
    // The lists side by side, each copied in parallel (at 65,536 lights they hold millions of
    // indices). A tile's kept lights are ascending and the kinds lie in ranges of indices, so
    // its counts of each kind are two searches.
    std::vector<std::size_t> list_start(grid.tile_count() + 1, 0);
    for (std::size_t t = 0; t < grid.tile_count(); ++t) list_start[t + 1] = list_start[t] + kept[t].size();
    const std::size_t total = list_start.back();
    out.indices.resize(total);
    const cl_uint first_point = lights.directional, first_spot = lights.directional + lights.point;
    constexpr std::size_t kListChunk = 64;
    run((grid.tile_count() + kListChunk - 1) / kListChunk, [&](std::size_t chunk, int) {
        for (std::size_t t = chunk * kListChunk; t < std::min(grid.tile_count(), (chunk + 1) * kListChunk); ++t) {
            const std::vector<cl_uint>& k = kept[t];
            std::copy(k.begin(), k.end(), out.indices.begin() + std::ptrdiff_t(list_start[t]));
            const auto points = std::lower_bound(k.begin(), k.end(), first_point);
            const auto spots = std::lower_bound(points, k.end(), first_spot);
            out.ranges[t] = cl_uint4{{cl_uint(list_start[t]), cl_uint(points - k.begin()), cl_uint(spots - points),
                                      cl_uint(k.end() - spots)}};
        }
    });
    for (std::size_t t = 0; t < grid.tile_count(); ++t) {
        if (tiles[t].lit) ++out.lit_tiles;
        const glm::dvec3& d = dropped_sum[t];
        out.dropped[t] = cl_float4{{rounded_up(d.x), rounded_up(d.y), rounded_up(d.z), 0.0f}};
        const glm::dvec3& l = dropped_lower[t];
        out.dropped_midpoint[t] = cl_float4{{float(l.x + 0.5 * d.x), float(l.y + 0.5 * d.y), float(l.z + 0.5 * d.z), 0.0f}};
        out.largest_dropped_bound = std::max(out.largest_dropped_bound, largest_channel(d));
    }
    // The share as the mean over lit tiles, then over lights, in this order on every band.
    auto kept_fraction = [&](std::uint64_t kept_lights, std::uint64_t tiles_lit) {
        return tiles_lit > 0 && light_count ? double(kept_lights) / double(tiles_lit) / double(light_count) : 0.0;
    };
    if (out.lit_tiles > 0) {
        out.mean_kept = double(total) / double(out.lit_tiles);
        out.mean_kept_fraction = kept_fraction(total, out.lit_tiles);
    }
    out.frame_mean_kept_fraction = out.mean_kept_fraction;
    if (judged) {
        const BandTotals frame = count_over_bands(counter, {total, out.lit_tiles});
        out.frame_mean_kept_fraction = kept_fraction(frame.frame[0], frame.frame[1]);
    }
    if (out.indices.empty()) out.indices.push_back(0);  // a kernel argument cannot be empty
}

}  // namespace phongcl
