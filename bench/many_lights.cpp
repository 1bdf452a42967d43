// Benchmarks, the many-light part: the scenes, the rounds of dense and culled runs, the rows.
#include "bench/many_lights.h"

#include "bench/accuracy.h"
#include "bench/bench_scenes.h"
#include "bench/ceilings.h"
#include "bench/csv_writer.h"
#include "bench/pixel_sample.h"
#include "bench/statistics.h"
#include "gbuffer/rasterizer.h"
#include "geometry/scene_meshes.h"
#include "geometry/transforms.h"
#include "geometry/view_geometry.h"
#include "shading/cl_shader.h"
#include "shading/reference_shader.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <random>
#include <stdexcept>

namespace phongcl::bench {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The colour and the 8-bit image, as a frame is rendered.
constexpr ShadeRequest kRequest{true, false, true};

// ---- The floor, in world space: y = 0, seen from (0, kEyeHeight, 0) looking down at kPitch.
constexpr float kEyeHeight = 100.0f;
constexpr float kPitchDegrees = 55.0f;
constexpr float kFloorHalfSize = 200.0f;
constexpr float kFloorCenterZ = -100.0f;
constexpr float kFovyDegrees = 45.0f;
// Where the lights may stand before the frame's view is asked: the frame sees the floor from
// z = −22 (the bottom row) to z = −157 (the top), at most 137 to either side.
constexpr float kLightBoxX = 140.0f, kLightBoxNearZ = -20.0f, kLightBoxFarZ = -160.0f;
// The pools: lights 0.1 to 0.3 above the floor, 1/(1 + 20 d²), diffuse 0.4 to 2 per channel.
constexpr float kFloorLightLow = 0.1f, kFloorLightSpan = 0.2f;
constexpr float kFloorQuadratic = 20.0f;
constexpr float kFloorIntensity = 2.0f;
// The bunny's lights: through the box of its visible surface, grown by this on every side.
constexpr float kBunnyBoxMargin = 0.3f;
constexpr float kBunnyQuadratic = 2000.0f;
constexpr float kBunnyIntensity = 1.0f;
// The fallback check's lights reach everywhere.
constexpr float kWeakQuadratic = 1e-4f;
constexpr float kFallbackHeightLow = 20.0f, kFallbackHeightSpan = 40.0f;

std::size_t count_covered(const GBuffer& g) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < g.pixel_count(); ++i) n += g.covered(i);
    return n;
}

// The largest difference of the clamped colour planes; NaN counts as infinite.
double largest_color_difference(const ShadedImage& a, const ShadedImage& b) {
    double worst = 0.0;
    for (auto plane : {&ShadedImage::red, &ShadedImage::green, &ShadedImage::blue}) {
        const auto& x = a.*plane;
        const auto& y = b.*plane;
        if (x.size() != y.size()) return INFINITY;
        for (std::size_t i = 0; i < x.size(); ++i) {
            const double d = std::fabs(double(x[i]) - double(y[i]));
            worst = std::isnan(d) ? INFINITY : std::max(worst, d);
        }
    }
    return worst;
}

Light to_eye(Light light, const glm::mat4& view_from_world) {
    light.position = view_from_world * light.position;
    light.spot_direction = glm::mat3(view_from_world) * light.spot_direction;
    return light;
}

std::string seconds_text(double seconds) {
    char text[32];
    std::snprintf(text, sizeof text, seconds < 0.1 ? "%.2g s" : "%.3g s", seconds);
    return text;
}

}  // namespace

