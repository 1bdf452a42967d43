// The pipeline end to end, split: a frame's rows cut into bands of about equal predicted cost,
// one per process of a job (host/distributed/ gathers them).
//
// The cost of a pixel is what the shading kernel spends on it: a covered pixel evaluates every
// light the kernel reads for it, a background pixel only loads its material and stores the
// background. It is predicted before the frame is rasterized, from a raster of the same view
// at 1/kCostSampling of the resolution in each direction (1/64 of the tile work); every
// process computes the same prediction from the same scene, so the split needs no message.
// The lights counted per covered pixel are all of the scene's: a first pass cannot know which
// ones light culling (shading/light_culling.h) will drop, so spot cones and culled tiles are
// where the prediction misses (docs/distributed.md measures the imbalance it leaves).
//
// Bands start and end on multiples of PHONGCL_TILE_SIZE rows. Then a band's work-items of 16
// pixels are the whole frame's (16 · rows · width is a multiple of 16) and so are its culling
// tiles, so each pixel of a band is lit with the same inputs in the same order as in the whole
// frame: the gathered image is the single process's bit for bit. With an error budget E > 0
// the coarse culling tiles (kCoarseFactor fine ones a side) decide what the fine ones may
// drop, so bands are aligned to them instead (band_alignment), and whether culling pays is
// decided from counts added over the bands (RenderOptions::count_bands, shading/band_counts.h),
// so a band is culled or dense as the whole frame is (docs/distributed.md).
#pragma once

#include "gbuffer/gbuffer.h"
#include "gbuffer/rasterizer.h"
#include "geometry/view_geometry.h"
#include "shading/light_culling.h"

#include <cstddef>
#include <vector>

namespace phongcl {

inline constexpr int kCostSampling = 8;
// A background pixel's cost, in units of one light evaluated at a covered pixel, and a covered
// pixel's cost besides its lights (its loads, normalization, clamp and stores).
inline constexpr double kBackgroundPixelCost = 1.0;
inline constexpr double kCoveredPixelCost = 2.0;

// The rows a band's boundaries fall on a multiple of: a culling tile's, or with a budget
// E > 0 a coarse culling tile's.
int band_alignment(double error_budget);

// The predicted shading cost of each row of `view`'s frame (view.height entries): covered
// pixels × (lights + kCoveredPixelCost) + background pixels × kBackgroundPixelCost, from the
// coarse raster. `raster_threads` as RasterOptions::threads.
std::vector<double> predict_row_costs(const ViewGeometry& view, std::size_t light_count, int raster_threads = 0);

// Cuts rows 0 .. row_costs.size() into `parts` consecutive bands (in order, covering every
// row once) whose summed costs are as equal as boundaries on multiples of `alignment` rows
// allow: each boundary is the aligned row nearest to where the running cost crosses k/parts
// of the total. With fewer aligned blocks than parts, some bands are empty (begin == end).
std::vector<RowRange> split_rows(const std::vector<double>& row_costs, int parts, int alignment);

// The same costs read from a G-buffer the caller already has (shade of a saved one): exact
// coverage, no prediction.
std::vector<double> row_costs_of_gbuffer(const GBuffer& gbuffer, std::size_t light_count);

}  // namespace phongcl
