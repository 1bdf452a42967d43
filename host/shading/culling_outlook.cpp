// Stage 4, shading: the look ahead before binning; see culling_outlook.h.
#include "shading/culling_outlook.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace phongcl {

namespace {

// The contributions at a sample are halved before they are counted against the budget: the
// tile's bounds are computed from what the kernel reads (normals as it normalizes them, half
// planes in the half variant, float rounding), which may put a light's true term a little
// below the double one here. Halving leaves room for all of it and only makes the look ahead
// slower to give up.
constexpr double kMargin = 0.5;

bool usable(float v, float limit) { return std::fabs(v) <= limit; }

// The usable-pixel rule of kernels/phongcl_shared.h: the pixels the kernel lights.
bool lit(const GBuffer& g, std::size_t i, std::size_t material_count) {
    if (!g.covered(i) || g.material_at(i) >= material_count) return false;
    const float nx = g.normal_x[i], ny = g.normal_y[i], nz = g.normal_z[i];
    if (!usable(nx, PHONGCL_NORMAL_MAX) || !usable(ny, PHONGCL_NORMAL_MAX) || !usable(nz, PHONGCL_NORMAL_MAX))
        return false;
    if (std::max({std::fabs(nx), std::fabs(ny), std::fabs(nz)}) < PHONGCL_NORMAL_MIN) return false;
    return usable(g.pos_x[i], PHONGCL_POSITION_MAX) && usable(g.pos_y[i], PHONGCL_POSITION_MAX) &&
           usable(g.pos_z[i], PHONGCL_POSITION_MAX);
}

glm::dvec3 rgb(const phongcl_float4& v) { return {v.s[0], v.s[1], v.s[2]}; }

}  // namespace

glm::dvec3 least_light_term(const PhongclLight& light, LightLoop kind, const glm::dvec3& p, const glm::dvec3& n,
                            const PhongclMaterial& m, const CullingModel& model) {
    const glm::dvec3 unit_n = glm::normalize(n);
    const glm::dvec3 kd = rgb(m.diffuse), id = rgb(light.diffuse);
    if (kind == LightLoop::directional) {
        // The host folded its ambient into a constant and any spot factor into its colours.
        const double n_dot_l = glm::dot(unit_n, rgb(light.position));
        return kd * id * std::max(0.0, n_dot_l);
    }
    const glm::dvec3 to_light = rgb(light.position) - p;
    const double d = glm::length(to_light);
    const double denominator = light.attenuation.s[0] + light.attenuation.s[1] * d + light.attenuation.s[2] * d * d;
    double w = std::min(1.0 / denominator, double(PHONGCL_ATTENUATION_MAX));
    const glm::dvec3 l = d > 0.0 ? to_light / d : glm::dvec3(0.0);
    if (kind == LightLoop::spot) {
        const double s = -glm::dot(l, rgb(light.spot));
        w *= s >= double(light.spot.s[3]) ? std::pow(std::max(0.0, s), double(light.attenuation.s[3])) : 0.0;
    }
    const bool ambient = kind == LightLoop::spot || model.point_ambient_in_loop;
    const glm::dvec3 ambient_term = ambient ? rgb(m.ambient) * rgb(light.ambient) : glm::dvec3(0.0);
    return w * (ambient_term + kd * id * std::max(0.0, glm::dot(unit_n, l)));
}

std::size_t most_droppable(const std::vector<double>& terms, double budget) {
    std::size_t zeros = 0;
    for (double t : terms) zeros += t == 0.0;
    if (!(budget > 0.0)) return zeros;
    // Bucket b holds the terms in [2^(top − b), 2^(top − b + 1)); the last one everything smaller.
    constexpr int kBuckets = 64;
    const int top = std::ilogb(budget);
    std::array<double, kBuckets> sums{};
    std::array<std::size_t, kBuckets> counts{};
    for (double t : terms) {
        if (!(t > 0.0) || t > budget) continue;
        const int b = std::min(kBuckets - 1, top - std::ilogb(t));
        sums[std::size_t(b)] += t;
        ++counts[std::size_t(b)];
    }
    // Whole buckets from the smallest up; in the first that does not fit, each term is at least
    // the bucket's lower edge, which caps how many more fit. No larger term fits after it.
    std::size_t dropped = zeros;
    double left = budget;
    for (int b = kBuckets - 1; b >= 0; --b) {
        const std::size_t n = counts[std::size_t(b)];
        if (n == 0) continue;
        if (sums[std::size_t(b)] <= left) {
            left -= sums[std::size_t(b)];
            dropped += n;
            continue;
        }
        const double edge = b == kBuckets - 1 ? 0.0 : std::ldexp(1.0, top - b);
        dropped += edge > 0.0 ? std::min(n, std::size_t(left / edge)) : n;
        break;
    }
    return dropped;
}

