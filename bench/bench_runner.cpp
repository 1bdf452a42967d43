// Benchmarks, the runner: probes, budgets, warm-up, repetitions and accuracy at each point.
#include "bench/bench_runner.h"

#include "bench/accuracy.h"
#include "bench/ceilings.h"
#include "bench/csv_writer.h"
#include "bench/pixel_sample.h"
#include "bench/statistics.h"
#include "gbuffer/shading_points.h"
#include "render/frame_pipeline.h"
#include "shading/reference_shader.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>

namespace phongcl::bench {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// The frame's outputs: the float color for accuracy, the 8-bit image a PNG would get.
constexpr ShadeRequest kFrameRequest{true, false, true};
// Gouraud and flat light their points into float colors only, as the frame pipeline does.
constexpr ShadeRequest kPointColors{true, false, false};

// The probe that builds a method's program and predicts its cost: about 10⁷ pixel-lights,
// between 256 and 4096 pixels.
std::size_t probe_pixels(int lights, std::size_t available) {
    const double wanted = 1e7 / double(lights);
    return std::min(available, std::size_t(std::clamp(wanted, 256.0, 4096.0)));
}

// The first n points of a one-row G-buffer.
GBuffer row_prefix(const GBuffer& row, std::size_t n) {
    n = std::min(n, row.pixel_count());
    GBuffer g;
    g.width = int(n);
    g.height = 1;
    auto copy = [n](const auto& from, auto& to) { to.assign(from.begin(), from.begin() + std::ptrdiff_t(n)); };
    copy(row.pos_x, g.pos_x);
    copy(row.pos_y, g.pos_y);
    copy(row.pos_z, g.pos_z);
    copy(row.normal_x, g.normal_x);
    copy(row.normal_y, g.normal_y);
    copy(row.normal_z, g.normal_z);
    copy(row.material, g.material);
    return g;
}

// Where a benchmark method lights the frame, as the frame pipeline names it.
LightingRate lighting_rate_of(MethodKind kind) {
    switch (kind) {
    case MethodKind::per_vertex: return LightingRate::per_vertex;
    case MethodKind::per_face: return LightingRate::per_face;
    case MethodKind::per_pixel:
    case MethodKind::reference: break;
    }
    return LightingRate::per_pixel;
}

std::string seconds_text(double seconds) {
    char text[32];
    std::snprintf(text, sizeof text, seconds < 0.1 ? "%.2g s" : "%.3g s", seconds);
    return text;
}


}  // namespace

struct BenchRunner::Shaders {
    std::map<std::string, std::unique_ptr<Shader>> by_method;
    FramePipeline pipeline;                     // what every full-frame run goes through, as render_scene's do
    std::map<std::string, ShadedImage> images;  // each method's last full frame, for its accuracy
    ShadedImage probe_image;

    Shader& of(const Method& method, ClRuntime& runtime, int host_threads) {
        std::unique_ptr<Shader>& shader = by_method[method.name];
        if (!shader) shader = method.make_shader(runtime, host_threads);
        return *shader;
    }
};

struct BenchRunner::Sweep {
    const BenchScene& scene;
    LightKind kind;
    const std::vector<const Method*>& methods;
    const std::string& part;
    std::size_t pixels;
    PixelSampler sampler;
    // The points Gouraud and flat light do not change from frame to frame; the probes use them.
    std::optional<VertexShadingPoints> vertices;
    std::optional<FaceShadingPoints> faces;

    struct MethodState {
        std::string skipped_because;  // set once a point was over the budget: every larger L is too
        double last_wall = 0;
        int last_lights = 0;
    };
    std::map<std::string, MethodState> states;
    double reference_rate = 0;  // pixel-lights per second, from the last reference run
    std::string reference_skipped_because;
};

struct BenchRunner::Point {
    int light_count = 0;
    ShadingInputs inputs;
    double fma_now = std::numeric_limits<double>::quiet_NaN();  // the FMA ceiling, measured once per point
};

struct BenchRunner::ReferenceRun {
    std::optional<PixelSample> sample;  // empty when the reference was skipped
    ShadedImage image;
    std::vector<double> seconds;
};

struct BenchRunner::Turn {
    const Method* method;
    Shader* shader;
    Measurement measurement;
    int repetitions = 0;
    std::vector<double> wall, shade, frame;
};

struct BenchRunner::Repetition {
    double wall = 0;              // what the budget counts
    double shade = 0;             // kernel time (OpenCL) or the shade() call's wall time (host)
    std::optional<double> frame;  // geometry + rasterization + shading, on a scene with a mesh
};

BenchRunner::BenchRunner(ClRuntime& runtime, RunnerSettings settings, RowSink sink, ProgressLine* progress)
    : runtime_(runtime), settings_(settings), sink_(std::move(sink)), progress_(progress),
      shaders_(std::make_unique<Shaders>()) {}

