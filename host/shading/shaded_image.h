// Stage 4 → 5: what a shader (kernel or reference) produces, before it becomes an image file.
#pragma once

#include "errors.h"
#include "gbuffer/shading_points.h"
#include "support/aligned_vector.h"

#include <cstdint>

namespace phongcl {

// Which outputs a shading call should fill; each one it fills costs memory bandwidth.
struct ShadeRequest {
    bool color = true;       // float, clamped to [0,1] then depth-cued: EXR output, accuracy tests
    bool unclamped = false;  // float, the sum before the clamp (no depth cue): HDR output, studies
    bool rgba8 = true;       // 8-bit, round(255·color): PNG output
    // The G-buffer is the one the shader's last call read, unchanged (a frame of a sequence
    // whose camera did not move): the shader may reuse what it derived from it alone.
    bool same_gbuffer = false;
};

// Planar like the G-buffer, so the kernels store 16 pixels of one channel with one vstore16.
struct ShadedImage {
    int width = 0;
    int height = 0;
    AlignedVector<float> red, green, blue;                                  // final color
    AlignedVector<float> unclamped_red, unclamped_green, unclamped_blue;    // before the clamp
    // Packed R | G<<8 | B<<16 | 255<<24: on a little-endian host the bytes are R, G, B, A.
    AlignedVector<std::uint32_t> rgba8;

    std::size_t pixel_count() const { return std::size_t(width) * std::size_t(height); }

    // Sizes the planes the request asks for and empties the others.
    void allocate(int w, int h, const ShadeRequest& request) {
        width = w;
        height = h;
        const std::size_t n = pixel_count();
        auto size_plane = [n](auto& plane, bool wanted) {
            if (wanted) plane.resize(n); else plane.clear();
        };
        size_plane(red, request.color);
        size_plane(green, request.color);
        size_plane(blue, request.color);
        size_plane(unclamped_red, request.unclamped);
        size_plane(unclamped_green, request.unclamped);
        size_plane(unclamped_blue, request.unclamped);
        size_plane(rgba8, request.rgba8);
    }
};

// The 8-bit quantization every shader uses: round to nearest, as OpenGL's unorm conversion.
inline std::uint8_t quantize_unorm8(float c) {
    return static_cast<std::uint8_t>(c * 255.0f + 0.5f);
}

inline std::uint32_t pack_rgba8(float r, float g, float b) {
    return std::uint32_t(quantize_unorm8(r)) | std::uint32_t(quantize_unorm8(g)) << 8 |
           std::uint32_t(quantize_unorm8(b)) << 16 | 0xFF000000u;
}

// The color planes of an image shaded from a list of points, as the rasterizer takes them.
inline PointColors point_colors_of(const ShadedImage& image) {
    if (image.green.size() != image.red.size() || image.blue.size() != image.red.size())
        throw InternalError("point_colors_of: the color planes differ in size");
    return PointColors{image.red.data(), image.green.data(), image.blue.data(), image.red.size()};
}

}  // namespace phongcl