std::unique_ptr<ManyLightScene> ManyLightScene::make(const std::string& name, FrameSize size,
                                                    const std::filesystem::path& bunny_mesh) {
    std::unique_ptr<ManyLightScene> s(new ManyLightScene);
    s->name_ = name;
    if (name == "floor") {
        Scene scene;
        scene.image.width = size.width;
        scene.image.height = size.height;
        scene.image.background = glm::vec3(0.05f, 0.05f, 0.1f);
        scene.camera.eye = glm::vec3(0.0f, kEyeHeight, 0.0f);
        scene.camera.target = glm::vec3(0.0f, 0.0f, -kEyeHeight / std::tan(glm::radians(kPitchDegrees)));
        scene.camera.fovy = kFovyDegrees;
        scene.camera.near = 1.0f;
        scene.camera.far = 400.0f;
        scene.materials = {bench_material()};
        scene.material_names = {"bench"};
        Object plane;
        plane.mesh = "plane";
        plane.material = 0;
        plane.cull = CullFace::back;
        plane.transform.scale = glm::vec3(kFloorHalfSize, 1.0f, kFloorHalfSize);
        plane.transform.translate = glm::vec3(0.0f, 0.0f, kFloorCenterZ);
        scene.objects = {plane};
        const std::vector<Mesh> meshes = build_scene_meshes(scene);
        const MaterialTable table = build_material_table(scene, meshes);
        const ViewGeometry view = transform_to_view(scene, meshes, table.object_materials);
        s->view_from_world_ = view.camera.view_from_world;
        s->clip_from_world_ = view.camera.clip_from_view * view.camera.view_from_world;
        s->base_ = make_shading_inputs(scene, view.camera.view_from_world, table);
        s->gbuffer_ = rasterize_gbuffer(view);
        s->light_box_min_ = {-kLightBoxX, 0.0f, kLightBoxFarZ};
        s->light_box_max_ = {kLightBoxX, 0.0f, kLightBoxNearZ};
        s->covered_ = count_covered(s->gbuffer_);
        char text[400];
        std::snprintf(text, sizeof text,
                      "a %gx%g plane seen from %g above at %g degrees below the horizon (fovy %g), covering %.1f%% "
                      "of %dx%d; the bench material; L point lights %g to %g above it where the frame sees it, "
                      "uniform, kc 1, kq %g, diffuse = specular %g x [0.2, 1] per channel, no light ambient",
                      2 * kFloorHalfSize, 2 * kFloorHalfSize, kEyeHeight, kPitchDegrees, kFovyDegrees,
                      100.0 * double(s->covered_) / double(s->gbuffer_.pixel_count()), size.width, size.height,
                      kFloorLightLow, kFloorLightLow + kFloorLightSpan, kFloorQuadratic, kFloorIntensity);
        s->description_ = text;
    } else if (name == "bunny") {
        const std::unique_ptr<BenchScene> bunny = BenchScene::bunny(size, bunny_mesh);
        s->gbuffer_ = bunny->gbuffer();
        s->base_ = bunny->inputs(LightKind::point, 0);  // eye space is world space there
        s->covered_ = bunny->covered_pixels();
        glm::vec3 lo(INFINITY), hi(-INFINITY);
        const GBuffer& g = s->gbuffer_;
        for (std::size_t i = 0; i < g.pixel_count(); ++i)
            if (g.covered(i)) {
                const glm::vec3 p(g.pos_x[i], g.pos_y[i], g.pos_z[i]);
                lo = glm::min(lo, p), hi = glm::max(hi, p);
            }
        s->light_box_min_ = lo - glm::vec3(kBunnyBoxMargin);
        s->light_box_max_ = hi + glm::vec3(kBunnyBoxMargin);
        char text[400];
        std::snprintf(text, sizeof text,
                      "the bunny of the other parts (%.1f%% of %dx%d) among L point lights uniform in the box of "
                      "its visible surface grown by %g (%.2f x %.2f x %.2f), kc 1, kq %g, diffuse = specular %g x "
                      "[0.3, 1] per channel, no light ambient",
                      100.0 * double(s->covered_) / double(g.pixel_count()), size.width, size.height,
                      kBunnyBoxMargin, s->light_box_max_.x - s->light_box_min_.x,
                      s->light_box_max_.y - s->light_box_min_.y, s->light_box_max_.z - s->light_box_min_.z,
                      kBunnyQuadratic, kBunnyIntensity);
        s->description_ = text;
    } else {
        throw std::invalid_argument("no many-light scene '" + name + "' (floor, bunny)");
    }
    return s;
}

