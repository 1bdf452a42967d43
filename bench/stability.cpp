// Benchmarks, the stability part: the methods, the reference and its condition, one measurement.
#include "bench/stability.h"

#include "bench/bench_methods.h"
#include "bench/csv_writer.h"
#include "geometry/transforms.h"
#include "render/frame_pipeline.h"
#include "shading/cl_shader.h"
#include "shading/reference_shader.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace phongcl::bench {

namespace {

constexpr std::uint64_t kPerturbationSeed = 977;
// The perturbed reference runs at most this many pixel-lights in all (and at least 3 times).
constexpr double kConditionWork = 3e7;
constexpr int kMaxPerturbations = 12;

std::function<std::unique_ptr<Shader>(ClRuntime&)> opencl(ClShaderOptions options) {
    return [options](ClRuntime& runtime) { return std::make_unique<ClShader>(runtime, options); };
}

std::vector<StabilityMethod> make_methods() {
    std::vector<StabilityMethod> methods;
    for (const Method& m : all_methods()) {
        if (m.kind != MethodKind::per_pixel) continue;
        auto make = m.make_shader;
        methods.push_back({m.name, m.description, StabilityRate::per_pixel,
                           [make](ClRuntime& runtime) { return make(runtime, 0); }, 0.0});
    }
    ClShaderOptions denormals = options_for_variant(KernelVariant::exact);
    denormals.culling = LightCulling::off;
    denormals.flush_denormals = false;
    methods.push_back({"opencl-exact-denormals", "the exact kernel without -cl-denorms-are-zero",
                       StabilityRate::per_pixel, opencl(denormals), 0.0});
    ClShaderOptions culled = options_for_variant(KernelVariant::exact);
    culled.culling = LightCulling::always;
    culled.error_budget = kHalfStep;
    methods.push_back({"opencl-exact-culled", "the exact kernel culling lights within an error budget of 1/510",
                       StabilityRate::per_pixel, opencl(culled), kHalfStep});
    ClShaderOptions exact = options_for_variant(KernelVariant::exact);
    exact.culling = LightCulling::off;
    methods.push_back({"gouraud", "per-vertex lighting by the exact kernel, colours interpolated",
                       StabilityRate::per_vertex, opencl(exact), 0.0});
    methods.push_back({"flat", "per-face lighting by the exact kernel", StabilityRate::per_face, opencl(exact), 0.0});
    return methods;
}

// One unit in the last place, up or down at random; 0, Inf and NaN stay as they are (a
// rounding moves a value relative to itself).
float nudge(float x, std::mt19937_64& rng) {
    if (x == 0.0f || !std::isfinite(x)) return x;
    return std::nextafter(x, (rng() & 1u) ? std::numeric_limits<float>::infinity()
                                          : -std::numeric_limits<float>::infinity());
}

void nudge_plane(AlignedVector<float>& plane, std::mt19937_64& rng) {
    for (float& x : plane) x = nudge(x, rng);
}

void nudge_inputs(ShadingInputs& inputs, std::mt19937_64& rng) {
    for (Light& light : inputs.lights) {
        for (int k = 0; k < 3; ++k) {
            light.position[k] = nudge(light.position[k], rng);
            light.spot_direction[k] = nudge(light.spot_direction[k], rng);
        }
        light.constant_attenuation = nudge(light.constant_attenuation, rng);
        light.linear_attenuation = nudge(light.linear_attenuation, rng);
        light.quadratic_attenuation = nudge(light.quadratic_attenuation, rng);
        light.spot_exponent = nudge(light.spot_exponent, rng);
        if (light.is_spot()) {
            light.spot_cutoff = nudge(light.spot_cutoff, rng);
            if (!light.is_spot()) light.spot_cutoff = std::nextafter(180.0f, 0.0f);  // stays a spot
        }
    }
    for (Material& m : inputs.materials) m.shininess = nudge(m.shininess, rng);
    if (inputs.depth_cue) {
        inputs.depth_cue->zf = nudge(inputs.depth_cue->zf, rng);
        inputs.depth_cue->zb = nudge(inputs.depth_cue->zb, rng);
        if (inputs.depth_cue->zf == inputs.depth_cue->zb) inputs.depth_cue->zf = std::nextafter(inputs.depth_cue->zf, 2.0f);
    }
    inputs.near = nudge(inputs.near, rng);
    inputs.far = nudge(inputs.far, rng);
}

double largest_channel(const glm::dvec3& x) { return std::max({x.r, x.g, x.b}); }

}  // namespace

const std::vector<StabilityMethod>& stability_methods() {
    static const std::vector<StabilityMethod> methods = make_methods();
    return methods;
}

const StabilityMethod& stability_method_named(const std::string& name) {
    std::string known;
    for (const StabilityMethod& m : stability_methods()) {
        if (m.name == name) return m;
        known += (known.empty() ? "" : ", ") + m.name;
    }
    throw std::invalid_argument("unknown stability method '" + name + "' (known: " + known + ")");
}

