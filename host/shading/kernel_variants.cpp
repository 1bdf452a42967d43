// Stage 4, shading: the kernel variants' table.
#include "shading/kernel_variants.h"

#include "kernels/phongcl_shared.h"

#include <algorithm>
#include <stdexcept>

namespace phongcl {

const std::vector<KernelVariantRow>& kernel_variant_table() {
    using P = PowerApproximation;
    using G = GBufferPrecision;
    constexpr unsigned lanes = PHONGCL_PIXELS_PER_ITEM;
    static const std::vector<KernelVariantRow> table = {
        {KernelVariant::exact, "exact", "shade_phong.cl", "shade_phong", lanes, true, P::exact, G::float32, "",
         "float, 16 pixels a work-item, exact powers (the default)"},
        {KernelVariant::fast_math, "fast-math", "shade_phong.cl", "shade_phong", lanes, true, P::exact, G::float32,
         "-cl-fast-relaxed-math", "the exact kernel under -cl-fast-relaxed-math"},
        {KernelVariant::power_table, "power-table", "shade_phong.cl", "shade_phong", lanes, true, P::table,
         G::float32, "", "the highlight's power from Mesa's 256-entry shine table"},
        {KernelVariant::power_exp2_log2, "power-exp2-log2", "shade_phong.cl", "shade_phong", lanes, true,
         P::exp2_log2, G::float32, "", "the highlight's power as 2^(q log2 x) by short polynomials"},
        {KernelVariant::power_schlick, "power-schlick", "shade_phong.cl", "shade_phong", lanes, true, P::schlick,
         G::float32, "", "the highlight's power by Schlick's x / (q - q x + x)"},
        {KernelVariant::half_gbuffer, "half-gbuffer", "shade_phong.cl", "shade_phong", lanes, true, P::exact,
         G::half16, "", "positions and normals read as half (eye-space coordinates below 65504)"},
        {KernelVariant::per_pixel, "per-pixel", "shade_per_pixel.cl", "shade_per_pixel", 1, false, P::exact,
         G::float32, "", "one pixel a work-item, library pow: the plain baseline"},
    };
    return table;
}

const KernelVariantRow& kernel_variant_row(KernelVariant variant) {
    for (const KernelVariantRow& row : kernel_variant_table())
        if (row.variant == variant) return row;
    throw std::logic_error("kernel_variant_row: a KernelVariant without a row in kernel_variant_table()");
}

const std::vector<KernelVariant>& all_kernel_variants() {
    static const std::vector<KernelVariant> variants = [] {
        std::vector<KernelVariant> out;
        for (const KernelVariantRow& row : kernel_variant_table()) out.push_back(row.variant);
        return out;
    }();
    return variants;
}

std::string kernel_variant_name(KernelVariant variant) { return kernel_variant_row(variant).name; }

KernelVariant kernel_variant_from_name(const std::string& name) {
    std::string known;
    for (const KernelVariantRow& row : kernel_variant_table()) {
        if (name == row.name) return row.variant;
        known += (known.empty() ? "" : ", ") + std::string(row.name);
    }
    throw std::invalid_argument("unknown kernel variant '" + name + "' (known: " + known + ")");
}

PowerApproximation power_approximation_of(KernelVariant variant) { return kernel_variant_row(variant).power; }

std::string kernel_variant_help() {
    std::string text;
    for (const KernelVariantRow& row : kernel_variant_table()) {
        std::string name = row.name;
        name.resize(std::max<std::size_t>(name.size() + 1, 18), ' ');
        text += "                      " + name + row.summary + "\n";
    }
    return text;
}

}  // namespace phongcl