namespace {

double kept_fraction(std::uint64_t kept, std::size_t samples, std::size_t light_count) {
    return samples > 0 ? double(kept) / (double(samples) * double(light_count)) : 0.0;
}

}  // namespace

CullingOutlook look_ahead(const GBuffer& g, const LightArray& lights, const std::vector<PhongclMaterial>& materials,
                          const CullingModel& model, double error_budget, std::size_t evaluations) {
    CullingOutlook out;
    const std::size_t light_count = std::size_t(lights.directional) + lights.point + lights.spot;
    const int frame_height = g.full_frame_height();
    if (light_count == 0 || g.width <= 0 || frame_height <= 0) return out;
    const std::size_t wanted = std::clamp<std::size_t>(evaluations / light_count, 16, 256);
    // A grid of about `wanted` points as square as the frame (the whole frame, when this is a
    // band of it, so every band samples the single process's points).
    const double aspect = double(g.width) / double(frame_height);
    const std::size_t across = std::clamp<std::size_t>(std::size_t(std::lround(std::sqrt(double(wanted) * aspect))), 1,
                                                       std::min(std::size_t(g.width), wanted));
    const std::size_t down = std::clamp<std::size_t>((wanted + across - 1) / across, 1, std::size_t(frame_height));
    std::array<std::vector<double>, 3> terms;
    for (auto& t : terms) t.resize(light_count);
    const std::size_t first_row = std::size_t(g.first_row), end_row = first_row + std::size_t(std::max(0, g.height));
    for (std::size_t row = 0; row < down; ++row) {
        const std::size_t y = std::size_t((double(row) + 0.5) * double(frame_height) / double(down));
        if (y < first_row || y >= end_row) continue;  // another band's
        for (std::size_t column = 0; column < across; ++column) {
            const std::size_t x = std::size_t((double(column) + 0.5) * double(g.width) / double(across));
            const std::size_t i = (y - first_row) * std::size_t(g.width) + x;
            if (!lit(g, i, materials.size())) continue;
            const glm::dvec3 p(g.pos_x[i], g.pos_y[i], g.pos_z[i]), n(g.normal_x[i], g.normal_y[i], g.normal_z[i]);
            const PhongclMaterial& m = materials[g.material_at(i)];
            for (std::size_t k = 0; k < light_count; ++k) {
                const glm::dvec3 t = kMargin * least_light_term((*lights.lights)[k], lights.kind_of(k), p, n, m, model);
                for (int c = 0; c < 3; ++c) terms[std::size_t(c)][k] = t[c];
            }
            // Every channel's dropped bounds fit the budget, so the least count of the three caps it.
            std::size_t droppable = light_count;
            for (const auto& t : terms) droppable = std::min(droppable, most_droppable(t, error_budget));
            out.least_kept_lights += light_count - droppable;
            ++out.sampled_pixels;
        }
    }
    out.least_kept_fraction = kept_fraction(out.least_kept_lights, out.sampled_pixels, light_count);
    return out;
}

CullingOutlook outlook_of_frame(const CullingOutlook& band, std::size_t light_count, const BandCounter& counter) {
    const BandTotals totals = count_over_bands(counter, {std::uint64_t(band.sampled_pixels), band.least_kept_lights});
    CullingOutlook frame;
    frame.sampled_pixels = std::size_t(totals.frame[0]);
    frame.least_kept_lights = totals.frame[1];
    frame.least_kept_fraction = kept_fraction(frame.least_kept_lights, frame.sampled_pixels, light_count);
    return frame;
}

}  // namespace phongcl
