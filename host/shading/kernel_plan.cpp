// Stage 4, shading: the specialization options and packed data for one kernel launch.
#include "shading/kernel_plan.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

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

// The scene's lights as the kernel loops over them, and what they ask of the program.
struct LightPlan {
    std::vector<PhongclLight> directional, point, spot;
    std::vector<float> spot_exponents;
    bool any_attenuation = false, any_linear = false, any_light_specular = false;
    // Every light's specular colour, as packed, has r = g = b (white highlights, GL's
    // default): the kernel then sums one channel of highlights instead of three.
    bool all_specular_gray = true;
};

bool gray(const phongcl_float4& c) { return c.s[0] == c.s[1] && c.s[1] == c.s[2]; }

LightPlan plan_lights(const ShadingInputs& inputs, bool specialize) {
    LightPlan plan;
    plan.any_attenuation = plan.any_linear = plan.any_light_specular = !specialize;
    for (const Light& light : inputs.lights) {
        if (light.is_directional()) {
            const double factor = directional_spot_factor(light);
            plan.directional.push_back(pack_light(light, glm::vec3(float(factor)), false));
            plan.any_light_specular |= nonzero(light.specular) && factor != 0.0;
            continue;
        }
        plan.any_light_specular |= nonzero(light.specular);
        plan.any_attenuation |= has_attenuation(light);
        plan.any_linear |= light.linear_attenuation != 0.0f;
        if (light.is_spot() || !specialize) {
            plan.spot.push_back(pack_light(light, glm::vec3(1.0f), true));
            plan.spot_exponents.push_back(plan.spot.back().attenuation.s[3]);
        } else {
            plan.point.push_back(pack_light(light, glm::vec3(1.0f), false));
        }
    }
    for (const std::vector<PhongclLight>* kind : {&plan.directional, &plan.point, &plan.spot})
        for (const PhongclLight& light : *kind) plan.all_specular_gray &= gray(light.specular);
    return plan;
}

// The material table as the kernel reads it, and what it asks of the program.
struct MaterialPlan {
    std::vector<PhongclMaterial> materials;  // never empty
    std::vector<float> shininess;
    std::vector<float> power_tables;
    bool any_material_specular = false;
};

MaterialPlan plan_materials(const ShadingInputs& inputs, bool specialize, PowerApproximation approximation) {
    MaterialPlan plan;
    plan.any_material_specular = !specialize;
    for (const Material& m : inputs.materials) {
        plan.materials.push_back(PhongclMaterial{to_cl(m.ambient), to_cl(m.diffuse), to_cl(m.specular, m.shininess),
                                                 to_cl(m.emission)});
        plan.shininess.push_back(m.shininess);
        plan.any_material_specular |= nonzero(m.specular);
    }
    if (plan.materials.empty()) plan.materials.push_back(PhongclMaterial{});
    if (approximation == PowerApproximation::table)
        for (const PhongclMaterial& m : plan.materials) {
            const std::vector<float> table = power_table(m.specular.s[3]);
            plan.power_tables.insert(plan.power_tables.end(), table.begin(), table.end());
        }
    else
        plan.power_tables = {0.0f, 0.0f};
    return plan;
}

bool nonnegative(const phongcl_float4& c) { return c.s[0] >= 0.0f && c.s[1] >= 0.0f && c.s[2] >= 0.0f; }

