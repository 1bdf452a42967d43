// Stage 4, shading: the OpenCL kernels behind the Shader interface.
#pragma once

#include "cl/runtime.h"
#include "shading/cl_light_bounder.h"
#include "shading/kernel_plan.h"
#include "shading/half_gbuffer_packer.h"
#include "shading/light_culling.h"
#include "shading/shader.h"

#include <map>
#include <memory>
#include <utility>

namespace phongcl {

class WorkerPool;

// What the last shade() did about light culling.
struct CullingReport {
    bool tried = false;        // the options and the scene asked for culling (bounds, or the look ahead)
    bool culled = false;       // the kernel read per-tile lists; else it ran dense
    double binning_seconds = 0.0;  // bounding, merging and culling, wall time
    // Of which: bound_work_items's device time (the tiles' bounds), and bound_tile_lights's
    // (the lights' bounds over them; 0 when the host evaluates those).
    double tile_bounds_seconds = 0.0, light_bounds_seconds = 0.0;
    // The tiles' bounds were the last call's, kept (ShadeRequest::same_gbuffer): no bounds
    // kernel ran, and tile_bounds_seconds is 0.
    bool tile_bounds_kept = false;
    double mean_kept = 0.0;        // lights a lit tile kept, on average
    double mean_kept_fraction = 0.0;
    // The largest error dropping lights may add at a pixel (half the largest width of a tile's
    // dropped range, which the kernel's midpoint leaves): at most the error budget.
    double largest_dropped_bound = 0.0;
    std::size_t lit_tiles = 0;
    // The look ahead of automatic culling (culling_outlook.h), before any bound: the lit pixels
    // it sampled, the least share of the lights their tiles keep, and whether that alone sent
    // the frame to the dense kernel (no bounds were computed then). For a band of a split frame
    // (ClShaderOptions::count_bands) these are the whole frame's; the fields above, the band's.
    std::size_t sampled_pixels = 0;
    double least_kept_fraction = 0.0;
    bool looked_ahead_only = false;
};

// Shades on the OpenCL device with the kernel variant its options name, compiled for what
// each scene uses (see plan_shading_kernel). The G-buffer and the image are wrapped with
// CL_MEM_USE_HOST_PTR, so on PoCL's CPU device the kernel reads and writes them in place.
class ClShader : public Shader {
public:
    explicit ClShader(ClRuntime& runtime, ClShaderOptions options = {});
    ~ClShader() override;

    std::string name() const override { return "opencl-" + kernel_variant_name(options_.variant); }
    void shade(const GBuffer& gbuffer, const ShadingInputs& inputs, const ShadeRequest& request,
               ShadedImage& out) override;
    // What the planned kernel reads (gbuffer_planes_for); shade() refuses a G-buffer holding less.
    GBufferPlanes gbuffer_planes(const ShadingInputs& inputs) const override;

    const ClShaderOptions& options() const { return options_; }
    // The build options of the program the last shade() ran.
    const std::string& last_build_options() const { return last_build_options_; }
    // The device time of the last shade()'s kernel, from its profiling events (0 when the
    // G-buffer was empty). Excludes building, buffer setup and synchronization.
    double last_kernel_seconds() const { return last_kernel_seconds_; }
    // The half_gbuffer variant packs positions and normals to half before shading
    // (kernels/pack_half_gbuffer.cl): the device time of the last shade()'s packing kernel,
    // 0 for the other variants. last_kernel_seconds() leaves it out, since a rasterizer could
    // write half itself; shade()'s wall time includes it.
    double last_packing_seconds() const { return last_packing_seconds_; }
    const CullingReport& last_culling() const { return last_culling_; }
    // The tiles' bounds the last shade() culled with (empty when it did not bound any).
    const std::vector<TileBounds>& last_tile_bounds() const { return last_tile_bounds_; }

private:
    ClRuntime& runtime_;
    ClShaderOptions options_;
    std::string last_build_options_;
    double last_kernel_seconds_ = 0.0;
    double last_packing_seconds_ = 0.0;
    // light_bound's allowance for an approximate power, per (power method, shininess).
    double power_error_of(PowerApproximation power, float shininess);
    std::map<std::pair<int, float>, double> power_errors_;

    CullingReport last_culling_;
    std::vector<TileBounds> last_tile_bounds_;
    // The last tiles' bounds made, and what from besides the G-buffer's values: they serve
    // again (ShadeRequest::same_gbuffer) only for the same G-buffer object and size, bounds
    // program, tile grid and materials.
    struct TileBoundsSource {
        const GBuffer* gbuffer = nullptr;
        int width = 0, height = 0;
        std::string program_options;
        unsigned tile_size = 0;
        std::vector<PhongclMaterial> materials;
        bool operator==(const TileBoundsSource& other) const;
    };
    struct KeptTileBounds {
        TileBoundsSource source;
        std::vector<TileBounds> bounds;
    };
    KeptTileBounds kept_tile_bounds_;
    AlignedVector<PhongclItemBounds> item_records_;  // bound_work_items's records, reused between frames
    std::unique_ptr<HalfGBufferPacker> packer_;  // made on the first half_gbuffer shade()
    std::unique_ptr<WorkerPool> culling_pool_;   // made on the first culled shade()
    std::unique_ptr<ClLightBounder> bounder_;    // likewise, when the bounds go to the device
    // The culling's lists and large arrays, their storage reused between frames.
    CullingScratch culling_scratch_;
    TileLightLists culling_lists_;
};

}  // namespace phongcl
