// Stage 4, shading: the binning's bounds on the OpenCL device, 16 lights per work-item in float
// (kernels/bound_tile_lights.cl), for cull_lights. light_bounds.h's double version is the one
// the tests hold these to: never below it by more than float rounding, and zero exactly where
// it is zero.
#pragma once

#include "cl/runtime.h"
#include "shading/light_culling.h"
#include "support/aligned_vector.h"

#include <vector>

namespace phongcl {

class ClLightBounder : public LightBounder {
public:
    explicit ClLightBounder(ClRuntime& runtime) : runtime_(runtime) {}
    const float* bound(const BoundingPass& pass, const LightArray& lights, const CullingModel& model) override;

    // The device time of the last bound()'s kernel, and of every bound() since the last reset.
    double last_kernel_seconds() const { return last_kernel_seconds_; }
    double total_kernel_seconds() const { return total_kernel_seconds_; }
    void reset_total() { total_kernel_seconds_ = 0.0; }

private:
    ClRuntime& runtime_;
    std::vector<PhongclCullTile> tiles_;
    std::vector<PhongclLightBlock> blocks_;
    std::vector<cl_uint4> pairs_;
    AlignedVector<PhongclBlockBounds> out_;  // kept between passes and frames
    double last_kernel_seconds_ = 0.0;
    double total_kernel_seconds_ = 0.0;
};

// A prepared tile as the kernel reads it, every value rounded outward.
PhongclCullTile pack_cull_tile(const PreparedTile& tile);

}  // namespace phongcl
