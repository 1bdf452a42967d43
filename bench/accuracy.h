// Benchmarks, accuracy: how far a shader's image is from the double reference's.
#pragma once

#include "gbuffer/gbuffer.h"
#include "shading/shaded_image.h"

#include <cstddef>

namespace phongcl::bench {

// Measured over the clamped, depth-cued float color (ShadedImage::red/green/blue) of the
// covered pixels only: background pixels are a copy of one color and would dilute every mean.
struct AccuracyMetrics {
    double max_abs_error = 0;          // largest |test − reference| of any channel
    double rmse = 0;                   // root mean square over every channel of every covered pixel
    double psnr_db = 0;                // 10·log10(1 / MSE), peak 1; +infinity when identical
    double differing_8bit_share = 0;   // covered pixels whose 8-bit RGB differs in any channel
    std::size_t covered_pixels = 0;
    std::size_t differing_8bit_pixels = 0;
};

// `test` and `reference` must both hold the color planes, at the G-buffer's size; the 8-bit
// comparison uses their rgba8 planes when both have them (what each shader really writes to
// a PNG), else quantizes the float color the way every shader does (quantize_unorm8).
// Throws std::invalid_argument when sizes or planes do not match: a harness bug, not input.
AccuracyMetrics measure_accuracy(const ShadedImage& test, const ShadedImage& reference, const GBuffer& gbuffer);

}  // namespace phongcl::bench