// The clamp shortcut (PHONGCL_CLAMP_SHORTCUT, kernels/shade_phong.cl) stops a work-item's light
// sums once all its lit pixels have saturated; it keeps the image bit for bit only where every
// term is ≥ 0 and no sum can reach Inf (0·Inf is NaN, which the clamp makes 0), and it pays
// only where a check point exists (more lights than PHONGCL_CLAMP_CHECK_LIGHTS) and some
// material can reach 1 in all three channels. The bounds are per light and loose (att ≤ 1/kc,
// or the kernel's cap 2^64 when kc = 0; N·L, the spot factor and every highlight power ≤ 1 up
// to rounding, which the factor 1.001 covers), so nearly every scene with many lights passes.
bool clamp_shortcut_applies(const ShadingInputs& inputs, const LightPlan& lights, const MaterialPlan& materials) {
    const std::size_t count = lights.directional.size() + lights.point.size() + lights.spot.size();
    if (count <= PHONGCL_CLAMP_CHECK_LIGHTS) return false;
    const glm::vec3 global = inputs.light_model.ambient;
    if (!(global.r >= 0.0f && global.g >= 0.0f && global.b >= 0.0f)) return false;
    glm::dvec3 ambient(global), diffuse(0.0), specular(0.0);
    for (const std::vector<PhongclLight>* kind : {&lights.directional, &lights.point, &lights.spot})
        for (const PhongclLight& light : *kind) {
            if (!nonnegative(light.ambient) || !nonnegative(light.diffuse) || !nonnegative(light.specular) ||
                !(light.attenuation.s[3] >= 0.0f))
                return false;
            const float kc = light.attenuation.s[0], kl = light.attenuation.s[1], kq = light.attenuation.s[2];
            const bool directional = light.position.s[3] == 0.0f;
            const double weight = directional ? 1.0
                                  : kc > 0.0f && kl >= 0.0f && kq >= 0.0f
                                      ? std::min(1.0 / kc, double(PHONGCL_ATTENUATION_MAX))
                                      : double(PHONGCL_ATTENUATION_MAX);
            for (int c = 0; c < 3; ++c) {
                ambient[c] += weight * light.ambient.s[c];
                diffuse[c] += weight * light.diffuse.s[c];
                specular[c] += weight * light.specular.s[c];
            }
        }
    // Float sums of `count` terms ≥ 0 exceed the exact sum by less than a factor 1 + count·2^-23.
    const double slack = 1.001 * (1.0 + double(count + 1) * 0x1p-23);
    ambient *= slack;
    diffuse *= slack;
    specular *= slack;
    const double finite_limit = double(FLT_MAX) / 4.0;
    for (int c = 0; c < 3; ++c)
        if (!(ambient[c] <= finite_limit && diffuse[c] <= finite_limit && specular[c] <= finite_limit)) return false;
    bool can_saturate = false;
    for (const PhongclMaterial& m : materials.materials) {
        if (!nonnegative(m.ambient) || !nonnegative(m.diffuse) || !nonnegative(m.specular) ||
            !nonnegative(m.emission) || !(m.specular.s[3] >= 0.0f))
            return false;
        bool saturates = true;
        for (int c = 0; c < 3; ++c) {
            const double most = double(m.emission.s[c]) + double(m.ambient.s[c]) * ambient[c] +
                                double(m.diffuse.s[c]) * diffuse[c] + double(m.specular.s[c]) * specular[c];
            saturates &= most * (1.0 + 0x1p-20) >= 1.0;
        }
        can_saturate |= saturates;
    }
    return can_saturate;
}

