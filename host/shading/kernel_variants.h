// Stage 4, shading: the ways the OpenCL shader can evaluate the equation, as one table.
//
// A variant is a row of its axes: which kernel file, how the highlight's power is computed,
// which precision the G-buffer is read in, and which build options it adds. Names, the
// CLI's --help list, the benchmark's methods and the tests' sweeps all read this table, so a
// new variant is one row here (and, if it needs one, a new kernel file or PHONGCL_* option).
#pragma once

#include "shading/power_approximation.h"

#include <string>
#include <vector>

namespace phongcl {

enum class KernelVariant {
    exact,            // kernels/shade_phong.cl: float, 16 pixels per work-item, exact integer powers
    fast_math,        // the same built with -cl-fast-relaxed-math
    power_table,      // the exact kernel with Mesa's shine table for the highlight's power
    power_exp2_log2,  // ... with 2^(q log2 x) by short polynomials
    power_schlick,    // ... with Schlick's rational approximation
    half_gbuffer,     // the exact kernel reading positions and normals stored as half (16 of 28 bytes a pixel)
    per_pixel,        // kernels/shade_per_pixel.cl: one pixel per work-item, library pow (the baseline)
};

// How the shading kernel reads the G-buffer's six position and normal planes.
enum class GBufferPrecision {
    float32,  // as the rasterizer wrote them
    half16,   // packed to half by kernels/pack_half_gbuffer.cl before shading
};

struct KernelVariantRow {
    KernelVariant variant;
    const char* name;           // the CLI's --kernel and the benchmark's "opencl-<name>"
    const char* kernel_file;    // in kernels/
    const char* kernel_name;    // the __kernel in it
    unsigned pixels_per_item;   // PHONGCL_PIXELS_PER_ITEM, or 1 for the one-pixel baseline
    bool specializable;         // the file honours the scene's PHONGCL_* options (kernel_plan.cpp)
    PowerApproximation power;   // how the highlight's s^q is computed
    GBufferPrecision precision;
    const char* build_options;  // added to every program of the variant
    const char* summary;        // for --help
};

// Every variant, one row each, in the order of the enum.
const std::vector<KernelVariantRow>& kernel_variant_table();
const KernelVariantRow& kernel_variant_row(KernelVariant variant);

// Every variant, in the table's order.
const std::vector<KernelVariant>& all_kernel_variants();

std::string kernel_variant_name(KernelVariant variant);
// Throws std::invalid_argument listing the known names (the CLI reports it as a usage error).
KernelVariant kernel_variant_from_name(const std::string& name);
// How the variant raises the highlight's base to the shininess.
PowerApproximation power_approximation_of(KernelVariant variant);

// The --kernel option's lines of --help, one per variant, from the table.
std::string kernel_variant_help();

}  // namespace phongcl
