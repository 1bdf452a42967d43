// Stage 4, shading: deciding which kernel program a scene needs and what it is passed.
#pragma once

#include "kernels/phongcl_shared.h"
#include "shading/power_approximation.h"
#include "shading/shaded_image.h"
#include "shading/shading_inputs.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace phongcl {

// The ways the OpenCL shader can evaluate the equation, selected by ClShaderOptions::variant.
// A method becomes a new entry here, a name in kernel_variant_name, and the kernel file and
// -D options it selects in plan_shading_kernel, and a place in all_kernel_variants(), which the
// benchmarks and tests enumerate.
enum class KernelVariant {
    exact,            // kernels/shade_phong.cl: float, 16 pixels per work-item, exact integer powers
    fast_math,        // the same built with -cl-fast-relaxed-math
    power_table,      // the exact kernel with Mesa's shine table for the highlight's power
    power_exp2_log2,  // ... with 2^(q log2 x) by short polynomials
    power_schlick,    // ... with Schlick's rational approximation
    half_gbuffer,     // the exact kernel reading positions and normals stored as half (16 of 28 bytes a pixel)
    per_pixel,        // kernels/shade_per_pixel.cl: one pixel per work-item, library pow (the baseline)
};

// Every variant, in the order above.
const std::vector<KernelVariant>& all_kernel_variants();

std::string kernel_variant_name(KernelVariant variant);
// Throws std::invalid_argument listing the known names.
KernelVariant kernel_variant_from_name(const std::string& name);
// How the variant raises the highlight's base to the shininess.
PowerApproximation power_approximation_of(KernelVariant variant);

struct ClShaderOptions {
    KernelVariant variant = KernelVariant::exact;
    // Compile only what the scene uses. Off: one generic program with every feature, which
    // exists so benchmarks can measure what specialization buys.
    bool specialize = true;
    bool flush_denormals = true;      // -cl-denorms-are-zero
    std::string extra_build_options;  // appended verbatim; for experiments in bench/
    std::size_t work_group_size = 0;  // work-items per group; 0 picks kDefaultWorkGroupSize
};

inline ClShaderOptions options_for_variant(KernelVariant variant) {
    ClShaderOptions options;
    options.variant = variant;
    return options;
}

inline constexpr std::size_t kDefaultWorkGroupSize = 64;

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
    glm::vec4 global_ambient{0.0f};
    // Global ambient plus the ambient of every light whose att·spot the kernel treats as 1.
    glm::vec4 folded_ambient{0.0f};
    glm::vec4 background{0.0f};
    glm::vec4 depth_cue{1.0f, 0.0f, 1.0f, 1.0f};  // s0 = x + y·pos_z held to [z, w]
    glm::vec4 depth_cue_color{0.0f};
    float far_distance = 100.0f;
    // The six position and normal planes are half, packed by kernels/pack_half_gbuffer.cl.
    bool half_gbuffer = false;
};

// max_constant_bytes is the device's CL_DEVICE_MAX_CONSTANT_BUFFER_SIZE.
KernelPlan plan_shading_kernel(const ShadingInputs& inputs, const ShadeRequest& request,
                               const ClShaderOptions& options, std::size_t max_constant_bytes);

}  // namespace phongcl
