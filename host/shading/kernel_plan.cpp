// Stage 4, shading: the specialization options and packed data for one kernel launch.
#include "shading/kernel_plan.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace phongcl {

namespace {

// Up to this exponent x^q is computed directly; above it, on t = 1 − x (see
// kernels/shade_phong.cl): q·2^-24 of rounding error in x^q would break the 2^-16 tolerance.
constexpr float kDirectPowerMaxExponent = 32.0f;

float largest(const std::vector<float>& values) {
    return values.empty() ? 0.0f : *std::max_element(values.begin(), values.end());
}

// The kernel's repeated squaring covers integer exponents below 2^10 (kMaxShininess is 1000);
// anything else takes the pow path.
bool squarable(float x) { return x >= 0.0f && std::floor(x) == x && x < 1024.0f; }

unsigned bits_for(unsigned value) {
    unsigned bits = 0;
    while (value >> bits) ++bits;
    return bits;
}

// The bit count of a per-lane or per-light exponent loop, rounded up to 4, 8 or 10 bits:
// one or two idle steps cost little, and a handful of programs serve every scene.
unsigned bucketed_bits(unsigned largest_exponent) {
    const unsigned bits = bits_for(largest_exponent);
    return bits <= 4 ? 4 : bits <= 8 ? 8 : 10;
}

phongcl_float4 to_cl(const glm::vec3& v, float w = 0.0f) { return phongcl_float4{{v.x, v.y, v.z, w}}; }

PhongclLight pack_light(const Light& light, glm::vec3 color_scale, bool as_spot) {
    PhongclLight out{};
    out.ambient = to_cl(light.ambient * color_scale);
    out.diffuse = to_cl(light.diffuse * color_scale);
    out.specular = to_cl(light.specular * color_scale);
    const glm::dvec3 s = glm::dvec3(light.spot_direction);
    const double s_length = glm::length(s);
    const glm::vec3 spot_direction = s_length > 0.0 ? glm::vec3(s / s_length) : glm::vec3(0.0f);
    const bool spot = light.is_spot();
    const float cos_cutoff = spot ? float(std::cos(double(light.spot_cutoff) * M_PI / 180.0)) : -2.0f;
    out.spot = to_cl(spot_direction, cos_cutoff);
    // A light in the spot loop with cutoff 180 must have spot = 1 everywhere: exponent 0 and
    // a cutoff cosine below any -L·S.
    const float exponent = spot && as_spot ? light.spot_exponent : 0.0f;
    out.attenuation = phongcl_float4{{light.constant_attenuation, light.linear_attenuation,
                                      light.quadratic_attenuation, exponent}};
    if (light.is_directional()) {
        const glm::dvec3 l = glm::normalize(glm::dvec3(light.position));
        out.position = to_cl(glm::vec3(l), 0.0f);
        out.attenuation = phongcl_float4{{1.0f, 0.0f, 0.0f, 0.0f}};
    } else {
        out.position = to_cl(glm::vec3(light.position), 1.0f);
    }
    return out;
}

// A directional light's spot factor is the same at every pixel, so the host applies it to
// the light's colours once.
double directional_spot_factor(const Light& light) {
    if (!light.is_spot()) return 1.0;
    const glm::dvec3 l = glm::normalize(glm::dvec3(light.position));
    const glm::dvec3 s = glm::normalize(glm::dvec3(light.spot_direction));
    const double c = -glm::dot(l, s);
    const double cos_cutoff = std::cos(double(light.spot_cutoff) * M_PI / 180.0);
    return c >= cos_cutoff ? std::pow(std::max(c, 0.0), double(light.spot_exponent)) : 0.0;
}

bool has_attenuation(const Light& light) {
    return light.constant_attenuation != 1.0f || light.linear_attenuation != 0.0f ||
           light.quadratic_attenuation != 0.0f;
}

bool nonzero(const glm::vec3& c) { return c.r != 0.0f || c.g != 0.0f || c.b != 0.0f; }

void define(std::string& options, const std::string& name) { options += " -D" + name; }

void define(std::string& options, const std::string& name, unsigned value) {
    options += " -D" + name + "=" + std::to_string(value);
}

// -D options for a set of integer-or-not exponents: one constant, a bit count, or pow.
// A shared exponent becomes a compile-time constant: any one for shininess (a scene's
// materials keep theirs), only 0 for spot exponents (then no power at all; other values
// would build a program per exponent as lights are edited).
void define_power(std::string& options, const std::vector<float>& exponents, const std::string& constant_name,
                  const std::string& bits_name, bool specialize, unsigned generic_bits, bool only_zero_constant) {
    const bool integers = std::all_of(exponents.begin(), exponents.end(), squarable);
    if (!integers) return;  // pow
    const float top = largest(exponents);
    const bool all_equal = std::all_of(exponents.begin(), exponents.end(), [&](float e) { return e == top; });
    if (specialize && all_equal && (!only_zero_constant || top == 0.0f))
        define(options, constant_name, unsigned(top));
    else
        define(options, bits_name, specialize ? bucketed_bits(unsigned(top)) : std::max(bits_for(unsigned(top)), generic_bits));
}

}  // namespace