StabilityReference stability_reference(const StabilityCase& c) {
    const GBuffer& gbuffer = c.reference_scene ? c.reference_scene->gbuffer : c.gbuffer;
    const ShadingInputs& inputs = c.reference_scene ? c.reference_scene->inputs : c.inputs;
    const std::size_t n = gbuffer.pixel_count();
    StabilityReference ref;
    ref.color.resize(n);
    ref.covered.resize(n);
    ref.condition.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        ref.color[i] = shade_reference_pixel(gbuffer, i, inputs).color;
        ref.covered[i] = gbuffer.covered(i);
    }
    const double work = double(n) * double(std::max<std::size_t>(1, inputs.lights.size()));
    ref.perturbations = std::clamp(int(kConditionWork / work), 3, kMaxPerturbations);
    std::mt19937_64 rng(kPerturbationSeed);
    for (int trial = 0; trial < ref.perturbations; ++trial) {
        GBuffer moved = gbuffer;
        for (auto* plane : {&moved.pos_x, &moved.pos_y, &moved.pos_z, &moved.normal_x, &moved.normal_y, &moved.normal_z})
            nudge_plane(*plane, rng);
        ShadingInputs moved_inputs = inputs;
        nudge_inputs(moved_inputs, rng);
        for (std::size_t i = 0; i < n; ++i) {
            if (!ref.covered[i]) continue;
            const glm::dvec3 moved_color = shade_reference_pixel(moved, i, moved_inputs).color;
            ref.condition[i] = std::max(ref.condition[i], largest_channel(glm::abs(moved_color - ref.color[i])));
        }
    }
    return ref;
}

std::string StabilityResult::verdict() const {
    if (!applies) return "n/a";
    if (non_finite > 0) return "fails: NaN or Inf";
    if (out_of_range > 0) return "fails: out of range";
    if (unexplained > kHalfStep) return "fails";
    if (max_error > kHalfStep) return "ill-conditioned";
    return "ok";
}

StabilityResult run_stability_method(ClRuntime& runtime, const StabilityCase& c, const StabilityMethod& method,
                                     const StabilityReference& reference) {
    StabilityResult r;
    r.method = method.name;
    if (method.rate != StabilityRate::per_pixel && !c.renders_scene()) {
        r.applies = false;
        return r;
    }
    std::unique_ptr<Shader> shader = method.make_shader(runtime);
    ShadedImage image;
    const ShadeRequest request{true, true, true};
    const auto start = std::chrono::steady_clock::now();
    if (method.rate == StabilityRate::per_pixel) {
        shader->shade(c.gbuffer, c.inputs, request, image);
    } else {
        FramePipeline pipeline;
        pipeline.render(c.scene->view,
                        method.rate == StabilityRate::per_vertex ? LightingRate::per_vertex : LightingRate::per_face,
                        *shader, c.scene->inputs, request, image);
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (image.pixel_count() != c.gbuffer.pixel_count() || image.red.size() != image.pixel_count())
        throw std::logic_error("stability: " + method.name + " returned an image of another size on " + c.name);

    for (const auto* plane : {&image.red, &image.green, &image.blue, &image.unclamped_red, &image.unclamped_green,
                              &image.unclamped_blue})
        for (float x : *plane) r.non_finite += !std::isfinite(x);
    for (const auto* plane : {&image.red, &image.green, &image.blue})
        for (float x : *plane) r.out_of_range += std::isfinite(x) && !(x >= 0.0f && x <= 1.0f);

    double sum_squared = 0.0;
    std::size_t ill = 0;
    for (std::size_t i = 0; i < image.pixel_count(); ++i) {
        if (!reference.covered[i] || !c.gbuffer.covered(i)) continue;
        const glm::dvec3 tested(image.red[i], image.green[i], image.blue[i]);
        if (!std::isfinite(tested.r) || !std::isfinite(tested.g) || !std::isfinite(tested.b)) continue;
        ++r.pixels;
        const glm::dvec3 error = glm::abs(tested - reference.color[i]);
        const double e = largest_channel(error);
        r.max_error = std::max(r.max_error, e);
        sum_squared += glm::dot(error, error);
        for (int k = 0; k < 3; ++k)
            r.max_relative_error =
                std::max(r.max_relative_error, error[k] / std::max(std::abs(reference.color[i][k]), 1.0 / 255.0));
        r.condition = std::max(r.condition, reference.condition[i]);
        ill += reference.condition[i] > kHalfStep;
        const double explained = kConditionFactor * reference.condition[i] + kFloatTolerance + method.allowance;
        r.unexplained = std::max(r.unexplained, e - explained);
    }
    if (r.pixels > 0) {
        r.rms_error = std::sqrt(sum_squared / double(3 * r.pixels));
        r.ill_conditioned_share = double(ill) / double(r.pixels);
    }
    r.unexplained = std::max(r.unexplained, 0.0);
    return r;
}

SummationStudy study_summation(const StabilityCase& c) {
    SummationStudy study;
    study.lights = int(c.inputs.lights.size());
    const GBuffer& g = c.gbuffer;
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
        if (!g.covered(i)) continue;
        const glm::dvec3 n = glm::normalize(glm::dvec3(g.normal_x[i], g.normal_y[i], g.normal_z[i]));
        const glm::dvec3 p(g.pos_x[i], g.pos_y[i], g.pos_z[i]);
        for (int k = 0; k < 3; ++k) {
            // The terms as the kernel forms them (in float, up to its own rounding of each):
            // att·Id·max(N·L, 0) per light, summed in the lights' order.
            std::vector<float> terms;
            terms.reserve(c.inputs.lights.size());
            double exact = 0.0;
            for (const Light& light : c.inputs.lights) {
                const glm::dvec3 to_light = glm::dvec3(light.position) - p;
                const double d = glm::length(to_light);
                const double attenuation =
                    light.is_directional()
                        ? 1.0
                        : 1.0 / (light.constant_attenuation + light.linear_attenuation * d +
                                 light.quadratic_attenuation * d * d);
                const glm::dvec3 l = light.is_directional() ? glm::normalize(glm::dvec3(light.position)) : to_light / d;
                const float term = float(attenuation * light.diffuse[k] * std::max(glm::dot(n, l), 0.0));
                terms.push_back(term);
                exact += double(term);
            }
            float plain = 0.0f;
            for (float t : terms) plain += t;
            float kahan = 0.0f, compensation = 0.0f;
            for (float t : terms) {
                const float y = t - compensation;
                const float next = kahan + y;
                compensation = (next - kahan) - y;
                kahan = next;
            }
            std::vector<float> pairwise = terms;
            for (std::size_t width = 1; width < pairwise.size(); width *= 2)
                for (std::size_t j = 0; j + width < pairwise.size(); j += 2 * width) pairwise[j] += pairwise[j + width];
            const float pair_sum = pairwise.empty() ? 0.0f : pairwise[0];
            study.plain_float_error = std::max(study.plain_float_error, std::abs(double(plain) - exact));
            study.kahan_float_error = std::max(study.kahan_float_error, std::abs(double(kahan) - exact));
            study.pairwise_float_error = std::max(study.pairwise_float_error, std::abs(double(pair_sum) - exact));
            study.largest_sum = std::max(study.largest_sum, exact);
        }
    }
    return study;
}