BenchRunner::~BenchRunner() = default;

double BenchRunner::planned_seconds(const RunnerSettings& settings, const Method& method, std::size_t pixels,
                                    int lights) {
    if (method.kind == MethodKind::reference) return settings.reference_budget_seconds;
    const double repetitions = 1.0 + settings.min_repetitions;
    return std::min(settings.point_budget_seconds * method.budget_share,
                    repetitions * double(pixels) * double(lights) / method.planning_rate) + 0.01;
}

void BenchRunner::run(const BenchScene& scene, LightKind kind, const std::vector<const Method*>& methods,
                      const std::vector<int>& lights, const std::string& part) {
    Sweep sweep{scene, kind, methods, part, scene.pixel_count(), PixelSampler(scene.gbuffer(), kBenchSeed),
                std::nullopt, std::nullopt, {}, 0, {}};
    if (scene.has_mesh()) {
        const ViewGeometry view = scene.view();
        sweep.vertices = pack_vertex_points(view);
        sweep.faces = pack_face_points(view);
    }
    for (const int light_count : lights) measure_point(sweep, light_count);
}

void BenchRunner::measure_point(Sweep& sweep, int light_count) {
    std::vector<const Method*> pending;
    for (const Method* method : sweep.methods)
        if (!method->needs_mesh() || sweep.scene.has_mesh()) pending.push_back(method);
    if (pending.empty()) return;

    Point point;
    point.light_count = light_count;
    point.inputs = sweep.scene.inputs(sweep.kind, light_count);
    // What the machine can do this minute: a short run of the FMA ceiling kernel (about 10 ms).
    CeilingOptions check;
    check.repetitions = 3;
    check.fma_iterations = 2048;
    point.fma_now = measure_fma_peak(runtime_, check).rate;

    const ReferenceRun reference = time_reference_on_sample(sweep, point);               // 1.
    std::vector<Turn> turns;
    for (const Method* method : pending) {                                              // 2.
        if (method->kind == MethodKind::reference) {
            report_reference(sweep, point, *method, reference);
        } else if (std::optional<Turn> turn = plan_repetitions(sweep, point, *method)) {
            turns.push_back(std::move(*turn));
        }
    }
    run_rounds(sweep, point, turns);                                                    // 3.
    for (Turn& turn : turns) report_turn(sweep, point, reference, turn);                // 4.
}

Measurement BenchRunner::base_measurement(const Sweep& sweep, const Point& point, const Method& method) const {
    Measurement m;
    m.scene = sweep.scene.name();
    m.method = method.name;
    m.light_kind = to_string(sweep.kind);
    m.lights = point.light_count;
    m.width = sweep.scene.width();
    m.height = sweep.scene.height();
    m.threads = method.kind == MethodKind::reference ? 1
                : method.runs_on_opencl               ? settings_.opencl_threads
                                                      : settings_.host_threads;
    m.part = sweep.part;
    m.shininess = sweep.scene.shininess();
    m.fma_peak_gflops_now = point.fma_now;
    return m;
}

void BenchRunner::report(const Sweep& sweep, const Point& point, const Measurement& m, const Method& method,
                         const std::string& what) {
    sink_(m);
    if (progress_)
        progress_->advance(planned_seconds(settings_, method, sweep.pixels, point.light_count),
                           sweep.scene.name() + " " + to_string(sweep.kind) + " L=" + std::to_string(point.light_count) +
                               " q=" + format_number(sweep.scene.shininess()) + " " + method.name + ": " + what);
}

// 1. The reference on a sample of pixels sized to its budget.
BenchRunner::ReferenceRun BenchRunner::time_reference_on_sample(Sweep& sweep, const Point& point) {
    ReferenceRun run;
    if (!sweep.reference_skipped_because.empty()) return run;
    const int light_count = point.light_count;
    ReferenceShader reference;
    if (sweep.reference_rate == 0) {
        const PixelSample probe = sweep.sampler.sample(64);
        const auto start = Clock::now();
        reference.shade(probe.gbuffer, point.inputs, kFrameRequest, run.image);
        sweep.reference_rate = double(probe.indices.size()) * light_count / std::max(seconds_since(start), 1e-9);
    }
    const double per_run = settings_.reference_budget_seconds / 3;
    const double wanted = per_run * sweep.reference_rate / light_count;
    const std::size_t n =
        std::min(sweep.pixels, std::size_t(std::clamp(wanted, double(settings_.smallest_reference_sample),
                                                      double(settings_.largest_reference_sample))));
    const double predicted = double(n) * light_count / sweep.reference_rate;
    if (predicted > 3 * settings_.reference_budget_seconds) {
        sweep.reference_skipped_because = "not measured: the reference's smallest sample (" + std::to_string(n) +
                                          " pixels) was predicted to take " + seconds_text(predicted) +
                                          " at L = " + std::to_string(light_count) + ", over 3× its budget of " +
                                          seconds_text(settings_.reference_budget_seconds) +
                                          "; no accuracy from here on";
        return run;
    }
    run.sample = sweep.sampler.sample(n);
    // Three runs for a median when they are cheap; one when its sample is at its smallest.
    const int runs =
        predicted > per_run * 1.5 ? 1 : std::clamp(3, settings_.min_repetitions, settings_.max_repetitions);
    for (int r = 0; r < runs; ++r) {
        const auto start = Clock::now();
        reference.shade(run.sample->gbuffer, point.inputs, kFrameRequest, run.image);
        run.seconds.push_back(seconds_since(start));
    }
    sweep.reference_rate = double(n) * light_count / summarize(run.seconds).median;
    return run;
}

