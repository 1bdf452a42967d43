// Tests, shading: random G-buffers and scenes, and how two shaded images differ.
#include "support/test_runtime.h"
#include "shading_test_support.h"

#include "shading/cl_shader.h"
#include "shading/reference_shader.h"
#include "shading_conditioning.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>

namespace phongcl::test {

namespace {

float uniform(Rng& rng, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }

glm::vec3 random_unit(Rng& rng) {
    std::normal_distribution<float> normal(0.0f, 1.0f);
    for (;;) {
        const glm::vec3 v(normal(rng), normal(rng), normal(rng));
        const float length = glm::length(v);
        if (length > 1e-3f) return v / length;
    }
}

glm::vec3 random_color(Rng& rng, float scale) {
    return glm::vec3(uniform(rng, 0, scale), uniform(rng, 0, scale), uniform(rng, 0, scale));
}

// A point where random_gbuffer puts surfaces: in front of the eye, near or far.
glm::vec3 random_surface_point(Rng& rng) {
    const float choice = uniform(rng, 0, 1);
    const float depth = choice < 0.3f ? uniform(rng, 0.1f, 1.0f) : choice < 0.7f ? uniform(rng, 1.0f, 10.0f)
                                                                                  : uniform(rng, 10.0f, 100.0f);
    return glm::vec3(depth * uniform(rng, -0.5f, 0.5f), depth * uniform(rng, -0.5f, 0.5f), -depth);
}

}  // namespace

ShadingInputs white_diffuse_inputs() {
    ShadingInputs inputs;
    inputs.light_model.ambient = glm::vec3(0.0f);
    Material m;
    m.ambient = glm::vec3(0.0f);
    m.diffuse = glm::vec3(1.0f);
    inputs.materials = {m};
    return inputs;
}

GBuffer gbuffer_of(const std::vector<Sample>& samples) {
    GBuffer g(int(samples.size()), 1);
    for (std::size_t i = 0; i < samples.size(); ++i) {
        g.pos_x[i] = samples[i].pos_view.x;
        g.pos_y[i] = samples[i].pos_view.y;
        g.pos_z[i] = samples[i].pos_view.z;
        g.normal_x[i] = samples[i].normal_view.x;
        g.normal_y[i] = samples[i].normal_view.y;
        g.normal_z[i] = samples[i].normal_view.z;
        g.material[i] = samples[i].material;
    }
    return g;
}

std::uint64_t random_seed() {
    if (const char* text = std::getenv("PHONGCL_TEST_SEED"); text && *text) return std::strtoull(text, nullptr, 0);
    std::random_device device;
    return (std::uint64_t(device()) << 32) ^ device();
}

std::string replay_hint(std::uint64_t seed) {
    std::ostringstream out;
    out << "random seed " << seed << " (replay with PHONGCL_TEST_SEED=" << seed << ")";
    return out.str();
}

std::string light_kind_name(LightKind kind) {
    switch (kind) {
        case LightKind::directional: return "directional";
        case LightKind::point: return "point";
        case LightKind::spot: return "spot";
        case LightKind::mixed: return "mixed";
    }
    return "?";
}

GBuffer random_gbuffer(int width, int height, Rng& rng, std::uint32_t material_count) {
    GBuffer g(width, height);
    std::uniform_int_distribution<std::uint32_t> material(0, material_count - 1);
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
        const glm::vec3 p = random_surface_point(rng);
        glm::vec3 n = random_unit(rng);
        if (uniform(rng, 0, 1) < 0.2f) {
            // Grazing: perpendicular to the direction toward the eye, tilted by at most ~1°.
            const glm::vec3 v = -glm::normalize(p);
            n = glm::normalize(glm::cross(v, random_unit(rng)) + uniform(rng, -0.02f, 0.02f) * v);
        }
        n *= std::exp2(uniform(rng, -3.0f, 3.0f));  // the shaders renormalize
        g.pos_x[i] = p.x;
        g.pos_y[i] = p.y;
        g.pos_z[i] = p.z;
        g.normal_x[i] = n.x;
        g.normal_y[i] = n.y;
        g.normal_z[i] = n.z;
        g.material[i] = uniform(rng, 0, 1) < 0.1f ? PHONGCL_BACKGROUND : material(rng);
    }
    return g;
}

