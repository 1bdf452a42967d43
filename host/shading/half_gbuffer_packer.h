// Stage 4, shading: the half-precision copy of a G-buffer's positions and normals, on the device.
#pragma once

#include "cl/runtime.h"
#include "gbuffer/gbuffer.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace phongcl {

// Runs kernels/pack_half_gbuffer.cl over a float G-buffer into six device buffers of half
// values (pos_x, pos_y, pos_z, normal_x, normal_y, normal_z), which it keeps and reuses while
// the pixel count stays the same. The half_gbuffer kernel variant shades from them; they stand
// for a rasterizer writing half directly, so the packing is timed on its own.
class HalfGBufferPacker {
public:
    static constexpr int kPlanes = 6;

    explicit HalfGBufferPacker(ClRuntime& runtime) : runtime_(runtime) {}

    // Enqueues the packing of a non-empty G-buffer; the shading kernel enqueued after it on
    // the same in-order queue sees its results. Its device time is read by last_seconds()
    // once the queue has finished.
    void pack(const GBuffer& gbuffer);

    std::array<cl::Buffer, kPlanes>& planes() { return planes_; }

    // The device time of the last pack(), from its profiling events; waits for it.
    double last_seconds();

    // The half bit patterns of one plane (0..5, in the order above), read back: for tests.
    std::vector<std::uint16_t> read_plane(int plane);

private:
    ClRuntime& runtime_;
    std::size_t pixels_ = 0;
    std::array<cl::Buffer, kPlanes> planes_;
    cl::Event done_;
};

}  // namespace phongcl
