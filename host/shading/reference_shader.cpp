// Stage 4, shading: the scalar reference, the equation evaluated in double precision.
#include "shading/reference_shader.h"

#include <algorithm>
#include <cmath>

namespace phongcl {

namespace {

using glm::dvec3;

bool normal_usable(const glm::vec3& n) {
    const float largest = std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)});
    return std::abs(n.x) <= PHONGCL_NORMAL_MAX && std::abs(n.y) <= PHONGCL_NORMAL_MAX &&
           std::abs(n.z) <= PHONGCL_NORMAL_MAX && largest >= PHONGCL_NORMAL_MIN;
}

bool position_usable(const glm::vec3& p) {
    return std::abs(p.x) <= PHONGCL_POSITION_MAX && std::abs(p.y) <= PHONGCL_POSITION_MAX &&
           std::abs(p.z) <= PHONGCL_POSITION_MAX;
}

bool at_eye(const glm::vec3& p) {
    return std::abs(p.x) <= PHONGCL_AT_EYE && std::abs(p.y) <= PHONGCL_AT_EYE && std::abs(p.z) <= PHONGCL_AT_EYE;
}

// glm::normalize of a zero vector is NaN; a light exactly at the surface point has no
// direction, and gives no diffuse or specular light.
dvec3 normalize_or_zero(const dvec3& x) {
    const double length = glm::length(x);
    return length > 0.0 ? x / length : dvec3(0.0);
}

double clamp01(double x) { return std::min(std::max(x, 0.0), 1.0); }

}  // namespace

ReferencePixel shade_reference_pixel(const GBuffer& gbuffer, std::size_t i, const ShadingInputs& inputs) {
    ReferencePixel out;
    if (!gbuffer.covered(i)) {
        out.unclamped = out.color = dvec3(inputs.background);
        return out;
    }
    const Material& material = inputs.materials.at(gbuffer.material_at(i));
    const dvec3 e(material.emission), k_a(material.ambient), k_d(material.diffuse), k_s(material.specular);
    const double q = material.shininess;
    const glm::vec3 normal_raw(gbuffer.normal_x[i], gbuffer.normal_y[i], gbuffer.normal_z[i]);
    // The reference reads every plane it is given; without positions (a G-buffer planned for
    // a scene that needs none) the rasterizer zeroed the normal of any pixel whose position
    // would be unusable, so an origin stands in for the rest.
    const glm::vec3 pos_raw = gbuffer.planes.positions ? glm::vec3(gbuffer.pos_x[i], gbuffer.pos_y[i], gbuffer.pos_z[i])
                                                       : glm::vec3(0.0f);
    const bool usable = normal_usable(normal_raw) && position_usable(pos_raw);

    // I = e + A·ka + Σ_m att_m·spot_m·[Ia·ka + Id·kd·max(N·L,0) + f·Is·ks·max(R·V,0)^q]
    dvec3 intensity = e + dvec3(inputs.light_model.ambient) * k_a;
    if (usable) {
        const dvec3 n = glm::normalize(dvec3(normal_raw));
        const dvec3 p(pos_raw);
        const dvec3 v = inputs.light_model.local_viewer && !at_eye(pos_raw) ? glm::normalize(-p) : dvec3(0, 0, 1);
        for (const Light& light : inputs.lights) {
            dvec3 l;
            double attenuation = 1.0;
            if (light.is_directional()) {
                l = glm::normalize(dvec3(light.position));
            } else {
                const dvec3 to_light = dvec3(light.position) - p;
                const double d = glm::length(to_light);
                l = normalize_or_zero(to_light);
                attenuation = std::min(1.0 / (double(light.constant_attenuation) + double(light.linear_attenuation) * d +
                                              double(light.quadratic_attenuation) * d * d),
                                       double(PHONGCL_ATTENUATION_MAX));
            }
            double spot = 1.0;
            if (light.is_spot()) {
                const double minus_l_dot_s = -glm::dot(l, glm::normalize(dvec3(light.spot_direction)));
                const double cos_cutoff = std::cos(double(light.spot_cutoff) * M_PI / 180.0);
                spot = minus_l_dot_s >= cos_cutoff ? std::pow(std::max(minus_l_dot_s, 0.0), double(light.spot_exponent))
                                                   : 0.0;
            }
            const double n_dot_l = glm::dot(n, l);
            const double diffuse = std::max(n_dot_l, 0.0);
            double specular = 0.0;  // f = 0 where N·L <= 0
            if (n_dot_l > 0.0) {
                double s;
                if (inputs.light_model.specular_model == SpecularModel::phong) {
                    const dvec3 r = 2.0 * n * n_dot_l - l;
                    s = std::max(glm::dot(r, v), 0.0);
                } else {
                    const dvec3 h = normalize_or_zero(l + v);
                    s = std::max(glm::dot(n, h), 0.0);
                }
                specular = std::pow(s, q);
            }
            intensity += attenuation * spot *
                         (dvec3(light.ambient) * k_a + dvec3(light.diffuse) * k_d * diffuse +
                          dvec3(light.specular) * k_s * specular);
        }
    }
    out.unclamped = intensity;
    dvec3 color(clamp01(intensity.r), clamp01(intensity.g), clamp01(intensity.b));

    if (const auto& cue = inputs.depth_cue) {
        const double d = usable ? -double(pos_raw.z) : double(inputs.far);  // eye depth
        const double z0 = (double(inputs.far) - d) / (double(inputs.far) - double(inputs.near));
        const double sf = cue->sf, sb = cue->sb, zf = cue->zf, zb = cue->zb;
        const double s0 = std::clamp(sb + (z0 - zb) * (sf - sb) / (zf - zb), std::min(sb, sf), std::max(sb, sf));
        color = s0 * color + (1.0 - s0) * dvec3(cue->color);
    }
    out.color = color;
    return out;
}

void ReferenceShader::shade(const GBuffer& gbuffer, const ShadingInputs& inputs, const ShadeRequest& request,
                            ShadedImage& out) {
    out.allocate(gbuffer.width, gbuffer.height, request);
    for (std::size_t i = 0; i < gbuffer.pixel_count(); ++i) {
        const ReferencePixel pixel = shade_reference_pixel(gbuffer, i, inputs);
        const glm::vec3 color(pixel.color);
        if (request.color) {
            out.red[i] = color.r;
            out.green[i] = color.g;
            out.blue[i] = color.b;
        }
        if (request.unclamped) {
            out.unclamped_red[i] = float(pixel.unclamped.r);
            out.unclamped_green[i] = float(pixel.unclamped.g);
            out.unclamped_blue[i] = float(pixel.unclamped.b);
        }
        if (request.rgba8) out.rgba8[i] = pack_rgba8(color.r, color.g, color.b);
    }
}

}  // namespace phongcl