GBuffer hostile_gbuffer(int width, int height, Rng& rng, std::uint32_t material_count) {
    const float hostile[] = {std::numeric_limits<float>::quiet_NaN(),
                             std::numeric_limits<float>::infinity(),
                             -std::numeric_limits<float>::infinity(),
                             0.0f,
                             -0.0f,
                             std::numeric_limits<float>::denorm_min(),
                             std::numeric_limits<float>::min(),
                             std::numeric_limits<float>::max(),
                             -std::numeric_limits<float>::max(),
                             1e30f,
                             -1e18f,
                             1e-30f};
    std::uniform_int_distribution<std::size_t> pick(0, std::size(hostile) - 1);
    std::bernoulli_distribution corrupt(0.5);
    GBuffer g = random_gbuffer(width, height, rng, material_count);
    for (auto* plane : {&g.pos_x, &g.pos_y, &g.pos_z, &g.normal_x, &g.normal_y, &g.normal_z})
        for (float& x : *plane)
            if (corrupt(rng)) x = hostile[pick(rng)];
    return g;
}

ShadingInputs random_inputs(const RandomSceneSpec& spec, Rng& rng) {
    ShadingInputs inputs;
    inputs.light_model.ambient = random_color(rng, 0.3f);
    inputs.light_model.specular_model = spec.specular_model;
    inputs.light_model.local_viewer = spec.local_viewer;
    inputs.background = random_color(rng, 1.0f);
    inputs.near = 0.1f;
    inputs.far = 100.0f;
    if (spec.depth_cue) {
        DepthCue cue;
        cue.zb = uniform(rng, 0.0f, 0.4f);
        cue.zf = uniform(rng, 0.6f, 1.0f);
        cue.sb = uniform(rng, 0.0f, 0.5f);
        cue.sf = uniform(rng, 0.5f, 1.0f);
        cue.color = random_color(rng, 1.0f);
        inputs.depth_cue = cue;
    }
    for (float q : spec.shininess) {
        Material m;
        m.ambient = random_color(rng, 1.0f);
        m.diffuse = random_color(rng, 1.0f);
        m.specular = random_color(rng, 1.0f);
        m.emission = random_color(rng, 0.1f);
        m.shininess = q;
        inputs.materials.push_back(m);
    }
    // Sums of L lights stay near [0, 1] on average, so most pixels are not saturated.
    const float scale = std::min(1.0f, 4.0f / float(spec.light_count));
    for (int k = 0; k < spec.light_count; ++k) {
        LightKind kind = spec.kind;
        if (kind == LightKind::mixed) kind = LightKind(k % 3);
        Light light;
        light.ambient = random_color(rng, 0.2f * scale);
        light.diffuse = random_color(rng, scale);
        light.specular = random_color(rng, scale);
        if (kind == LightKind::directional) {
            light.position = glm::vec4(random_unit(rng), 0.0f);
        } else {
            const glm::vec3 p = random_surface_point(rng) + random_unit(rng) * uniform(rng, 0.5f, 3.0f);
            light.position = glm::vec4(p, 1.0f);
            if (spec.attenuation) {
                light.constant_attenuation = uniform(rng, 0.2f, 1.0f);
                light.linear_attenuation = uniform(rng, 0.0f, 0.5f);
                light.quadratic_attenuation = uniform(rng, 0.0f, 0.1f);
            }
        }
        if (kind == LightKind::spot) {
            light.spot_direction = glm::normalize(random_surface_point(rng) - glm::vec3(light.position));
            light.spot_cutoff = uniform(rng, 0, 1) < 0.1f ? 180.0f : uniform(rng, 10.0f, 90.0f);
            const float top = float(spec.max_spot_exponent);
            light.spot_exponent = spec.integer_spot_exponents
                                      ? float(std::uniform_int_distribution<int>(0, spec.max_spot_exponent)(rng))
                                      : uniform(rng, 0.0f, top);
        }
        inputs.lights.push_back(light);
    }
    return inputs;
}

void for_each_hostile_case(const std::function<void(const GBuffer&, const ShadingInputs&)>& check) {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    std::uint64_t case_seed = seed;
    for (bool local_viewer : {false, true})
        for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn}) {
            RandomSceneSpec spec;
            spec.local_viewer = local_viewer;
            spec.specular_model = model;
            spec.depth_cue = local_viewer;
            INFO((local_viewer ? "local" : "infinite") << (model == SpecularModel::phong ? " phong" : " blinn")
                                                       << ", case seed " << case_seed);
            Rng rng(case_seed++);
            const GBuffer gbuffer = hostile_gbuffer(97, 61, rng, std::uint32_t(spec.shininess.size()));
            const ShadingInputs inputs = random_inputs(spec, rng);
            check(gbuffer, inputs);
        }
}

ImageDifference& ImageDifference::operator+=(const ImageDifference& other) {
    pixels += other.pixels;
    skipped += other.skipped;
    max_color = std::max(max_color, other.max_color);
    max_unclamped_relative = std::max(max_unclamped_relative, other.max_unclamped_relative);
    rgba8_off_by_one += other.rgba8_off_by_one;
    rgba8_off_by_one_colors += other.rgba8_off_by_one_colors;
    rgba8_off_by_more += other.rgba8_off_by_more;
    non_finite += other.non_finite;
    return *this;
}