// The reference's row: its sampled times scaled to the whole frame.
void BenchRunner::report_reference(const Sweep& sweep, const Point& point, const Method& method,
                                   const ReferenceRun& reference) {
    Measurement m = base_measurement(sweep, point, method);
    if (!reference.sample) {
        m.note = sweep.reference_skipped_because;
        report(sweep, point, m, method, "skipped");
        return;
    }
    const double scale = double(sweep.pixels) / double(reference.sample->indices.size());
    std::vector<double> scaled;
    for (double s : reference.seconds) scaled.push_back(s * scale);
    m.shade_seconds = summarize(scaled);
    char note[200];
    std::snprintf(note, sizeof note, "one thread; timed on a random sample of %zu of the %zu pixels and scaled by %.4g",
                  reference.sample->indices.size(), sweep.pixels, scale);
    m.note = note;
    report(sweep, point, m, method, seconds_text(m.shade_seconds.median) + " (scaled)");
}

BenchRunner::Repetition BenchRunner::run_once(const Sweep& sweep, const Point& point, const Method& method,
                                              Shader& shader, ShadedImage& image) {
    FramePipeline& pipeline = shaders_->pipeline;
    Repetition rep;
    const auto start = Clock::now();
    if (sweep.scene.has_mesh())
        pipeline.render(sweep.scene.view(), lighting_rate_of(method.kind), shader, point.inputs, kFrameRequest, image);
    else  // a synthetic frame is its G-buffer: nothing to rasterize
        pipeline.shade_gbuffer(sweep.scene.gbuffer(), shader, point.inputs, kFrameRequest, image);
    rep.shade = shade_seconds(shader, pipeline.last_shade_seconds());
    rep.wall = seconds_since(start);
    if (sweep.scene.has_mesh()) rep.frame = rep.wall;
    return rep;
}

// The fastest of two probe runs after one that builds the program (its build time is not in
// kernel time, but a host loop's first run may wait for its threads to start).
double BenchRunner::probe_seconds(const Point& point, Shader& shader, const GBuffer& probe,
                                  const ShadeRequest& request) {
    double fastest = std::numeric_limits<double>::infinity();
    for (int run = 0; run < 3; ++run) {
        const auto start = Clock::now();
        shader.shade(probe, point.inputs, request, shaders_->probe_image);
        const double t = shade_seconds(shader, seconds_since(start));
        if (run > 0) fastest = std::min(fastest, t);
    }
    return fastest;
}

