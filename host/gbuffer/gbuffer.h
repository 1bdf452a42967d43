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

// Which planes a G-buffer holds. Normals always: every covered pixel is lit through its
// normal. A scene that needs less leaves the rest out, so the rasterizer stores and the
// shading kernel loads only the bytes that change the image (the shading plan decides,
// shading/kernel_plan.h gbuffer_planes_for; docs/gbuffer-planes.md gives the rules).
struct GBufferPlanes {
    // pos_x, pos_y, pos_z. Without them no position is stored; the rasterizer instead writes
    // a zero normal where the position would fail the usable-pixel rule
    // (kernels/phongcl_shared.h), which the shaders treat alike when nothing else reads the
    // position.
    bool positions = true;
    // The material indices. Without them `coverage` says which pixels a surface covers, and
    // every covered pixel has material 0.
    bool material = true;

    static GBufferPlanes all() { return {}; }
    bool complete() const { return positions && material; }
    // Holds at least what `needed` asks for.
    bool holds(const GBufferPlanes& needed) const {
        return (positions || !needed.positions) && (material || !needed.material);
    }
    bool operator==(const GBufferPlanes& o) const { return positions == o.positions && material == o.material; }
    bool operator!=(const GBufferPlanes& o) const { return !(*this == o); }
};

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
    // Held instead of `material` (planes.material false): 1 where a surface covers the pixel,
    // 0 for background. A byte, not a sentinel in the normals: any normal, (0,0,0) included,
    // is a legitimate covered pixel (one the shaders do not light), so no normal value could
    // mean "background" without a non-finite one.
    AlignedVector<std::uint8_t> coverage;
    // The planes this G-buffer holds; the others are empty.
    GBufferPlanes planes;
    // Where these rows lie in their frame: rows [first_row, first_row + height) of a frame
    // frame_height rows high (a band of a frame split across processes, whose light culling
    // decides as the whole frame: shading/band_counts.h). frame_height 0: the whole frame.
    int first_row = 0;
    int frame_height = 0;

    GBuffer() = default;
    GBuffer(int w, int h, GBufferPlanes held = GBufferPlanes::all()) { resize(w, h, held); }

    std::size_t pixel_count() const { return std::size_t(width) * std::size_t(height); }
    int full_frame_height() const { return frame_height > 0 ? frame_height : height; }

    // Sizes the planes `held` names, empties the others, and marks every pixel background.
    void resize(int w, int h, GBufferPlanes held = GBufferPlanes::all()) {
        width = w;
        height = h;
        planes = held;
        const std::size_t n = pixel_count();
        for (auto* plane : {&pos_x, &pos_y, &pos_z}) plane->assign(held.positions ? n : 0, 0.0f);
        for (auto* plane : {&normal_x, &normal_y, &normal_z}) plane->assign(n, 0.0f);
        material.assign(held.material ? n : 0, PHONGCL_BACKGROUND);
        coverage.assign(held.material ? 0 : n, std::uint8_t(0));
    }

    // Every plane `planes` names has a value per pixel (a moved-from G-buffer has none).
    bool sized() const {
        const std::size_t n = pixel_count();
        return normal_x.size() == n && normal_y.size() == n && normal_z.size() == n &&
               (!planes.positions || (pos_x.size() == n && pos_y.size() == n && pos_z.size() == n)) &&
               (planes.material ? material.size() == n : coverage.size() == n);
    }

    bool covered(std::size_t i) const {
        return planes.material ? material[i] != PHONGCL_BACKGROUND : coverage[i] != 0;
    }
    // The material index as the shaders read it: PHONGCL_BACKGROUND where nothing is covered.
    std::uint32_t material_at(std::size_t i) const {
        if (planes.material) return material[i];
        return coverage[i] ? 0u : PHONGCL_BACKGROUND;
    }

    // Writes one pixel's surface: eye-space position, normal (any length), material index,
    // into the planes it holds (without a material plane, only whether it is covered).
    void set(std::size_t i, const glm::vec3& pos_view, const glm::vec3& normal_view, std::uint32_t material_index) {
        if (planes.positions) {
            pos_x[i] = pos_view.x;
            pos_y[i] = pos_view.y;
            pos_z[i] = pos_view.z;
        }
        normal_x[i] = normal_view.x;
        normal_y[i] = normal_view.y;
        normal_z[i] = normal_view.z;
        if (planes.material)
            material[i] = material_index;
        else
            coverage[i] = material_index != PHONGCL_BACKGROUND;
    }
};

// Rows [begin, end) of `gbuffer` as a G-buffer of their own (a band of a frame split across
// processes). The caller keeps the rows inside the G-buffer.
inline GBuffer gbuffer_rows(const GBuffer& gbuffer, int begin, int end) {
    GBuffer band(gbuffer.width, end - begin, gbuffer.planes);
    band.first_row = gbuffer.first_row + begin;
    band.frame_height = gbuffer.full_frame_height();
    const std::size_t first = std::size_t(begin) * std::size_t(gbuffer.width);
    const std::size_t count = band.pixel_count();
    // The band holds the planes the G-buffer holds; a plane it does not hold is empty in both.
    auto copy = [&](const auto& from, auto& to) {
        if (!to.empty()) std::copy_n(from.begin() + std::ptrdiff_t(first), count, to.begin());
    };
    copy(gbuffer.pos_x, band.pos_x);
    copy(gbuffer.pos_y, band.pos_y);
    copy(gbuffer.pos_z, band.pos_z);
    copy(gbuffer.normal_x, band.normal_x);
    copy(gbuffer.normal_y, band.normal_y);
    copy(gbuffer.normal_z, band.normal_z);
    copy(gbuffer.material, band.material);
    copy(gbuffer.coverage, band.coverage);
    return band;
}

}  // namespace phongcl