ImageDifference compare_images(const ShadedImage& reference, const ShadedImage& tested,
                               const std::vector<std::uint8_t>* skip) {
    ImageDifference diff;
    std::set<std::array<float, 3>> off_by_one_colors;
    const std::size_t n = reference.pixel_count();
    using Plane = const AlignedVector<float>;
    Plane* ref_color[] = {&reference.red, &reference.green, &reference.blue};
    Plane* tested_color[] = {&tested.red, &tested.green, &tested.blue};
    Plane* ref_unclamped[] = {&reference.unclamped_red, &reference.unclamped_green, &reference.unclamped_blue};
    Plane* tested_unclamped[] = {&tested.unclamped_red, &tested.unclamped_green, &tested.unclamped_blue};
    for (Plane* plane : {&tested.red, &tested.green, &tested.blue, &tested.unclamped_red, &tested.unclamped_green,
                         &tested.unclamped_blue})
        for (float x : *plane) diff.non_finite += !std::isfinite(x);
    for (std::size_t i = 0; i < n; ++i) {
        if (skip && (*skip)[i]) {
            ++diff.skipped;
            continue;
        }
        ++diff.pixels;
        for (int c = 0; c < 3; ++c) {
            if (ref_color[c]->size() == n && tested_color[c]->size() == n)
                diff.max_color = std::max(diff.max_color, double(std::abs((*ref_color[c])[i] - (*tested_color[c])[i])));
            if (ref_unclamped[c]->size() == n && tested_unclamped[c]->size() == n) {
                const double r = (*ref_unclamped[c])[i], t = (*tested_unclamped[c])[i];
                diff.max_unclamped_relative = std::max(diff.max_unclamped_relative, std::abs(r - t) / std::max(1.0, std::abs(r)));
            }
        }
        if (reference.rgba8.size() == n && tested.rgba8.size() == n) {
            int worst = 0;
            for (int shift = 0; shift < 32; shift += 8)
                worst = std::max(worst, std::abs(int(reference.rgba8[i] >> shift & 0xFFu) -
                                                 int(tested.rgba8[i] >> shift & 0xFFu)));
            if (worst == 1) {
                ++diff.rgba8_off_by_one;
                if (ref_color[0]->size() == n)
                    off_by_one_colors.insert({(*ref_color[0])[i], (*ref_color[1])[i], (*ref_color[2])[i]});
                else
                    off_by_one_colors.insert({float(reference.rgba8[i]), 0.0f, 0.0f});
            }
            if (worst > 1) ++diff.rgba8_off_by_more;
        }
    }
    diff.rgba8_off_by_one_colors = off_by_one_colors.size();
    return diff;
}

bool colors_in_range(const ShadedImage& image) {
    for (const auto* plane : {&image.red, &image.green, &image.blue})
        for (float c : *plane)
            if (!(c >= 0.0f && c <= 1.0f)) return false;
    return true;
}

bool all_finite(const ShadedImage& image) {
    for (const auto* plane : {&image.red, &image.green, &image.blue, &image.unclamped_red, &image.unclamped_green,
                              &image.unclamped_blue})
        for (float x : *plane)
            if (!std::isfinite(x)) return false;
    return true;
}

ImageDifference against_reference(Shader& tested, const GBuffer& gbuffer, const ShadingInputs& inputs,
                                  double tolerance) {
    const ShadeRequest everything{true, true, true};
    ShadedImage reference, image;
    ReferenceShader().shade(gbuffer, inputs, everything, reference);
    tested.shade(gbuffer, inputs, everything, image);
    const std::vector<std::uint8_t> skip = ill_conditioned_pixels(gbuffer, inputs, tolerance / 2.0);
    return compare_images(reference, image, &skip);
}

std::vector<NamedShader> all_shaders() {
    std::vector<NamedShader> shaders;
    shaders.push_back({"reference", std::make_unique<ReferenceShader>()});
    ClShaderOptions unspecialized;
    unspecialized.specialize = false;
    shaders.push_back({"opencl-exact", std::make_unique<ClShader>(test_runtime())});
    shaders.push_back({"opencl-exact unspecialized", std::make_unique<ClShader>(test_runtime(), unspecialized)});
    shaders.push_back({"opencl-per-pixel", std::make_unique<ClShader>(test_runtime(),
                                                                      options_for_variant(KernelVariant::per_pixel))});
    shaders.push_back({"opencl-fast-math", std::make_unique<ClShader>(test_runtime(),
                                                                      options_for_variant(KernelVariant::fast_math))});
    return shaders;
}

}  // namespace phongcl::test