std::vector<Light> ManyLightScene::world_lights(int count) const {
    std::mt19937_64 rng(kBenchSeed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<Light> lights;
    lights.reserve(std::size_t(count));
    const bool floor = name_ == "floor";
    while (int(lights.size()) < count) {
        Light l;
        glm::vec3 p = glm::mix(light_box_min_, light_box_max_, glm::vec3(u(rng), u(rng), u(rng)));
        if (floor) {
            p.y = 0.0f;
            const glm::vec4 clip = clip_from_world_ * glm::vec4(p, 1.0f);
            if (clip.w <= 0.0f || std::fabs(clip.x) > clip.w || std::fabs(clip.y) > clip.w) continue;  // out of frame
            p.y = kFloorLightLow + kFloorLightSpan * u(rng);
        }
        const float intensity = floor ? kFloorIntensity : kBunnyIntensity;
        const float low = floor ? 0.2f : 0.3f;
        l.position = glm::vec4(p, 1.0f);
        l.diffuse = intensity * glm::vec3(low + (1 - low) * u(rng), low + (1 - low) * u(rng), low + (1 - low) * u(rng));
        l.specular = l.diffuse;
        l.ambient = glm::vec3(0.0f);
        l.constant_attenuation = 1.0f;
        l.quadratic_attenuation = floor ? kFloorQuadratic : kBunnyQuadratic;
        lights.push_back(l);
    }
    return lights;
}

ShadingInputs ManyLightScene::inputs(int count) const {
    ShadingInputs in = base_;
    for (const Light& l : world_lights(count)) in.lights.push_back(to_eye(l, view_from_world_));
    return in;
}

ShadingInputs ManyLightScene::fallback_inputs(int count, bool directional) const {
    ShadingInputs in = base_;
    std::vector<Light> lights = world_lights(count);
    std::mt19937_64 rng(kBenchSeed + 1);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (Light& l : lights) {
        l.diffuse *= 2.0f / float(count);
        l.specular = l.diffuse;
        if (directional) {
            l.position = glm::vec4(glm::normalize(glm::vec3(u(rng), 1.2f + u(rng), u(rng))), 0.0f);
            l.constant_attenuation = 1.0f;
            l.quadratic_attenuation = 0.0f;
        } else {
            // High over the floor (or the bunny), so N·L does not fade with the distance either.
            l.position.y += kFallbackHeightLow + kFallbackHeightSpan * (0.5f + 0.5f * u(rng));
            l.quadratic_attenuation = kWeakQuadratic;
        }
        in.lights.push_back(to_eye(l, view_from_world_));
    }
    return in;
}

double light_reach_share(const ManyLightScene& scene, int light_count, double threshold, std::size_t sample_pixels) {
    const PixelSample sample = PixelSampler(scene.gbuffer(), kBenchSeed).sample(sample_pixels);
    const ShadingInputs all = scene.inputs(light_count);
    ShadingInputs one = all;
    one.light_model.ambient = glm::vec3(0.0f);
    for (Material& m : one.materials) m.emission = glm::vec3(0.0f);
    ReferenceShader reference;
    ShadedImage image;
    double share = 0.0;
    for (const Light& light : all.lights) {
        one.lights = {light};
        reference.shade(sample.gbuffer, one, ShadeRequest{true, false, false}, image);
        std::size_t reached = 0;
        for (std::size_t i = 0; i < sample.indices.size(); ++i)
            if (sample.gbuffer.covered(i) &&
                std::max({image.red[i], image.green[i], image.blue[i]}) > threshold)
                ++reached;
        share += double(reached) / double(sample.indices.size());
    }
    return share / double(all.lights.size());
}

// ---- Rows -------------------------------------------------------------------------------

bool ManyLightsRow::within_limit() const {
    auto ok = [this](double e) { return std::isnan(e) || e <= error_limit; };
    return ok(max_error_vs_dense) && ok(max_error_vs_reference);
}

const std::vector<std::string>& many_lights_columns() {
    static const std::vector<std::string> columns = {
        "scene", "part", "light_kind", "lights", "width", "height", "threads", "method", "error_budget",
        "repetitions", "binning_s_median", "shading_s_median", "shading_s_min", "shading_s_max", "total_s_median",
        "wall_s_median", "dense_shading_s_median", "dense_total_s_median", "dense_extrapolated", "shading_ratio",
        "total_ratio", "wall_ratio", "pixel_lights_per_s", "tried", "culled", "mean_kept", "mean_kept_fraction",
        "largest_dropped_bound", "max_error_vs_dense", "max_error_vs_reference", "reference_pixels", "error_limit",
        "within_limit", "fma_peak_gflops_now", "note"};
    return columns;
}

std::vector<std::string> many_lights_row(const ManyLightsRow& r) {
    auto n = [](double v) { return format_number(v); };
    auto b = [](bool v) { return std::string(v ? "1" : "0"); };
    const bool m = r.measured();
    return {r.scene, r.part, r.light_kind, std::to_string(r.lights), std::to_string(r.width),
            std::to_string(r.height), std::to_string(r.threads), r.method, n(r.error_budget),
            std::to_string(r.repetitions), n(r.binning_s), n(r.shading_s), n(r.shading_s_min), n(r.shading_s_max),
            n(r.total_s), n(r.wall_s), n(r.dense_shading_s), n(r.dense_total_s), b(r.dense_extrapolated),
            n(r.shading_ratio), n(r.total_ratio), n(r.wall_ratio), n(r.pixel_lights_per_s), m ? b(r.tried) : "",
            m ? b(r.culled) : "", n(r.mean_kept), n(r.mean_kept_fraction), n(r.largest_dropped_bound),
            n(r.max_error_vs_dense), n(r.max_error_vs_reference),
            r.reference_pixels ? std::to_string(r.reference_pixels) : "", n(r.error_limit),
            m ? b(r.within_limit()) : "", n(r.fma_peak_gflops_now), r.note};
}

// ---- The runs ---------------------------------------------------------------------------

namespace {

struct MethodSpec {
    std::string method;  // dense, culled, culled-host, automatic
    double budget = NAN;
    LightCulling culling = LightCulling::off;
    CullingBinning binning = CullingBinning::device;
};

// One method's state across the light counts of a sweep.
struct MethodState {
    std::unique_ptr<ClShader> shader;
    std::string skipped_because;  // once set, every larger L is skipped too
    int last_lights = 0;
    double last_wall = 0, last_shading = 0, last_total = 0;
};

struct Samples {
    std::vector<double> binning, shading, total, wall;
};

struct Active {
    const MethodSpec* spec;
    MethodState* state;
    ShadedImage image;
    Samples samples;
    double round_estimate = 0;  // one run's wall time: the warm-up's, else the prediction
    bool warmed_up = false;
    int repetitions = 0;
    CullingReport culling;
};

struct RunTimes {
    double wall = 0, shading = 0, binning = 0;
};

RunTimes run_once(ClShader& shader, const GBuffer& g, const ShadingInputs& inputs, ShadedImage& image) {
    const auto start = Clock::now();
    shader.shade(g, inputs, kRequest, image);
    RunTimes t;
    t.wall = seconds_since(start);
    t.shading = shader.last_kernel_seconds();
    t.binning = shader.last_culling().tried ? shader.last_culling().binning_seconds : 0.0;
    return t;
}

class ManyLightsRunner {
public:
    ManyLightsRunner(ClRuntime& runtime, const ManyLightsSettings& settings,
                     const std::function<void(const ManyLightsRow&)>& sink, ProgressLine* progress)
        : runtime_(runtime), settings_(settings), sink_(sink), progress_(progress) {}

    void sweep(const ManyLightScene& scene) {
        std::vector<MethodSpec> specs = {{"dense", NAN, LightCulling::off}};
        std::vector<double> budgets = settings_.budgets;
        std::sort(budgets.rbegin(), budgets.rend());  // the largest first: the cheapest
        for (double e : budgets) specs.push_back({"culled", e, LightCulling::always, CullingBinning::device});
        // The binning on the host in double, at one budget: which of the two binnings wins.
        if (settings_.host_binning_budget >= 0)
            specs.push_back({"culled-host", settings_.host_binning_budget, LightCulling::always, CullingBinning::host});
        std::map<std::size_t, MethodState> states;
        double reference_rate = 0;
        for (int lights : settings_.lights) {
            measure_point(scene, "many-lights", "point", lights, scene.inputs(lights), specs, states, reference_rate,
                          settings_.min_repetitions, settings_.max_repetitions);
        }
    }

    void fallback(const ManyLightScene& scene) {
        const std::vector<MethodSpec> specs = {{"dense", NAN, LightCulling::off},
                                               {"automatic", 1.0 / 510.0, LightCulling::automatic}};
        for (bool directional : {true, false}) {
            std::map<std::size_t, MethodState> states;
            double reference_rate = 0;
            const int n = settings_.fallback_lights;
            measure_point(scene, "fallback", directional ? "directional" : "point", n,
                          scene.fallback_inputs(n, directional), specs, states, reference_rate,
                          settings_.fallback_repetitions, settings_.fallback_repetitions);
        }
    }

private:
    void measure_point(const ManyLightScene& scene, const std::string& part, const std::string& kind, int lights,
                       const ShadingInputs& inputs, const std::vector<MethodSpec>& specs,
                       std::map<std::size_t, MethodState>& states, double& reference_rate, int min_repetitions,
                       int max_repetitions) {
        const GBuffer& g = scene.gbuffer();
        const std::size_t pixels = g.pixel_count();
        CeilingOptions check;
        check.repetitions = 3;
        check.fma_iterations = 2048;
        const double fma_now = measure_fma_peak(runtime_, check).rate;

        // The double reference on a sample of pixels sized to its budget.
        const PixelSampler sampler(g, kBenchSeed);
        ReferenceShader reference;
        ShadedImage reference_image;
        if (reference_rate == 0) {
            const PixelSample probe = sampler.sample(64);
            const auto start = Clock::now();
            reference.shade(probe.gbuffer, inputs, kRequest, reference_image);
            reference_rate = double(probe.indices.size()) * lights / std::max(seconds_since(start), 1e-9);
        }
        const std::size_t wanted = std::size_t(std::clamp(settings_.reference_budget_seconds * reference_rate / lights,
                                                          64.0, 65536.0));
        const PixelSample sample = sampler.sample(wanted);
        {
            const auto start = Clock::now();
            reference.shade(sample.gbuffer, inputs, kRequest, reference_image);
            reference_rate = double(sample.indices.size()) * lights / std::max(seconds_since(start), 1e-9);
        }

        std::vector<ManyLightsRow> rows;
        std::vector<Active> active;
        active.reserve(specs.size());
        double larger_budget_over = 0;  // a larger budget's run at this L that went over the limit
        for (std::size_t k = 0; k < specs.size(); ++k) {
            const MethodSpec& spec = specs[k];
            MethodState& state = states[k];
            ManyLightsRow row = base_row(scene, part, kind, lights, spec, fma_now);
            if (state.skipped_because.empty() && spec.method == "culled" && larger_budget_over > 0)
                state.skipped_because = "not run: from L = " + std::to_string(lights) + " a larger budget took " +
                                        seconds_text(larger_budget_over) + " a run, over the limit of " +
                                        seconds_text(settings_.run_limit_seconds) +
                                        ", and a smaller budget keeps at least as many lights";
            const double predicted =
                state.last_lights > 0 ? state.last_wall * double(lights) / double(state.last_lights) : 0.0;
            if (state.skipped_because.empty() && predicted > settings_.run_limit_seconds)
                state.skipped_because = "not run: from L = " + std::to_string(lights) +
                                        " a run was predicted (linear in L from L = " +
                                        std::to_string(state.last_lights) + ") to take " + seconds_text(predicted) +
                                        ", over the limit of " + seconds_text(settings_.run_limit_seconds);
            if (!state.skipped_because.empty()) {
                row.note = state.skipped_because;
                rows.push_back(row);
                continue;
            }
            if (!state.shader) {
                ClShaderOptions options;
                options.variant = KernelVariant::exact;
                options.culling = spec.culling;
                options.error_budget = std::isnan(spec.budget) ? 0.0 : spec.budget;
                options.binning = spec.binning;
                state.shader = std::make_unique<ClShader>(runtime_, options);
            }
            Active a{&spec, &state, {}, {}, predicted, false, 0, {}};
            // A warm-up where it is cheap (and on a first point, which builds the program).
            if (predicted == 0 || predicted <= settings_.run_limit_seconds / 10) {
                a.round_estimate = run_once(*state.shader, g, inputs, a.image).wall;
                a.warmed_up = true;
                if (spec.method == "culled" && a.round_estimate > settings_.run_limit_seconds)
                    larger_budget_over = a.round_estimate;
            }
            active.push_back(std::move(a));
            rows.push_back(row);
        }

        // Each method's repetitions: an equal share of the point budget, at least min_repetitions
        // where three runs fit the run limit's triple, one otherwise; rounds run every method
        // that still has repetitions to do.
        int rounds = 0;
        for (Active& a : active) {
            const double share = settings_.point_budget_seconds / double(active.size());
            const double t = std::max(a.round_estimate, 1e-9);
            a.repetitions = std::clamp(int(share / t), 1, max_repetitions);
            if (a.repetitions < min_repetitions && min_repetitions * t <= 3 * settings_.run_limit_seconds)
                a.repetitions = min_repetitions;
            rounds = std::max(rounds, a.repetitions);
        }
        for (int r = 0; r < rounds; ++r)
            for (Active& a : active) {
                if (r >= a.repetitions) continue;
                const RunTimes t = run_once(*a.state->shader, g, inputs, a.image);
                a.samples.wall.push_back(t.wall);
                a.samples.shading.push_back(t.shading);
                a.samples.binning.push_back(t.binning);
                a.samples.total.push_back(t.binning + t.shading);
            }

        // The dense kernel's times and image in these rounds, or extrapolated from its last L.
        const Active* dense = nullptr;
        for (const Active& a : active)
            if (a.spec->method == "dense") dense = &a;
        double dense_shading = NAN, dense_total = NAN, dense_wall = NAN;
        bool extrapolated = false;
        if (dense) {
            dense_shading = summarize(dense->samples.shading).median;
            dense_total = summarize(dense->samples.total).median;
            dense_wall = summarize(dense->samples.wall).median;
        } else if (states[0].last_lights > 0) {
            const double scale = double(lights) / double(states[0].last_lights);
            dense_shading = states[0].last_shading * scale;
            dense_total = states[0].last_total * scale;
            extrapolated = true;
        }

        for (ManyLightsRow& row : rows) {
            Active* a = nullptr;
            for (Active& candidate : active)
                if (candidate.spec->method == row.method &&
                    (std::isnan(candidate.spec->budget) ? std::isnan(row.error_budget)
                                                        : candidate.spec->budget == row.error_budget))
                    a = &candidate;
            row.dense_shading_s = dense_shading;
            row.dense_total_s = dense_total;
            row.dense_extrapolated = extrapolated;
            if (!a) continue;
            const Summary shading = summarize(a->samples.shading);
            row.repetitions = int(shading.count);
            row.shading_s = shading.median;
            row.shading_s_min = shading.min;
            row.shading_s_max = shading.max;
            row.binning_s = summarize(a->samples.binning).median;
            row.total_s = summarize(a->samples.total).median;
            row.wall_s = summarize(a->samples.wall).median;
            row.shading_ratio = row.shading_s / dense_shading;
            row.total_ratio = row.total_s / dense_total;
            if (dense) row.wall_ratio = row.wall_s / dense_wall;
            row.pixel_lights_per_s = double(pixels) * double(lights) / row.total_s;
            const CullingReport& c = a->state->shader->last_culling();
            row.tried = c.tried;
            row.culled = c.culled;
            if (c.tried) {
                row.mean_kept = c.culled ? c.mean_kept : double(lights);
                row.mean_kept_fraction = c.culled ? c.mean_kept_fraction : 1.0;
                row.largest_dropped_bound = c.largest_dropped_bound;
            } else if (row.method == "dense") {
                row.mean_kept = double(lights);
                row.mean_kept_fraction = 1.0;
            }
            if (dense && a != dense) row.max_error_vs_dense = largest_color_difference(a->image, dense->image);
            row.max_error_vs_reference =
                measure_accuracy(gather_pixels(a->image, sample.indices), reference_image, sample.gbuffer).max_abs_error;
            row.reference_pixels = sample.indices.size();
            row.note = "reference on a random sample of " + std::to_string(sample.indices.size()) + " pixels";
            if (!a->warmed_up) row.note += "; no warm-up (one run over a tenth of the run limit)";
            if (extrapolated) row.note += "; the dense times are L = " + std::to_string(states[0].last_lights) +
                                          "'s scaled by the L ratio, and no error against the dense image";
            if (!row.within_limit()) ++violations_;
            MethodState& state = *a->state;
            state.last_lights = lights;
            state.last_wall = row.wall_s;
            state.last_shading = row.shading_s;
            state.last_total = row.total_s;
        }
        // The dense row first, then the budgets from the smallest.
        std::stable_sort(rows.begin(), rows.end(), [](const ManyLightsRow& x, const ManyLightsRow& y) {
            const double a = std::isnan(x.error_budget) ? -1.0 : x.error_budget;
            const double b = std::isnan(y.error_budget) ? -1.0 : y.error_budget;
            return a < b;
        });
        for (const ManyLightsRow& row : rows) sink_(row);
        if (progress_)
            progress_->advance(planned_point_seconds(settings_, pixels, lights, part),
                               "many lights: " + scene.name() + " " + kind + " L=" + std::to_string(lights) + ", " +
                                   std::to_string(rounds) + " round" + (rounds > 1 ? "s" : ""));
    }

    ManyLightsRow base_row(const ManyLightScene& scene, const std::string& part, const std::string& kind, int lights,
                           const MethodSpec& spec, double fma_now) const {
        ManyLightsRow row;
        row.scene = scene.name();
        row.part = part;
        row.light_kind = kind;
        row.lights = lights;
        row.width = scene.gbuffer().width;
        row.height = scene.gbuffer().height;
        row.threads = settings_.opencl_threads;
        row.method = spec.method;
        row.error_budget = spec.budget;
        row.error_limit = (std::isnan(spec.budget) ? 0.0 : spec.budget) + kManyLightsTolerance;
        row.fma_peak_gflops_now = fma_now;
        return row;
    }

public:
    static double planned_point_seconds(const ManyLightsSettings& s, std::size_t pixels, int lights,
                                        const std::string& part) {
        // The dense kernel at about 3.4e9 pixel-lights/s, within the run limit, a few rounds.
        const double dense = std::min(s.run_limit_seconds, double(pixels) * lights / 3.4e9);
        const double rounds = part == "fallback" ? s.fallback_repetitions + 1 : 4;
        return std::min(s.point_budget_seconds + 2 * s.run_limit_seconds, rounds * 2.0 * dense) + 0.5;
    }
    int violations() const { return violations_; }

private:
    ClRuntime& runtime_;
    const ManyLightsSettings& settings_;
    const std::function<void(const ManyLightsRow&)>& sink_;
    ProgressLine* progress_;
    int violations_ = 0;
};

}  // namespace

double planned_many_lights_seconds(const ManyLightsSettings& settings) {
    const std::size_t pixels = std::size_t(settings.size.width) * settings.size.height;
    double total = 0;
    for (std::size_t s = 0; s < settings.scenes.size(); ++s)
        for (int l : settings.lights) total += ManyLightsRunner::planned_point_seconds(settings, pixels, l, "many-lights");
    if (settings.fallback)
        total += 2 * ManyLightsRunner::planned_point_seconds(settings, pixels, settings.fallback_lights, "fallback");
    return total;
}

ManyLightsSummary run_many_lights(ClRuntime& runtime, const ManyLightsSettings& settings,
                                  const std::filesystem::path& bunny_mesh,
                                  const std::function<void(const ManyLightsRow&)>& sink, ProgressLine* progress) {
    ManyLightsSummary summary;
    ManyLightsRunner runner(runtime, settings, sink, progress);
    std::unique_ptr<ManyLightScene> first;
    for (const std::string& name : settings.scenes) {
        std::unique_ptr<ManyLightScene> scene = ManyLightScene::make(name, settings.size, bunny_mesh);
        summary.header.emplace_back("scene." + name, scene->description());
        const double reach = light_reach_share(*scene, settings.reach_lights, 1.0 / 510.0, settings.reach_pixels);
        summary.header.emplace_back("reach_share." + name, format_number(reach));
        runner.sweep(*scene);
        if (!first) first = std::move(scene);
    }
    if (settings.fallback) {
        if (!first) first = ManyLightScene::make("floor", settings.size, bunny_mesh);
        runner.fallback(*first);
    }
    summary.violations = runner.violations();
    return summary;
}

}  // namespace phongcl::bench