double float_eye_space_error(const StabilityCase& c) {
    if (!c.scene) return 0.0;
    const Scene& scene = c.scene->scene;
    const glm::mat4 view_float = view_from_world(scene.camera);
    const glm::dmat4 view_double = view_from_world_double(scene.camera);
    double worst = 0.0;
    auto compare = [&](const glm::vec4& in_float, const glm::dvec4& in_double) {
        const glm::dvec3 difference = glm::abs(glm::dvec3(glm::vec3(in_float)) - glm::dvec3(in_double));
        worst = std::max(worst, largest_channel(difference));
    };
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const glm::mat4 model = world_from_object(scene.objects[i].transform);
        const glm::mat4 composed_float = view_float * model;
        const glm::dmat4 composed_double = view_double * glm::dmat4(model);
        for (const glm::vec3& p : c.scene->meshes[i].positions)
            compare(composed_float * glm::vec4(p, 1.0f), composed_double * glm::dvec4(glm::dvec3(p), 1.0));
    }
    for (const Light& light : scene.lights)
        if (!light.is_directional()) compare(view_float * light.position, view_double * glm::dvec4(light.position));
    return worst;
}

std::string stability_key(const std::string& family) {
    std::string key;
    for (unsigned char c : family) {
        if (std::isalnum(c) && c < 0x80) key += char(std::tolower(c));
        else if (!key.empty() && key.back() != '_') key += '_';
    }
    while (!key.empty() && key.back() == '_') key.pop_back();
    return key;
}

const std::vector<std::string>& stability_columns() {
    static const std::vector<std::string> columns = {
        "group", "family", "case", "parameter", "value", "method", "applies", "pixels", "max_error", "max_error_lsb",
        "rms_error", "max_relative_error", "condition", "condition_lsb", "unexplained_error", "ill_conditioned_share",
        "non_finite", "out_of_range", "verdict", "shade_s"};
    return columns;
}

std::vector<std::string> stability_row(const StabilityCase& c, const StabilityResult& r) {
    auto number = [&](double x) { return r.applies ? format_number(x) : std::string(); };
    return {c.group,
            c.family,
            c.name,
            c.parameter,
            format_number(c.value),
            r.method,
            r.applies ? "1" : "0",
            std::to_string(r.pixels),
            number(r.max_error),
            number(r.max_error * 255.0),
            number(r.rms_error),
            number(r.max_relative_error),
            number(r.condition),
            number(r.condition * 255.0),
            number(r.unexplained),
            number(r.ill_conditioned_share),
            std::to_string(r.non_finite),
            std::to_string(r.out_of_range),
            r.verdict(),
            number(r.seconds)};
}

}  // namespace phongcl::bench
