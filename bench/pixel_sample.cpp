// Benchmarks, pixel samples: a seeded shuffle of the frame, and the sampled pixels of an image.
#include "bench/pixel_sample.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace phongcl::bench {

namespace {

// SplitMix64, as bench/synthetic.cpp: the same order on every standard library.
std::uint64_t split_mix(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

template <class T>
void gather(const AlignedVector<T>& from, const std::vector<std::size_t>& indices, AlignedVector<T>& to) {
    to.resize(indices.size());
    for (std::size_t k = 0; k < indices.size(); ++k) to[k] = from[indices[k]];
}

}  // namespace

PixelSampler::PixelSampler(const GBuffer& frame, std::uint64_t seed) : frame_(frame), order_(frame.pixel_count()) {
    std::iota(order_.begin(), order_.end(), std::size_t(0));
    // Fisher–Yates.
    std::uint64_t state = seed;
    for (std::size_t i = order_.size(); i > 1; --i) std::swap(order_[i - 1], order_[split_mix(state) % i]);
}

PixelSample PixelSampler::sample(std::size_t n) const {
    if (n == 0 || order_.empty()) throw std::invalid_argument("pixel sample: no pixels to sample");
    PixelSample s;
    s.indices.assign(order_.begin(), order_.begin() + std::ptrdiff_t(std::min(n, order_.size())));
    std::sort(s.indices.begin(), s.indices.end());
    s.gbuffer.width = int(s.indices.size());
    s.gbuffer.height = 1;
    gather(frame_.pos_x, s.indices, s.gbuffer.pos_x);
    gather(frame_.pos_y, s.indices, s.gbuffer.pos_y);
    gather(frame_.pos_z, s.indices, s.gbuffer.pos_z);
    gather(frame_.normal_x, s.indices, s.gbuffer.normal_x);
    gather(frame_.normal_y, s.indices, s.gbuffer.normal_y);
    gather(frame_.normal_z, s.indices, s.gbuffer.normal_z);
    gather(frame_.material, s.indices, s.gbuffer.material);
    return s;
}

ShadedImage gather_pixels(const ShadedImage& frame_image, const std::vector<std::size_t>& indices) {
    if (frame_image.red.size() != frame_image.pixel_count())
        throw std::invalid_argument("gather_pixels: the image has no color planes");
    ShadedImage s;
    s.width = int(indices.size());
    s.height = 1;
    gather(frame_image.red, indices, s.red);
    gather(frame_image.green, indices, s.green);
    gather(frame_image.blue, indices, s.blue);
    if (frame_image.rgba8.size() == frame_image.pixel_count()) gather(frame_image.rgba8, indices, s.rgba8);
    return s;
}

}  // namespace phongcl::bench