const std::vector<KernelVariant>& all_kernel_variants() {
    static const std::vector<KernelVariant> variants = {
        KernelVariant::exact,           KernelVariant::fast_math,     KernelVariant::power_table,
        KernelVariant::power_exp2_log2, KernelVariant::power_schlick, KernelVariant::half_gbuffer,
        KernelVariant::per_pixel};
    return variants;
}

std::string kernel_variant_name(KernelVariant variant) {
    switch (variant) {
        case KernelVariant::exact: return "exact";
        case KernelVariant::fast_math: return "fast-math";
        case KernelVariant::power_table: return "power-table";
        case KernelVariant::power_exp2_log2: return "power-exp2-log2";
        case KernelVariant::power_schlick: return "power-schlick";
        case KernelVariant::half_gbuffer: return "half-gbuffer";
        case KernelVariant::per_pixel: return "per-pixel";
    }
    return "unknown";
}

KernelVariant kernel_variant_from_name(const std::string& name) {
    std::string known;
    for (KernelVariant v : all_kernel_variants()) {
        if (kernel_variant_name(v) == name) return v;
        known += (known.empty() ? "" : ", ") + kernel_variant_name(v);
    }
    throw std::invalid_argument("unknown kernel variant '" + name + "' (known: " + known + ")");
}

PowerApproximation power_approximation_of(KernelVariant variant) {
    switch (variant) {
        case KernelVariant::power_table: return PowerApproximation::table;
        case KernelVariant::power_exp2_log2: return PowerApproximation::exp2_log2;
        case KernelVariant::power_schlick: return PowerApproximation::schlick;
        default: return PowerApproximation::exact;
    }
}

