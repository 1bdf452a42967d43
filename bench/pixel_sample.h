// Benchmarks, pixel samples: a random subset of a frame's pixels, for the double reference.
//
// The reference is far too slow for a 1080p frame under many lights, so at each point it
// shades a sample of the frame's pixels: its time, scaled by frame pixels / sample pixels,
// estimates a whole frame's, and every other method's accuracy is measured on the same
// pixels of its own full-frame output.
#pragma once

#include "gbuffer/gbuffer.h"
#include "shading/shaded_image.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace phongcl::bench {

struct PixelSample {
    std::vector<std::size_t> indices;  // into the frame, ascending
    GBuffer gbuffer;                   // one row: those pixels, in that order
};

// A fixed random order of a frame's pixels; its first n pixels are the sample of size n, so
// samples of different sizes are nested and every size spreads over the whole frame.
class PixelSampler {
public:
    PixelSampler(const GBuffer& frame, std::uint64_t seed);

    std::size_t frame_pixels() const { return order_.size(); }
    // min(n, frame pixels) pixels; n ≥ 1.
    PixelSample sample(std::size_t n) const;

private:
    const GBuffer& frame_;
    std::vector<std::size_t> order_;
};

// The sampled pixels of a full-frame image: its color planes, and its rgba8 plane when it has one.
ShadedImage gather_pixels(const ShadedImage& frame_image, const std::vector<std::size_t>& indices);

}  // namespace phongcl::bench