// The -D options: what the scene uses, where lights and materials live, what is written.
std::string plan_build_options(const ShadingInputs& inputs, const ShadeRequest& request,
                               const ClShaderOptions& options, const KernelVariantRow& row, bool specialize,
                               const LightPlan& lights, const MaterialPlan& materials, const KernelPlan& plan) {
    std::string o = "-cl-std=CL1.2";
    if (options.flush_denormals) o += " -cl-denorms-are-zero";
    if (*row.build_options) o += std::string(" ") + row.build_options;
    if (plan.lights_in_constant) define(o, "PHONGCL_LIGHTS_IN_CONSTANT");
    if (plan.materials_in_constant) define(o, "PHONGCL_MATERIALS_IN_CONSTANT");
    if (request.color) define(o, "PHONGCL_WRITE_COLOR");
    if (request.unclamped) define(o, "PHONGCL_WRITE_UNCLAMPED");
    if (request.rgba8) define(o, "PHONGCL_WRITE_RGBA8");
    if (inputs.light_model.specular_model == SpecularModel::blinn) define(o, "PHONGCL_BLINN");
    if (inputs.light_model.local_viewer) define(o, "PHONGCL_LOCAL_VIEWER");
    if (inputs.depth_cue || !specialize) define(o, "PHONGCL_DEPTH_CUE");
    if (row.specializable) {
        // Unspecialized, both loops exist whatever the scene holds: one program per model,
        // viewer and request.
        if (!lights.directional.empty() || !specialize) define(o, "PHONGCL_DIRECTIONAL");
        if (!lights.point.empty()) define(o, "PHONGCL_POINT");
        if (!lights.spot.empty() || !specialize) define(o, "PHONGCL_SPOT");
        const bool positional = !lights.point.empty() || !lights.spot.empty() || !specialize;
        if (lights.any_attenuation && positional) define(o, "PHONGCL_ATTENUATION");
        if (lights.any_linear && positional) define(o, "PHONGCL_LINEAR_ATTENUATION");
        if (!lights.spot.empty() || !specialize) {
            define_power(o, lights.spot_exponents, "PHONGCL_SPOT_EXPONENT", "PHONGCL_SPOT_EXPONENT_BITS", specialize,
                         8, true);
            if (!specialize || largest(lights.spot_exponents) > kDirectPowerMaxExponent) define(o, "PHONGCL_SPOT_T");
        }
        const bool specular = lights.any_light_specular && materials.any_material_specular;
        if (specular && row.power != PowerApproximation::exact) {
            define(o, "PHONGCL_SPECULAR");
            define(o, row.power == PowerApproximation::table       ? "PHONGCL_POWER_TABLE"
                      : row.power == PowerApproximation::exp2_log2 ? "PHONGCL_POWER_EXP2_LOG2"
                                                                   : "PHONGCL_POWER_SCHLICK");
        } else if (specular) {
            define(o, "PHONGCL_SPECULAR");
            define_power(o, materials.shininess, "PHONGCL_SHININESS", "PHONGCL_SHININESS_BITS", specialize, 10,
                         false);
            if (!specialize || largest(materials.shininess) > kDirectPowerMaxExponent)
                define(o, "PHONGCL_SPECULAR_T");
        }
        if (specular && specialize && lights.all_specular_gray) define(o, "PHONGCL_GRAY_SPECULAR");
        // The unclamped output is the whole sum, which the shortcut would cut short; the
        // unspecialized program stays one program whatever the lights.
        if (options.clamp_shortcut && specialize && !request.unclamped &&
            clamp_shortcut_applies(inputs, lights, materials))
            define(o, "PHONGCL_CLAMP_SHORTCUT");
    }
    if (plan.half_gbuffer) define(o, "PHONGCL_HALF_GBUFFER");
    if (!options.extra_build_options.empty()) o += " " + options.extra_build_options;
    return o;
}

phongcl_float4 to_cl4(const glm::dvec4& v) {
    return phongcl_float4{{float(v.x), float(v.y), float(v.z), float(v.w)}};
}

}  // namespace

double directional_spot_factor(const Light& light) {
    if (!light.is_spot()) return 1.0;
    const glm::dvec3 l = glm::normalize(glm::dvec3(light.position));
    const glm::dvec3 s = glm::normalize(glm::dvec3(light.spot_direction));
    const double c = -glm::dot(l, s);
    const double cos_cutoff = std::cos(double(light.spot_cutoff) * M_PI / 180.0);
    return c >= cos_cutoff ? std::pow(std::max(c, 0.0), double(light.spot_exponent)) : 0.0;
}

glm::dvec3 folded_ambient(const ShadingInputs& inputs, bool folds_point_lights) {
    glm::dvec3 folded(inputs.light_model.ambient);
    for (const Light& light : inputs.lights)
        if (light.is_directional()) folded += directional_spot_factor(light) * glm::dvec3(light.ambient);
    if (folds_point_lights)
        for (const Light& light : inputs.lights)
            if (!light.is_directional() && !light.is_spot()) folded += glm::dvec3(light.ambient);
    return folded;
}

glm::dvec4 depth_cue_as_affine(const std::optional<DepthCue>& cue, double near, double far) {
    if (!cue) return {1.0, 0.0, 1.0, 1.0};
    // s0 = sb + (z0 − zb)·k with k = (sf − sb)/(zf − zb) and z0 = (far + pos_z)/(far − near):
    // a + b·pos_z, one fma in the kernel.
    const double k = (double(cue->sf) - cue->sb) / (double(cue->zf) - cue->zb);
    const double a = cue->sb + (far / (far - near) - cue->zb) * k;
    const double b = k / (far - near);
    return {a, b, std::min(cue->sb, cue->sf), std::max(cue->sb, cue->sf)};
}

