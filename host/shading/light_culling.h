// Stage 4, shading: tiled light culling with a certified per-pixel error bound.
//
// OpenGL's attenuation never reaches zero, so dropping a light is always an approximation.
// Here the error of the whole pixel is bounded, not that of one light:
//  1. the kernel bound_work_items records, per work-item of 16 pixels, the box of its lit
//     pixels' eye-space positions, the box of their unit normals and of their mirrored view
//     directions, their tangent planes' offsets, and their materials' largest coefficients
//     and least kd; the host merges them into tiles (TileBounds);
//  2. light_bound() gives, per RGB channel, an upper bound of what one light can add to any
//     lit pixel of a tile: attenuation at the box's nearest point, N·L over the normal cone
//     and the directions from the box to the light (so a light above a floor far away falls
//     off as 1/d³), the spot cone (exactly zero outside it), the highlight over the cone of
//     mirrored view directions, and the light's ambient where the kernel sums it per pixel;
//     light_lower_bound() one of what a point light adds at least (its diffuse term at the
//     box's farthest point), 0 for the other kinds;
//  3. cull_lights() drops, per tile, lights in increasing order of the width of that range
//     while the dropped widths sum to at most the budget it is given (2E) in every channel:
//     what the dropped lights add at a lit pixel then lies in [A, A + W], A and W the sums of
//     their lower bounds and widths, and the kernel adds the middle, A + W/2. Every term of
//     the equation is ≥ 0 and the clamp to [0, 1] and the depth cue (s0 ≤ 1) can only shrink
//     a difference, so every channel of every pixel is within W/2 ≤ E of the dense sum: a
//     guarantee, not an estimate. With E = 0 only lights whose bound is exactly 0 go (outside
//     a spot cone, behind every surface of the tile with no ambient), nothing is added, and
//     the kept lights are summed in the dense order, so the image is the dense image bit for
//     bit.
// Tiles are grouped by 4×4 into coarse tiles, culled first with half the budget, so a fine
// tile only bounds the lights its coarse tile kept.
#pragma once

#include "kernels/phongcl_shared.h"
#include "shading/band_counts.h"
#include "shading/light_bounds.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <vector>

namespace phongcl {

class WorkerPool;

// Fine tiles per coarse tile along each axis: coarse tiles of 128 pixels a side, measured
// against 64, 96 and 256 with 32-pixel tiles (bench/NOTES.md, "Binning by whole tiles, and
// the tile size").
inline constexpr unsigned kCoarseFactor = 4;
// A bounding pass's output per block of 16 lights: rows of 16 floats, one a lane: the upper
// bounds' three channels, the lower bounds' three, and the block's summary (PhongclBlockBounds).
inline constexpr std::size_t kBoundRows = 7;

// The frame cut into square tiles; a work-item of 16 pixels belongs to the tile of its first
// pixel, so when the width is not a multiple of 16 a tile's bounds also cover the few pixels
// its last work-items take from the next row.
struct TileGrid {
    int width = 0, height = 0;
    unsigned tile_size = PHONGCL_TILE_SIZE;
    unsigned tiles_x = 0, tiles_y = 0;
    std::size_t items = 0;  // work-items of PHONGCL_PIXELS_PER_ITEM pixels