KernelPlan plan_shading_kernel(const ShadingInputs& inputs, const ShadeRequest& request,
                               const ClShaderOptions& options, std::size_t max_constant_bytes) {
    KernelPlan plan;
    const bool vector16 = options.variant != KernelVariant::per_pixel;
    const PowerApproximation approximation = power_approximation_of(options.variant);
    plan.half_gbuffer = options.variant == KernelVariant::half_gbuffer;
    plan.file = vector16 ? "shade_phong.cl" : "shade_per_pixel.cl";
    plan.kernel_name = vector16 ? "shade_phong" : "shade_per_pixel";
    plan.pixels_per_item = vector16 ? 16 : 1;
    const bool specialize = options.specialize && vector16;

    std::vector<PhongclLight> directional, point, spot;
    std::vector<float> spot_exponents;
    bool any_attenuation = !specialize, any_linear = !specialize, any_light_specular = !specialize;
    glm::dvec3 folded(inputs.light_model.ambient);
    for (const Light& light : inputs.lights) {
        if (light.is_directional()) {
            const double factor = directional_spot_factor(light);
            directional.push_back(pack_light(light, glm::vec3(float(factor)), false));
            folded += factor * glm::dvec3(light.ambient);
            any_light_specular |= nonzero(light.specular) && factor != 0.0;
            continue;
        }
        any_light_specular |= nonzero(light.specular);
        any_attenuation |= has_attenuation(light);
        any_linear |= light.linear_attenuation != 0.0f;
        if (light.is_spot() || !specialize) {
            spot.push_back(pack_light(light, glm::vec3(1.0f), true));
            spot_exponents.push_back(spot.back().attenuation.s[3]);
        } else {
            point.push_back(pack_light(light, glm::vec3(1.0f), false));
        }
    }
    // The float16 kernel skips the ambient sum of point lights when it skips attenuation, so
    // their att·spot is 1 and their ambient is folded here; every other light's ambient the
    // kernels sum per pixel.
    if (vector16 && !any_attenuation)
        for (const Light& light : inputs.lights)
            if (!light.is_directional() && !light.is_spot()) folded += glm::dvec3(light.ambient);
    plan.directional_count = cl_uint(directional.size());
    plan.point_count = cl_uint(point.size());
    plan.spot_count = cl_uint(spot.size());
    plan.lights = directional;
    plan.lights.insert(plan.lights.end(), point.begin(), point.end());
    plan.lights.insert(plan.lights.end(), spot.begin(), spot.end());
    if (plan.lights.empty()) plan.lights.push_back(PhongclLight{});

    std::vector<float> shininess;
    bool any_material_specular = !specialize;
    for (const Material& m : inputs.materials) {
        plan.materials.push_back(PhongclMaterial{to_cl(m.ambient), to_cl(m.diffuse), to_cl(m.specular, m.shininess),
                                                 to_cl(m.emission)});
        shininess.push_back(m.shininess);
        any_material_specular |= nonzero(m.specular);
    }
    if (plan.materials.empty()) plan.materials.push_back(PhongclMaterial{});
    if (approximation == PowerApproximation::table)
        for (const PhongclMaterial& m : plan.materials) {
            const std::vector<float> table = power_table(m.specular.s[3]);
            plan.power_tables.insert(plan.power_tables.end(), table.begin(), table.end());
        }
    else
        plan.power_tables = {0.0f, 0.0f};

    plan.lights_in_constant = plan.lights.size() * sizeof(PhongclLight) <= max_constant_bytes / 2;
    plan.materials_in_constant = plan.materials.size() * sizeof(PhongclMaterial) <= max_constant_bytes / 2;

    plan.global_ambient = glm::vec4(inputs.light_model.ambient, 0.0f);
    plan.folded_ambient = glm::vec4(glm::vec3(folded), 0.0f);
    plan.background = glm::vec4(inputs.background, 0.0f);
    plan.far_distance = inputs.far;
    if (const auto& cue = inputs.depth_cue) {
        // s0 = sb + (z0 − zb)·k with k = (sf − sb)/(zf − zb) and z0 = (far + pos_z)/(far − near),
        // rewritten as a + b·pos_z so the kernel spends one fma on it.
        const double far = inputs.far, near = inputs.near;
        const double k = (double(cue->sf) - cue->sb) / (double(cue->zf) - cue->zb);
        const double a = cue->sb + (far / (far - near) - cue->zb) * k;
        const double b = k / (far - near);
        plan.depth_cue = glm::vec4(float(a), float(b), std::min(cue->sb, cue->sf), std::max(cue->sb, cue->sf));
        plan.depth_cue_color = glm::vec4(cue->color, 0.0f);
    }

    std::string& o = plan.build_options;
    o = "-cl-std=CL1.2";
    if (options.flush_denormals) o += " -cl-denorms-are-zero";
    if (options.variant == KernelVariant::fast_math) o += " -cl-fast-relaxed-math";
    if (plan.lights_in_constant) define(o, "PHONGCL_LIGHTS_IN_CONSTANT");
    if (plan.materials_in_constant) define(o, "PHONGCL_MATERIALS_IN_CONSTANT");
    if (request.color) define(o, "PHONGCL_WRITE_COLOR");
    if (request.unclamped) define(o, "PHONGCL_WRITE_UNCLAMPED");
    if (request.rgba8) define(o, "PHONGCL_WRITE_RGBA8");
    if (inputs.light_model.specular_model == SpecularModel::blinn) define(o, "PHONGCL_BLINN");
    if (inputs.light_model.local_viewer) define(o, "PHONGCL_LOCAL_VIEWER");
    if (inputs.depth_cue || !specialize) define(o, "PHONGCL_DEPTH_CUE");
    if (vector16) {
        // Unspecialized, both loops exist whatever the scene holds: one program per model,
        // viewer and request.
        if (!directional.empty() || !specialize) define(o, "PHONGCL_DIRECTIONAL");
        if (!point.empty()) define(o, "PHONGCL_POINT");
        if (!spot.empty() || !specialize) define(o, "PHONGCL_SPOT");
        const bool positional = !point.empty() || !spot.empty() || !specialize;
        if (any_attenuation && positional) define(o, "PHONGCL_ATTENUATION");
        if (any_linear && positional) define(o, "PHONGCL_LINEAR_ATTENUATION");
        if (!spot.empty() || !specialize) {
            define_power(o, spot_exponents, "PHONGCL_SPOT_EXPONENT", "PHONGCL_SPOT_EXPONENT_BITS", specialize, 8, true);
            if (!specialize || largest(spot_exponents) > kDirectPowerMaxExponent) define(o, "PHONGCL_SPOT_T");
        }
        if (any_light_specular && any_material_specular && approximation != PowerApproximation::exact) {
            define(o, "PHONGCL_SPECULAR");
            define(o, approximation == PowerApproximation::table       ? "PHONGCL_POWER_TABLE"
                      : approximation == PowerApproximation::exp2_log2 ? "PHONGCL_POWER_EXP2_LOG2"
                                                                       : "PHONGCL_POWER_SCHLICK");
        } else if (any_light_specular && any_material_specular) {
            define(o, "PHONGCL_SPECULAR");
            define_power(o, shininess, "PHONGCL_SHININESS", "PHONGCL_SHININESS_BITS", specialize, 10, false);
            if (!specialize || largest(shininess) > kDirectPowerMaxExponent) define(o, "PHONGCL_SPECULAR_T");
        }
    }
    if (plan.half_gbuffer) define(o, "PHONGCL_HALF_GBUFFER");

    if (!options.extra_build_options.empty()) o += " " + options.extra_build_options;
    return plan;
}

}  // namespace phongcl
