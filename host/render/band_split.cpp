// The pipeline end to end, split: predicted row costs and the bands they balance.
#include "render/band_split.h"

#include "errors.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace phongcl {

int band_alignment(double error_budget) {
    return int(PHONGCL_TILE_SIZE) * (error_budget > 0.0 ? int(kCoarseFactor) : 1);
}

std::vector<double> predict_row_costs(const ViewGeometry& view, std::size_t light_count, int raster_threads) {
    // The same camera and meshes at a coarser window: the projection maps the view volume to
    // [-1, 1] whatever the size, so the coarse frame is the whole frame sampled every
    // kCostSampling pixels.
    ViewGeometry coarse = view;
    coarse.width = (view.width + kCostSampling - 1) / kCostSampling;
    coarse.height = (view.height + kCostSampling - 1) / kCostSampling;
    RasterOptions options;
    options.threads = raster_threads;
    GBuffer gbuffer;
    Rasterizer().draw_gbuffer(coarse, gbuffer, options);

    // Each coarse pixel stands for the kCostSampling × kCostSampling pixels around it; a row
    // of the frame takes its coarse row's cost, scaled to the frame's width.
    const std::vector<double> coarse_costs = row_costs_of_gbuffer(gbuffer, light_count);
    const double pixels_per_sample = double(view.width) / double(coarse.width);
    std::vector<double> costs(std::size_t(view.height), 0.0);
    for (int y = 0; y < view.height; ++y)
        costs[std::size_t(y)] = coarse_costs[std::size_t(y / kCostSampling)] * pixels_per_sample;
    return costs;
}

std::vector<RowRange> split_rows(const std::vector<double>& row_costs, int parts, int alignment) {
    if (parts < 1 || alignment < 1)
        throw InternalError("split_rows: " + std::to_string(parts) + " parts aligned to " + std::to_string(alignment));
    const int rows = int(row_costs.size());
    // The running cost at each aligned boundary: boundary b is row min(b · alignment, rows).
    const int blocks = (rows + alignment - 1) / alignment;
    std::vector<double> running(std::size_t(blocks) + 1, 0.0);
    for (int b = 0; b < blocks; ++b) {
        double sum = 0.0;
        for (int y = b * alignment; y < std::min(rows, (b + 1) * alignment); ++y) sum += row_costs[std::size_t(y)];
        running[std::size_t(b) + 1] = running[std::size_t(b)] + sum;
    }
    const double total = running.back();
    std::vector<RowRange> bands(static_cast<std::size_t>(parts));
    int begin_block = 0;
    for (int p = 0; p < parts; ++p) {
        int end_block = blocks;
        if (p + 1 < parts) {
            const double target = total * double(p + 1) / double(parts);
            // The first boundary at or past the target, or the one before it when that is nearer.
            end_block = int(std::lower_bound(running.begin(), running.end(), target) - running.begin());
            end_block = std::min(end_block, blocks);
            if (end_block > 0 && target - running[std::size_t(end_block) - 1] < running[std::size_t(end_block)] - target)
                --end_block;
            end_block = std::max(end_block, begin_block);
        }
        bands[std::size_t(p)] = RowRange{std::min(rows, begin_block * alignment), std::min(rows, end_block * alignment)};
        begin_block = end_block;
    }
    return bands;
}

std::vector<double> row_costs_of_gbuffer(const GBuffer& gbuffer, std::size_t light_count) {
    const double covered_cost = double(light_count) + kCoveredPixelCost;
    std::vector<double> costs(std::size_t(gbuffer.height), 0.0);
    for (int y = 0; y < gbuffer.height; ++y)
        for (int x = 0; x < gbuffer.width; ++x)
            costs[std::size_t(y)] += gbuffer.covered(std::size_t(y) * std::size_t(gbuffer.width) + std::size_t(x))
                                         ? covered_cost
                                         : kBackgroundPixelCost;
    return costs;
}

}  // namespace phongcl