    std::size_t tile_count() const { return std::size_t(tiles_x) * tiles_y; }
    std::size_t tile_of_item(std::size_t item) const;
};

// A height of 0 is an empty band of a split frame: no tiles.
TileGrid make_tile_grid(int width, int height, unsigned tile_size = PHONGCL_TILE_SIZE);

// Whether the kernel bound_tiles can write one record per tile: every work-item of
// shade_phong then lies in one row of one tile (the width and the tile side are multiples of
// its 16 pixels), so a tile's record is its work-items' merged.
inline bool tiles_are_whole_items(const TileGrid& grid) {
    return grid.width % PHONGCL_PIXELS_PER_ITEM == 0 && grid.tile_size % PHONGCL_PIXELS_PER_ITEM == 0;
}

// A tile's bounds from its record (bound_tiles's, or work-items' merged), widened to double.
TileBounds tile_bounds_of_record(const PhongclItemBounds& record);
std::vector<TileBounds> tile_bounds_of_records(const PhongclItemBounds* records, const TileGrid& grid);

// The tiles' bounds from bound_work_items's records, one per work-item; `pool` merges rows of
// tiles in parallel (may be null).
std::vector<TileBounds> merge_item_bounds(const PhongclItemBounds* items, std::size_t count, const TileGrid& grid,
                                          WorkerPool* pool = nullptr);

// The lights of the kernel's array, first `directional` directional ones, then `point`
// point lights, then the spot lights.
struct LightArray {
    const std::vector<PhongclLight>* lights = nullptr;
    unsigned directional = 0, point = 0, spot = 0;
    LightLoop kind_of(std::size_t index) const;
};

// One pass of the binning: the lights of a candidate set bounded over every tile that reads
// the set, 16 lights at a time (what kernels/bound_tile_lights.cl takes).
struct BoundingPass {
    const std::vector<PreparedTile>* tiles = nullptr;
    std::vector<std::vector<cl_uint>> sets;  // indices of positional lights, each once a set
    // Per block of 16 lights: x the tile, y the set, z the block's first light in the set / 16.
    std::vector<cl_uint4> blocks;
    // The lights and the model are those of the bounder's last pass (a frame's later passes):
    // what it made of each light then may be used again.
    bool same_lights = false;
    // Each block's summary is worked out (else its floats are not written).
    bool summaries = false;
};

// Evaluates a pass's bounds: bound()[112 b + 16 c + j] is channel c of the upper bound of light
// 16 blocks[b].z + j of the block's set over its tile (0 past the set's end), in float,
// rounded up, bound()[112 b + 16 (3 + c) + j] its lower bound, rounded down, and where the
// pass asks for summaries bound()[112 b + 96 ...] the block's (PhongclBlockBounds). The array
// stays the bounder's and is valid until its next bound(). The binning's hot loop, so it has
// two implementations: on the host in double (HostLightBounder, light_bound itself) and on
// the OpenCL device in float, 16 lights per work-item (ClLightBounder, cl_light_bounder.h).
class LightBounder {
public:
    virtual ~LightBounder() = default;
    virtual const float* bound(const BoundingPass& pass, const LightArray& lights, const CullingModel& model) = 0;
};

class HostLightBounder : public LightBounder {
public:
    explicit HostLightBounder(WorkerPool* pool) : pool_(pool) {}
    const float* bound(const BoundingPass& pass, const LightArray& lights, const CullingModel& model) override;

private:
    WorkerPool* pool_;
    std::vector<float> out_;
};

// Every tile's list, as the kernel reads it (PHONGCL_LIGHT_LISTS), and what it took.
struct TileLightLists {
    std::vector<cl_uint4> ranges;  // per tile: start in indices, directional, point, spot counts
    std::vector<cl_uint> indices;  // ascending within each tile and kind
    std::size_t lit_tiles = 0;
    double mean_kept = 0.0;        // lights kept per lit tile, on average
    double mean_kept_fraction = 0.0;
    // The same share over the whole frame when this was one band of it (cull_lights's
    // counter): what decides whether the frame is shaded culled. Else mean_kept_fraction.
    double frame_mean_kept_fraction = 0.0;
    // Per tile, the width of the range its dropped lights' sum lies in, in each channel (the
    // sum of their upper bounds less that of their lower bounds, rounded up; w 0): what they
    // add at any lit pixel of the tile lies in [A, A + width], A the lower bounds' sum.
    std::vector<cl_float4> dropped;
    // Per tile, the middle of that range, A + width/2 (w 0): what the kernel adds for them, which
    // leaves an error of at most width/2.
    std::vector<cl_float4> dropped_midpoint;
    // The largest of those widths in any channel of any tile: at most the budget.
    double largest_dropped_bound = 0.0;
    // The coarse tiles kept more than give_up_fraction of the lights: culling would not pay,
    // and no lists were made.
    bool gave_up = false;
};

// Culls `lights` for every tile within `error_budget` (≥ 0, in the [0,1] units of the
// clamped colour, per channel). `pool` shares the selection among threads (may be null);
// `bounder` evaluates the positional lights' bounds (null: HostLightBounder on `pool`).
// When the coarse tiles keep more than `give_up_fraction` of the lights on average, stops
// before the fine tiles, which would cost the most, and says so (gave_up).
// With a `counter`, the tiles are one band of a frame (its grid the band's rows, which start on
// a coarse tile's row) and those decisions are the whole frame's, from counts added over its
// bands (shading/band_counts.h): give_up_fraction < 1 calls the counter the same number of
// times on every band, an empty band (no tiles) included.
TileLightLists cull_lights(const LightArray& lights, const std::vector<TileBounds>& tiles, const TileGrid& grid,
                           const CullingModel& model, double error_budget, WorkerPool* pool,
                           double give_up_fraction = 1.0, LightBounder* bounder = nullptr,
                           const BandCounter& counter = {});

// What cull_lights keeps from one call to the next: a frame's large arrays (at 4,096 lights
// among the bunny, the fine pass's 6 MB of pairs and the lists' 15 MB of indices). Made anew
// each frame, they came from fresh pages, a fault and a zeroing every 4 KB, whenever glibc's
// moving threshold for mapping large blocks put them there: in some processes and not others,
// half of the bunny's binning (bench/NOTES.md, "The coarse pass's lights in space order").
struct CullingScratch {
    std::vector<PreparedTile> fine_tiles;
    std::vector<cl_uint4> fine_blocks;
    std::vector<std::vector<cl_uint>> kept;
};

// The same, into `out`, whose arrays it reuses, with `scratch` kept by the caller between
// calls (a shader between frames).
void cull_lights(const LightArray& lights, const std::vector<TileBounds>& tiles, const TileGrid& grid,
                 const CullingModel& model, double error_budget, WorkerPool* pool, double give_up_fraction,
                 LightBounder* bounder, const BandCounter& counter, CullingScratch& scratch, TileLightLists& out);

}  // namespace phongcl
