// Tests, shading: estimating, per pixel, how far float rounding of the unit vectors can move it.
#include "shading_conditioning.h"

#include "kernels/phongcl_shared.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace phongcl::test {

namespace {

using glm::dvec3;

bool usable(const GBuffer& g, std::size_t i) {
    const float n[3] = {g.normal_x[i], g.normal_y[i], g.normal_z[i]};
    const float p[3] = {g.pos_x[i], g.pos_y[i], g.pos_z[i]};
    float largest = 0.0f;
    for (int k = 0; k < 3; ++k) {
        if (!(std::abs(n[k]) <= PHONGCL_NORMAL_MAX) || !(std::abs(p[k]) <= PHONGCL_POSITION_MAX)) return false;
        largest = std::max(largest, std::abs(n[k]));
    }
    return largest >= PHONGCL_NORMAL_MIN;
}

double power(double base, double exponent) { return std::pow(std::max(base, 0.0), exponent); }

}  // namespace

std::vector<std::uint8_t> ill_conditioned_pixels(const GBuffer& gbuffer, const ShadingInputs& inputs,
                                                 double threshold) {
    std::vector<std::uint8_t> flags(gbuffer.pixel_count(), 0);
    const double delta = kDirectionError;
    struct Spot {
        dvec3 direction;
        double cos_cutoff;
    };
    std::vector<Spot> spots;
    for (const Light& light : inputs.lights)
        spots.push_back({glm::normalize(dvec3(light.spot_direction)), std::cos(double(light.spot_cutoff) * M_PI / 180.0)});
    for (std::size_t i = 0; i < gbuffer.pixel_count(); ++i) {
        if (!gbuffer.covered(i) || !usable(gbuffer, i)) continue;  // no light reaches these
        const Material& m = inputs.materials.at(gbuffer.material[i]);
        const dvec3 n = glm::normalize(dvec3(gbuffer.normal_x[i], gbuffer.normal_y[i], gbuffer.normal_z[i]));
        const dvec3 p(gbuffer.pos_x[i], gbuffer.pos_y[i], gbuffer.pos_z[i]);
        const bool at_eye = glm::length(p) <= PHONGCL_AT_EYE;
        const dvec3 v = inputs.light_model.local_viewer && !at_eye ? glm::normalize(-p) : dvec3(0, 0, 1);
        dvec3 change(0.0);
        for (std::size_t index = 0; index < inputs.lights.size(); ++index) {
            const Light& light = inputs.lights[index];
            dvec3 l;
            double attenuation = 1.0;
            if (light.is_directional()) {
                l = glm::normalize(dvec3(light.position));
            } else {
                const dvec3 to_light = dvec3(light.position) - p;
                const double d = glm::length(to_light);
                if (d == 0.0) continue;
                l = to_light / d;
                attenuation = 1.0 / (double(light.constant_attenuation) + double(light.linear_attenuation) * d +
                                     double(light.quadratic_attenuation) * d * d);
            }
            const double n_dot_l = glm::dot(n, l);
            double s, d_s;
            if (inputs.light_model.specular_model == SpecularModel::phong) {
                s = glm::dot(2.0 * n * n_dot_l - l, v);
                d_s = 4.0 * delta;  // N turns R twice, L and V once each
            } else {
                const double h_length = glm::length(l + v);
                s = h_length > 0.0 ? glm::dot(n, (l + v) / h_length) : 0.0;
                d_s = h_length > 0.0 ? delta * (1.0 + 2.0 / h_length) : std::numeric_limits<double>::infinity();
            }
            d_s *= std::sqrt(std::max(0.0, 1.0 - s * s));  // a cosine moves by the turn times the sine
            const double d_n_dot_l = 2.0 * delta;
            double spot = 1.0, d_spot = 0.0;
            if (light.is_spot()) {
                auto spot_of = [&](double c) {
                    return c >= spots[index].cos_cutoff ? power(c, light.spot_exponent) : 0.0;
                };
                const double c = -glm::dot(l, spots[index].direction);
                const double d_c = 2.0 * delta * std::sqrt(std::max(0.0, 1.0 - c * c));
                spot = spot_of(c);
                d_spot = std::max(std::abs(spot_of(c + d_c) - spot), std::abs(spot_of(c - d_c) - spot));
            }
            // Per channel the light adds att*spot*(a + d*max(N.L, 0) + f*sp*max(s, 0)^q). Bound
            // how far that moves as N.L, s and the spot's c move by their errors: first order
            // where the power is smooth, the difference itself near s = 0, and the whole
            // highlight where N.L can cross 0 (f switches).
            const double q = m.shininess;
            double highlight = 0.0, d_highlight = 0.0;
            if (n_dot_l + d_n_dot_l > 0.0 && q == 0.0) {
                highlight = 1.0;  // max(s, 0)^0 is 1 at every s, facing away from the highlight too
            } else if (n_dot_l + d_n_dot_l > 0.0 && s + d_s > 0.0) {
                if (s - d_s > 0.0) {
                    const double slope_base = power(s, q - 1.0);
                    highlight = slope_base * s;
                    d_highlight = q * slope_base * d_s;
                } else {
                    highlight = power(s, q);
                    d_highlight = std::max(power(s + d_s, q) - highlight, highlight - power(s - d_s, q));
                }
            }
            const bool f_switches = n_dot_l - d_n_dot_l <= 0.0 && n_dot_l + d_n_dot_l > 0.0;
            for (int k = 0; k < 3; ++k) {
                const double a = double(light.ambient[k]) * m.ambient[k];
                const double d = double(light.diffuse[k]) * m.diffuse[k];
                const double sp = double(light.specular[k]) * m.specular[k];
                const double value = a + d * std::max(n_dot_l, 0.0) + (n_dot_l > 0.0 ? sp * highlight : 0.0);
                const double d_term = d * d_n_dot_l + sp * d_highlight + (f_switches ? sp * highlight : 0.0);
                change[k] += attenuation * (spot * d_term + d_spot * value);
            }
        }
        flags[i] = std::max({change.r, change.g, change.b}) > threshold;
    }
    return flags;
}

}  // namespace phongcl::test