// 2. A method's probe, prediction, budget and warm-up: its repetitions, or nothing when the
// point is over its budget (the row saying so is reported here).
std::optional<BenchRunner::Turn> BenchRunner::plan_repetitions(Sweep& sweep, const Point& point,
                                                               const Method& method) {
    const int light_count = point.light_count;
    Measurement m = base_measurement(sweep, point, method);
    Sweep::MethodState& state = sweep.states[method.name];
    const double budget = settings_.point_budget_seconds * method.budget_share;
    if (!state.skipped_because.empty()) {
        m.note = state.skipped_because;
        report(sweep, point, m, method, "skipped");
        return std::nullopt;
    }

    Shader& shader = shaders_->of(method, runtime_, settings_.host_threads);
    const GBuffer* points = method.kind == MethodKind::per_vertex ? &sweep.vertices->points
                            : method.kind == MethodKind::per_face ? &sweep.faces->points
                                                                  : nullptr;
    std::string predicted_from;
    auto probe_prediction = [&] {
        if (points) {
            const GBuffer probe = row_prefix(*points, probe_pixels(light_count, points->pixel_count()));
            predicted_from = "a probe of " + std::to_string(probe.pixel_count()) + " points";
            return probe_seconds(point, shader, probe, kPointColors) * double(points->pixel_count()) /
                   double(probe.pixel_count());
        }
        const PixelSample probe = sweep.sampler.sample(probe_pixels(light_count, sweep.pixels));
        predicted_from = "a probe of " + std::to_string(probe.indices.size()) + " pixels";
        return probe_seconds(point, shader, probe.gbuffer, kFrameRequest) * double(sweep.pixels) /
               double(probe.indices.size());
    };
    double predicted = probe_prediction();
    // A probe run takes a millisecond or less, and on a shared machine one preemption of a
    // host loop's threads makes it look ten times dearer: before a first point is skipped
    // on a probe's word, a second probe is asked.
    if (state.last_lights == 0 && settings_.min_repetitions * predicted > budget)
        predicted = std::min(predicted, probe_prediction());
    if (state.last_lights > 0) {
        predicted = state.last_wall * double(light_count) / double(state.last_lights);
        predicted_from = "L = " + std::to_string(state.last_lights) + " (cost linear in L)";
    }
    auto over_budget = [&](double repetition_seconds, const std::string& from) {
        if (settings_.min_repetitions * repetition_seconds <= budget) return false;
        state.skipped_because = "not measured: from L = " + std::to_string(light_count) + " a repetition " + from +
                                " " + seconds_text(repetition_seconds) + ", so " +
                                std::to_string(settings_.min_repetitions) +
                                " repetitions exceed the point budget of " + seconds_text(budget);
        m.note = state.skipped_because;
        report(sweep, point, m, method, "over budget");
        return true;
    };
    if (over_budget(predicted, "was predicted from " + predicted_from + " to take")) return std::nullopt;

    // The probe built the program; a full-frame warm-up is for the cheap points, where a
    // first run's page faults and cold caches would weigh on the median.
    double repetition_seconds = predicted;
    if (settings_.full_warm_up && predicted <= budget / 20) {
        repetition_seconds = run_once(sweep, point, method, shader, shaders_->images[method.name]).wall;
        if (over_budget(repetition_seconds, "took in the warm-up")) return std::nullopt;
    }
    // Cheap points get more repetitions (a steadier median), dear ones the minimum.
    const int repetitions = std::clamp(int(0.3 * budget / std::max(repetition_seconds, 1e-9)),
                                       settings_.min_repetitions, settings_.max_repetitions);
    return Turn{&method, &shader, m, repetitions, {}, {}, {}};
}

// 3. The repetitions, round-robin: each round runs every method once, so a change in what
// else the machine runs falls on all of them alike and the ratios stay fair.
void BenchRunner::run_rounds(const Sweep& sweep, const Point& point, std::vector<Turn>& turns) {
    int rounds = 0;
    for (const Turn& t : turns) rounds = std::max(rounds, t.repetitions);
    for (int round = 0; round < rounds; ++round)
        for (Turn& t : turns) {
            if (round >= t.repetitions) continue;
            const Repetition rep = run_once(sweep, point, *t.method, *t.shader, shaders_->images[t.method->name]);
            t.wall.push_back(rep.wall);
            t.shade.push_back(rep.shade);
            if (rep.frame) t.frame.push_back(*rep.frame);
        }
}

// 4. A method's results, and its accuracy on the reference's sample.
void BenchRunner::report_turn(Sweep& sweep, const Point& point, const ReferenceRun& reference, Turn& turn) {
    const Method& method = *turn.method;
    Measurement& m = turn.measurement;
    m.shade_seconds = summarize(turn.shade);
    if (!turn.frame.empty()) m.frame_seconds = summarize(turn.frame);
    if (reference.sample) {
        m.accuracy = measure_accuracy(gather_pixels(shaders_->images[method.name], reference.sample->indices),
                                      reference.image, reference.sample->gbuffer);
        m.note = "accuracy on the covered pixels of a random sample of " +
                 std::to_string(reference.sample->indices.size()) + " pixels";
    } else {
        const std::string& why = sweep.reference_skipped_because;
        m.note = "no accuracy: " + why.substr(why.find(':') + 2);
    }
    if (method.needs_mesh()) {
        const std::size_t n = method.kind == MethodKind::per_vertex ? sweep.vertices->points.pixel_count()
                                                                    : sweep.faces->points.pixel_count();
        m.note += "; shade_s lights " + std::to_string(n) +
                  (method.kind == MethodKind::per_vertex ? " vertices" : " faces") +
                  ", pixel_lights_per_s counts the frame's pixels";
    }
    Sweep::MethodState& state = sweep.states[method.name];
    state.last_wall = summarize(turn.wall).median;
    state.last_lights = point.light_count;
    report(sweep, point, m, method, seconds_text(m.shade_seconds.median));
}

}  // namespace phongcl::bench