GBufferPlanes gbuffer_planes_for(const ShadingInputs& inputs, const ClShaderOptions& options) {
    const KernelVariantRow& row = kernel_variant_row(options.variant);
    if (!options.specialize || !row.specializable || row.precision != GBufferPrecision::float32)
        return GBufferPlanes::all();
    GBufferPlanes planes;
    const bool positional_light = std::any_of(inputs.lights.begin(), inputs.lights.end(),
                                              [](const Light& light) { return !light.is_directional(); });
    planes.positions = positional_light || inputs.light_model.local_viewer || inputs.depth_cue.has_value() ||
                       options.culling == LightCulling::always;
    planes.material = inputs.materials.size() > 1;
    return planes;
}

std::string gbuffer_plane_build_options(const GBufferPlanes& held) {
    std::string o;
    if (!held.positions) define(o, "PHONGCL_NO_POSITIONS");
    if (!held.material) define(o, "PHONGCL_COVERAGE_MASK");
    return o;
}

KernelPlan plan_shading_kernel(const ShadingInputs& inputs, const ShadeRequest& request,
                               const ClShaderOptions& options, std::size_t max_constant_bytes) {
    const KernelVariantRow& row = kernel_variant_row(options.variant);
    KernelPlan plan;
    plan.half_gbuffer = row.precision == GBufferPrecision::half16;
    plan.file = row.kernel_file;
    plan.kernel_name = row.kernel_name;
    plan.pixels_per_item = row.pixels_per_item;
    plan.planes = gbuffer_planes_for(inputs, options);
    const bool specialize = options.specialize && row.specializable;

    const LightPlan lights = plan_lights(inputs, specialize);
    plan.directional_count = cl_uint(lights.directional.size());
    plan.point_count = cl_uint(lights.point.size());
    plan.spot_count = cl_uint(lights.spot.size());
    plan.lights = lights.directional;
    plan.lights.insert(plan.lights.end(), lights.point.begin(), lights.point.end());
    plan.lights.insert(plan.lights.end(), lights.spot.begin(), lights.spot.end());
    if (plan.lights.empty()) plan.lights.push_back(PhongclLight{});

    MaterialPlan materials = plan_materials(inputs, specialize, row.power);
    plan.materials = materials.materials;
    plan.power_tables = std::move(materials.power_tables);

    plan.lights_in_constant = plan.lights.size() * sizeof(PhongclLight) <= max_constant_bytes / 2;
    plan.materials_in_constant = plan.materials.size() * sizeof(PhongclMaterial) <= max_constant_bytes / 2;

    // The float16 kernel skips the ambient sum of point lights when it skips attenuation, so
    // their att·spot is 1 and their ambient is folded; every other light's ambient the
    // kernels sum per pixel.
    const bool folds_point_lights = row.specializable && !lights.any_attenuation;
    plan.point_ambient_in_loop = !folds_point_lights;
    plan.specializable = row.specializable;
    PhongclShadingParameters& p = plan.parameters;
    p.global_ambient = to_cl(inputs.light_model.ambient);
    p.folded_ambient = to_cl(glm::vec3(folded_ambient(inputs, folds_point_lights)));
    p.background = to_cl(inputs.background);
    p.depth_cue = to_cl4(depth_cue_as_affine(inputs.depth_cue, inputs.near, inputs.far));
    if (inputs.depth_cue) p.depth_cue_color = to_cl(inputs.depth_cue->color);
    p.distances = phongcl_float4{{inputs.far, 0.0f, 0.0f, 0.0f}};
    p.light_counts = phongcl_uint4{{plan.directional_count, plan.point_count, plan.spot_count, 0u}};
    p.sizes = phongcl_uint4{{0u, cl_uint(plan.materials.size()), 0u, 0u}};

    plan.build_options = plan_build_options(inputs, request, options, row, specialize, lights, materials, plan);
    return plan;
}

}  // namespace phongcl
