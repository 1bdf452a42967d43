// Stage 4, shading: the binning's bounds on the OpenCL device, 16 lights per work-item in float
// (kernels/bound_tile_lights.cl), for cull_lights. light_bounds.h's double version is the one
// the tests hold these to: never below it by more than float rounding, and zero exactly where
// it is zero.
#pragma once

#include "cl/runtime.h"
#include "shading/light_culling.h"
#include "support/aligned_vector.h"

#include <array>
#include <vector>

namespace phongcl {

class ClLightBounder : public LightBounder {
public:
    // `pool` shares the packing of a pass among threads (may be null).
    explicit ClLightBounder(ClRuntime& runtime, WorkerPool* pool = nullptr) : runtime_(runtime), pool_(pool) {}
    const float* bound(const BoundingPass& pass, const LightArray& lights, const CullingModel& model) override;

    // The device time of the last bound()'s kernel, and of every bound() since the last reset.
    double last_kernel_seconds() const { return last_kernel_seconds_; }
    double total_kernel_seconds() const { return total_kernel_seconds_; }
    void reset_total() { total_kernel_seconds_ = 0.0; }

private:
    ClRuntime& runtime_;
    WorkerPool* pool_;
    // The kernel's inputs and output, kept between passes and frames.
    AlignedVector<PhongclCullTile> tiles_;
    AlignedVector<PhongclLightBlock> blocks_;
    AlignedVector<cl_uint4> pairs_;
    AlignedVector<PhongclBlockBounds> out_;
    // The lights the passes of a frame name, each packed once as a block's lane.
    std::vector<int> lane_of_light_;
    std::vector<cl_uint> lanes_;
    std::vector<std::array<float, sizeof(PhongclLightBlock) / sizeof(phongcl_float16)>> packed_lanes_;
    std::vector<char> named_tiles_;
    double last_kernel_seconds_ = 0.0;
    double total_kernel_seconds_ = 0.0;
};

// A prepared tile as the kernel reads it, every value rounded outward.
PhongclCullTile pack_cull_tile(const PreparedTile& tile);

}  // namespace phongcl
