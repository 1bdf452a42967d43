// Stage 3, rasterization: the frame of colors Gouraud and flat shading rasterize into.
#pragma once

#include "support/aligned_vector.h"

#include <cstddef>
#include <cstdint>

namespace phongcl {

// Planar like the G-buffer and the shaded image, row-major, row 0 at the top. A background pixel (covered == 0) holds
// the background color it was given; a covered one the interpolated or per-face color.
struct ColorFrame {
    int width = 0;
    int height = 0;
    AlignedVector<float> red, green, blue;
    AlignedVector<std::uint8_t> covered;  // 1 where a surface covers the pixel, 0 for background

    std::size_t pixel_count() const { return std::size_t(width) * std::size_t(height); }

    void resize(int w, int h) {
        width = w;
        height = h;
        const std::size_t n = pixel_count();
        red.assign(n, 0.0f);
        green.assign(n, 0.0f);
        blue.assign(n, 0.0f);
        covered.assign(n, 0);
    }
};

}  // namespace phongcl
