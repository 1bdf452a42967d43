// Stage 4, shading: deciding which kernel program a scene needs and what it is passed.
//
// plan_shading_kernel() composes four parts: the lights (sorted by kind, packed, their
// constant ambient folded), the materials, the depth cue, and the build options. Where the
// kernel evaluates a rewritten form of the equation, the rewrite is a named function below,
// tested on its own against the form it replaces (tests/test_kernel_rewrites.cpp).
#pragma once

#include "gbuffer/gbuffer.h"
#include "kernels/phongcl_shared.h"
#include "shading/band_counts.h"
#include "shading/kernel_variants.h"
#include "shading/power_approximation.h"
#include "shading/shaded_image.h"
#include "shading/shading_inputs.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace phongcl {

// When ClShader culls lights per tile (shading/light_culling.h).
enum class LightCulling {
    off,        // every light at every pixel: the dense kernel
    automatic,  // when it should pay: enough positional lights, and a budget or spot lights to cut with;
                // falls back to the dense kernel when the tiles keep nearly every light
    always,     // whenever the variant can (for tests and benchmarks)
};

// Where light culling evaluates its per-tile bounds (bench/NOTES.md, "Binning on the device").
enum class CullingBinning {
    device,  // 16 lights per work-item in float, kernels/bound_tile_lights.cl
    host,    // in double, light_bounds.h, on the host's threads
};

// How light culling's first step reads the G-buffer into tiles' bounds.
enum class TileRecords {
    // bound_tiles, one record a tile, where each work-item lies in one row of one tile (the
    // width and the tile side multiples of 16); else work_items.
    whole_tiles,
    // bound_work_items, one record a work-item, merged by tile on the host: any frame width.
    // For tests and benchmarks, which hold the two to the same bounds.
    work_items,
};

struct ClShaderOptions {
    KernelVariant variant = KernelVariant::exact;
    // The largest error, per pixel and RGB channel in the [0,1] units of the clamped colour,
    // that dropping lights may add. 0: only lights that add exactly nothing to a tile go,
    // and the image is the dense image bit for bit.
    double error_budget = 0.0;
    LightCulling culling = LightCulling::automatic;
    unsigned tile_size = PHONGCL_TILE_SIZE;  // culling tiles' side in pixels (bench/NOTES.md measures the choice)
    CullingBinning binning = CullingBinning::device;
    TileRecords tile_records = TileRecords::whole_tiles;
    // Compile only what the scene uses. Off: one generic program with every feature, which
    // exists so benchmarks can measure what specialization buys.
    bool specialize = true;
    bool flush_denormals = true;      // -cl-denorms-are-zero
    // Stop a work-item's light sums once all its lit pixels have saturated, where the host can
    // tell that the image stays bit for bit the same (PHONGCL_CLAMP_SHORTCUT in
    // kernels/shade_phong.cl). Off: always every light, for benchmarks and tests to compare.
    bool clamp_shortcut = true;
    std::string extra_build_options;  // appended verbatim; for experiments in bench/
    std::size_t work_group_size = 0;  // work-items per group; 0 picks kDefaultWorkGroupSize
    // Set when every G-buffer this shader is given is one band of a frame split across
    // processes (GBuffer::first_row, frame_height), every band shaded by such a shader once:
    // automatic culling's decisions then count over all the bands (shading/band_counts.h), so
    // the split frame is culled or dense as the whole frame is. Empty: each G-buffer decides alone.
    BandCounter count_bands;
};

inline ClShaderOptions options_for_variant(KernelVariant variant) {
    ClShaderOptions options;
    options.variant = variant;
    return options;
}

inline constexpr std::size_t kDefaultWorkGroupSize = PHONGCL_WORK_GROUP_SIZE;

// Everything one kernel launch needs, worked out on the host.
struct KernelPlan {
    std::string file;         // in kernels/
    std::string kernel_name;
    std::string build_options;
    std::size_t pixels_per_item = 1;
    // Sorted by kind: directional, then point, then spot; never empty (a placeholder when
    // the scene has no lights, with all counts zero).
    std::vector<PhongclLight> lights;
    cl_uint directional_count = 0, point_count = 0, spot_count = 0;
    std::vector<PhongclMaterial> materials;  // never empty
    // PHONGCL_POWER_TABLE: one table per material, in the materials' order (see
    // power_table); else a single placeholder entry, since a kernel argument cannot be empty.
    std::vector<float> power_tables;
    bool lights_in_constant = false;
    bool materials_in_constant = false;
    // The launch's scalars as the kernel receives them (counts and sizes filled by the shader).
    PhongclShadingParameters parameters{};
    // The six position and normal planes are half, packed by kernels/pack_half_gbuffer.cl.
    bool half_gbuffer = false;
    // The program sums point lights' ambient per pixel (PHONGCL_ATTENUATION); else the host
    // folded it into parameters.folded_ambient.
    bool point_ambient_in_loop = true;
    bool specializable = true;  // the kernel file honours the PHONGCL_* options, light lists among them
    // The G-buffer planes the program reads (gbuffer_planes_for); a G-buffer may hold more.
    GBufferPlanes planes;
};

// The G-buffer planes the kernel ClShader runs for `inputs` reads, so the rasterizer can
// leave the rest out (docs/gbuffer-planes.md):
// - positions when some light is positional (L and attenuation vary over the surface), the
//   viewer is local (V = -P), a depth cue is on (it reads pos_z), or culling is forced on
//   (its tile bounds box the positions: automatic culling needs positional lights anyway);
// - material when the table has more than one entry (back materials are entries of their
//   own); with one, a byte of coverage says which pixels have it;
// - normals always.
// Every plane for the programs that are not specialized: the unspecialized one, the
// one-pixel baseline, and the half variant, whose packer converts all six float planes.
GBufferPlanes gbuffer_planes_for(const ShadingInputs& inputs, const ClShaderOptions& options);

// The -D options that make the kernel read a G-buffer holding `held`: PHONGCL_NO_POSITIONS,
// PHONGCL_COVERAGE_MASK, or nothing for a complete one.
std::string gbuffer_plane_build_options(const GBufferPlanes& held);

// max_constant_bytes is the device's CL_DEVICE_MAX_CONSTANT_BUFFER_SIZE.
KernelPlan plan_shading_kernel(const ShadingInputs& inputs, const ShadeRequest& request,
                               const ClShaderOptions& options, std::size_t max_constant_bytes);

// ---- The rewrites of the equation the kernels rely on --------------------------------------

// A directional light's spot factor is the same at every pixel (L is constant), so the host
// multiplies the light's colours by it once: max(−L·S, 0)^exponent inside the cone, 0 outside,
// 1 for a light that is no spot.
double directional_spot_factor(const Light& light);

// The ambient the kernel adds without summing it per pixel: the light model's, plus
// factor·Ia of each directional light (its att·spot is that constant), plus Ia of each point
// light when the program has no attenuation (att·spot = 1). `folds_point_lights` says
// whether the program folds point lights (plan_shading_kernel decides).
glm::dvec3 folded_ambient(const ShadingInputs& inputs, bool folds_point_lights);

// The depth cue s0 = clamp(sb + (z0 − zb)(sf − sb)/(zf − zb)) with z0 = (far + pos_z)/(far − near),
// as the kernel evaluates it: s0 = clamp(a + b·pos_z, lo, hi), returned as (a, b, lo, hi).
// Without a depth cue: s0 = 1 everywhere, (1, 0, 1, 1).
glm::dvec4 depth_cue_as_affine(const std::optional<DepthCue>& cue, double near, double far);

}  // namespace phongcl
