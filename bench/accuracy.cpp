// Benchmarks, accuracy: error statistics of one image against the reference, on covered pixels.
#include "bench/accuracy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace phongcl::bench {

namespace {

void require_color_planes(const ShadedImage& image, const GBuffer& gbuffer, const char* which) {
    const std::size_t n = gbuffer.pixel_count();
    if (image.width != gbuffer.width || image.height != gbuffer.height)
        throw std::invalid_argument(std::string("accuracy: the ") + which + " image is not the G-buffer's size");
    if (image.red.size() != n || image.green.size() != n || image.blue.size() != n)
        throw std::invalid_argument(std::string("accuracy: the ") + which + " image has no color planes");
}

}  // namespace

AccuracyMetrics measure_accuracy(const ShadedImage& test, const ShadedImage& reference, const GBuffer& gbuffer) {
    require_color_planes(test, gbuffer, "tested");
    require_color_planes(reference, gbuffer, "reference");
    const std::size_t n = gbuffer.pixel_count();
    const bool both_have_rgba8 = test.rgba8.size() == n && reference.rgba8.size() == n;

    AccuracyMetrics m;
    double sum_squared = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!gbuffer.covered(i)) continue;
        ++m.covered_pixels;
        const float t[3] = {test.red[i], test.green[i], test.blue[i]};
        const float r[3] = {reference.red[i], reference.green[i], reference.blue[i]};
        for (int c = 0; c < 3; ++c) {
            const double e = std::abs(double(t[c]) - double(r[c]));
            m.max_abs_error = std::max(m.max_abs_error, e);
            sum_squared += e * e;
        }
        const std::uint32_t t8 = both_have_rgba8 ? test.rgba8[i] : pack_rgba8(t[0], t[1], t[2]);
        const std::uint32_t r8 = both_have_rgba8 ? reference.rgba8[i] : pack_rgba8(r[0], r[1], r[2]);
        if ((t8 & 0x00FFFFFFu) != (r8 & 0x00FFFFFFu)) ++m.differing_8bit_pixels;
    }
    if (m.covered_pixels == 0) {
        m.psnr_db = std::numeric_limits<double>::infinity();
        return m;
    }
    const double mse = sum_squared / double(3 * m.covered_pixels);
    m.rmse = std::sqrt(mse);
    m.psnr_db = mse > 0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
    m.differing_8bit_share = double(m.differing_8bit_pixels) / double(m.covered_pixels);
    return m;
}

}  // namespace phongcl::bench
