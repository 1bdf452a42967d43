// Stage 3, the G-buffer: what rasterization hands to shading, one plane per quantity.
//
// Structure of arrays, because the shading kernels load 16 neighbouring pixels of one
// quantity into one float16 register: each plane is a contiguous, 64-byte aligned array of
// width·height values, row-major, row 0 at the top of the image.
#pragma once

#include "kernels/phongcl_shared.h"
#include "support/aligned_vector.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace phongcl {

struct GBuffer {
    int width = 0;
    int height = 0;

    // Eye-space surface position (camera at the origin looking down −z).
    AlignedVector<float> pos_x, pos_y, pos_z;
    // Eye-space normal, interpolated: NOT unit length; the shader renormalizes.
    // Already flipped toward the viewer on a kept back face (two-sided lighting).
    AlignedVector<float> normal_x, normal_y, normal_z;
    // Index into the shading material table, or PHONGCL_BACKGROUND for an uncovered pixel.
    AlignedVector<std::uint32_t> material;

    GBuffer() = default;
    GBuffer(int w, int h) { resize(w, h); }

    std::size_t pixel_count() const { return std::size_t(width) * std::size_t(height); }

    // Sizes every plane and marks every pixel background.
    void resize(int w, int h) {
        width = w;
        height = h;
        const std::size_t n = pixel_count();
        for (auto* plane : {&pos_x, &pos_y, &pos_z, &normal_x, &normal_y, &normal_z})
            plane->assign(n, 0.0f);
        material.assign(n, PHONGCL_BACKGROUND);
    }

    bool covered(std::size_t i) const { return material[i] != PHONGCL_BACKGROUND; }

    // Writes one pixel's surface: eye-space position, normal (any length), material index.
    void set(std::size_t i, const glm::vec3& pos_view, const glm::vec3& normal_view, std::uint32_t material_index) {
        pos_x[i] = pos_view.x;
        pos_y[i] = pos_view.y;
        pos_z[i] = pos_view.z;
        normal_x[i] = normal_view.x;
        normal_y[i] = normal_view.y;
        normal_z[i] = normal_view.z;
        material[i] = material_index;
    }
};

// Rows [begin, end) of `gbuffer` as a G-buffer of their own (a band of a frame split across
// processes). The caller keeps the rows inside the G-buffer.
inline GBuffer gbuffer_rows(const GBuffer& gbuffer, int begin, int end) {
    GBuffer band(gbuffer.width, end - begin);
    const std::size_t first = std::size_t(begin) * std::size_t(gbuffer.width);
    const std::size_t count = band.pixel_count();
    auto copy = [&](const auto& from, auto& to) { std::copy_n(from.begin() + std::ptrdiff_t(first), count, to.begin()); };
    copy(gbuffer.pos_x, band.pos_x);
    copy(gbuffer.pos_y, band.pos_y);
    copy(gbuffer.pos_z, band.pos_z);
    copy(gbuffer.normal_x, band.normal_x);
    copy(gbuffer.normal_y, band.normal_y);
    copy(gbuffer.normal_z, band.normal_z);
    copy(gbuffer.material, band.material);
    return band;
}

}  // namespace phongcl
