// Benchmarks, the runner: probes, budgets, warm-up, repetitions and accuracy at each point.
#include "bench/bench_runner.h"

#include "bench/accuracy.h"
#include "bench/ceilings.h"
#include "bench/csv_writer.h"
#include "bench/pixel_sample.h"
#include "bench/statistics.h"
#include "gbuffer/shading_points.h"
#include "geometry/color_frame.h"
#include "geometry/rasterizer.h"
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
// Gouraud and flat light their points into float colors only, as render_scene does.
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

// As render_scene ends Gouraud and flat shading: the interpolated colors held to [0,1] (an
// interpolation can round a hair past 1) and quantized as every shader quantizes.
void image_from_colors(const ColorFrame& frame, ShadedImage& image) {
    image.allocate(frame.width, frame.height, kFrameRequest);
    for (std::size_t i = 0; i < frame.pixel_count(); ++i) {
        const float r = std::clamp(frame.red[i], 0.0f, 1.0f);
        const float g = std::clamp(frame.green[i], 0.0f, 1.0f);
        const float b = std::clamp(frame.blue[i], 0.0f, 1.0f);
        image.red[i] = r;
        image.green[i] = g;
        image.blue[i] = b;
        image.rgba8[i] = pack_rgba8(r, g, b);
    }
}

std::string seconds_text(double seconds) {
    char text[32];
    std::snprintf(text, sizeof text, seconds < 0.1 ? "%.2g s" : "%.3g s", seconds);
    return text;
}

// One timed run of a method.
struct Repetition {
    double wall = 0;                 // what the budget counts
    double shade = 0;                // kernel time (OpenCL) or the shade() call's wall time (host)
    std::optional<double> frame;     // geometry + rasterization + shading, on a scene with a mesh
};

}  // namespace

struct BenchRunner::Shaders {
    std::map<std::string, std::unique_ptr<Shader>> by_method;
    Rasterizer rasterizer;
    GBuffer frame_gbuffer;
    std::map<std::string, ShadedImage> images;  // each method's last full frame, for its accuracy
    ShadedImage probe_image;
    ShadedImage point_colors;
    ColorFrame colors;

    Shader& of(const Method& method, ClRuntime& runtime, int host_threads) {
        std::unique_ptr<Shader>& shader = by_method[method.name];
        if (!shader) shader = method.make_shader(runtime, host_threads);
        return *shader;
    }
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
    const std::size_t pixels = scene.pixel_count();
    const PixelSampler sampler(scene.gbuffer(), kBenchSeed);

    // The points Gouraud and flat light do not change from frame to frame; the probes use them.
    std::optional<VertexShadingPoints> vertices;
    std::optional<FaceShadingPoints> faces;
    if (scene.has_mesh()) {
        const ViewGeometry view = scene.view();
        vertices = pack_vertex_points(view);
        faces = pack_face_points(view);
    }

    struct SweepState {
        std::string skipped_because;  // set once a point was over the budget: every larger L is too
        double last_wall = 0;
        int last_lights = 0;
    };
    std::map<std::string, SweepState> states;
    double reference_rate = 0;  // pixel-lights per second, from the last reference run
    std::string reference_skipped_because;

    for (const int light_count : lights) {
        const ShadingInputs inputs = scene.inputs(kind, light_count);
        double fma_now = std::numeric_limits<double>::quiet_NaN();  // measured below, once per point
        auto base_measurement = [&](const Method& method) {
            Measurement m;
            m.scene = scene.name();
            m.method = method.name;
            m.light_kind = to_string(kind);
            m.lights = light_count;
            m.width = scene.width();
            m.height = scene.height();
            m.threads = method.kind == MethodKind::reference ? 1
                        : method.runs_on_opencl               ? settings_.opencl_threads
                                                              : settings_.host_threads;
            m.part = part;
            m.shininess = scene.shininess();
            m.fma_peak_gflops_now = fma_now;
            return m;
        };
        auto report = [&](const Measurement& m, const Method& method, const std::string& what) {
            sink_(m);
            if (progress_)
                progress_->advance(planned_seconds(settings_, method, pixels, light_count),
                                   scene.name() + " " + to_string(kind) + " L=" + std::to_string(light_count) +
                                       " q=" + format_number(scene.shininess()) + " " + method.name + ": " + what);
        };

        std::vector<const Method*> pending;
        for (const Method* method : methods)
            if (!method->needs_mesh() || scene.has_mesh()) pending.push_back(method);
        if (pending.empty()) continue;

        // What the machine can do this minute: a short run of the FMA ceiling kernel (about 10 ms).
        CeilingOptions check;
        check.repetitions = 3;
        check.fma_iterations = 2048;
        fma_now = measure_fma_peak(runtime_, check).rate;

        // 1. The reference on a sample of pixels sized to its budget.
        std::optional<PixelSample> sample;
        ShadedImage reference_image;
        std::vector<double> reference_seconds;
        if (reference_skipped_because.empty()) {
            ReferenceShader reference;
            if (reference_rate == 0) {
                const PixelSample probe = sampler.sample(64);
                const auto start = Clock::now();
                reference.shade(probe.gbuffer, inputs, kFrameRequest, reference_image);
                reference_rate = double(probe.indices.size()) * light_count / std::max(seconds_since(start), 1e-9);
            }
            const double per_run = settings_.reference_budget_seconds / 3;
            const double wanted = per_run * reference_rate / light_count;
            const std::size_t n = std::min(
                pixels, std::size_t(std::clamp(wanted, double(settings_.smallest_reference_sample),
                                               double(settings_.largest_reference_sample))));
            const double predicted = double(n) * light_count / reference_rate;
            if (predicted > 3 * settings_.reference_budget_seconds) {
                reference_skipped_because = "not measured: the reference's smallest sample (" + std::to_string(n) +
                                            " pixels) was predicted to take " + seconds_text(predicted) +
                                            " at L = " + std::to_string(light_count) + ", over 3× its budget of " +
                                            seconds_text(settings_.reference_budget_seconds) +
                                            "; no accuracy from here on";
            } else {
                sample = sampler.sample(n);
                // Three runs for a median when they are cheap; one when its sample is at its smallest.
                const int runs = predicted > per_run * 1.5
                                     ? 1
                                     : std::clamp(3, settings_.min_repetitions, settings_.max_repetitions);
                for (int run = 0; run < runs; ++run) {
                    const auto start = Clock::now();
                    reference.shade(sample->gbuffer, inputs, kFrameRequest, reference_image);
                    reference_seconds.push_back(seconds_since(start));
                }
                reference_rate = double(n) * light_count / summarize(reference_seconds).median;
            }
        }

        // One timed run of a method on the whole frame, into its own image.
        auto run_once = [&](const Method& method, Shader& shader, ShadedImage& image) {
            Repetition rep;
            const auto start = Clock::now();
            if (method.kind == MethodKind::per_pixel) {
                const GBuffer* gbuffer = &scene.gbuffer();
                if (scene.has_mesh()) {
                    shaders_->rasterizer.draw_gbuffer(scene.view(), shaders_->frame_gbuffer);
                    gbuffer = &shaders_->frame_gbuffer;
                }
                const auto shade_start = Clock::now();
                shader.shade(*gbuffer, inputs, kFrameRequest, image);
                rep.shade = shade_seconds(shader, seconds_since(shade_start));
            } else {
                const ViewGeometry view = scene.view();
                if (method.kind == MethodKind::per_vertex) {
                    const VertexShadingPoints frame_vertices = pack_vertex_points(view);
                    shader.shade(frame_vertices.points, inputs, kPointColors, shaders_->point_colors);
                    rep.shade = shade_seconds(shader, 0.0);
                    shaders_->rasterizer.draw_vertex_colors(view, frame_vertices, shaders_->point_colors,
                                                            scene.background(), shaders_->colors);
                } else {
                    const FaceShadingPoints frame_faces = pack_face_points(view);
                    shader.shade(frame_faces.points, inputs, kPointColors, shaders_->point_colors);
                    rep.shade = shade_seconds(shader, 0.0);
                    shaders_->rasterizer.draw_face_colors(view, frame_faces, shaders_->point_colors,
                                                          scene.background(), shaders_->colors);
                }
                image_from_colors(shaders_->colors, image);
            }
            rep.wall = seconds_since(start);
            if (scene.has_mesh()) rep.frame = rep.wall;
            return rep;
        };

        // The fastest of two probe runs after one that builds the program (its build time is
        // not in kernel time, but a host loop's first run may wait for its threads to start).
        auto probe_seconds = [&](Shader& shader, const GBuffer& probe, const ShadeRequest& request) {
            double fastest = std::numeric_limits<double>::infinity();
            for (int run = 0; run < 3; ++run) {
                const auto start = Clock::now();
                shader.shade(probe, inputs, request, shaders_->probe_image);
                const double t = shade_seconds(shader, seconds_since(start));
                if (run > 0) fastest = std::min(fastest, t);
            }
            return fastest;
        };

        // 2. Each method's probe, prediction, budget and warm-up.
        struct Turn {
            const Method* method;
            Shader* shader;
            Measurement measurement;
            int repetitions = 0;
            std::vector<double> wall, shade, frame;
        };
        std::vector<Turn> turns;
        for (const Method* method_pointer : pending) {
            const Method& method = *method_pointer;
            Measurement m = base_measurement(method);

            if (method.kind == MethodKind::reference) {
                if (!sample) {
                    m.note = reference_skipped_because;
                    report(m, method, "skipped");
                    continue;
                }
                const double scale = double(pixels) / double(sample->indices.size());
                std::vector<double> scaled;
                for (double s : reference_seconds) scaled.push_back(s * scale);
                m.shade_seconds = summarize(scaled);
                char note[200];
                std::snprintf(note, sizeof note,
                              "one thread; timed on a random sample of %zu of the %zu pixels and scaled by %.4g",
                              sample->indices.size(), pixels, scale);
                m.note = note;
                report(m, method, seconds_text(m.shade_seconds.median) + " (scaled)");
                continue;
            }

            SweepState& state = states[method.name];
            const double budget = settings_.point_budget_seconds * method.budget_share;
            if (!state.skipped_because.empty()) {
                m.note = state.skipped_because;
                report(m, method, "skipped");
                continue;
            }

            Shader& shader = shaders_->of(method, runtime_, settings_.host_threads);
            const GBuffer* points = method.kind == MethodKind::per_vertex ? &vertices->points
                                    : method.kind == MethodKind::per_face ? &faces->points
                                                                          : nullptr;
            std::string predicted_from;
            auto probe_prediction = [&] {
                if (points) {
                    const GBuffer probe = row_prefix(*points, probe_pixels(light_count, points->pixel_count()));
                    predicted_from = "a probe of " + std::to_string(probe.pixel_count()) + " points";
                    return probe_seconds(shader, probe, kPointColors) * double(points->pixel_count()) /
                           double(probe.pixel_count());
                }
                const PixelSample probe = sampler.sample(probe_pixels(light_count, pixels));
                predicted_from = "a probe of " + std::to_string(probe.indices.size()) + " pixels";
                return probe_seconds(shader, probe.gbuffer, kFrameRequest) * double(pixels) /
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
                state.skipped_because = "not measured: from L = " + std::to_string(light_count) + " a repetition " +
                                        from + " " + seconds_text(repetition_seconds) + ", so " +
                                        std::to_string(settings_.min_repetitions) +
                                        " repetitions exceed the point budget of " + seconds_text(budget);
                m.note = state.skipped_because;
                report(m, method, "over budget");
                return true;
            };
            if (over_budget(predicted, "was predicted from " + predicted_from + " to take")) continue;

            // The probe built the program; a full-frame warm-up is for the cheap points, where a
            // first run's page faults and cold caches would weigh on the median.
            double repetition_seconds = predicted;
            if (settings_.full_warm_up && predicted <= budget / 20) {
                repetition_seconds = run_once(method, shader, shaders_->images[method.name]).wall;
                if (over_budget(repetition_seconds, "took in the warm-up")) continue;
            }
            // Cheap points get more repetitions (a steadier median), dear ones the minimum.
            const int repetitions = std::clamp(int(0.3 * budget / std::max(repetition_seconds, 1e-9)),
                                               settings_.min_repetitions, settings_.max_repetitions);
            turns.push_back({&method, &shader, m, repetitions, {}, {}, {}});
        }

        // 3. The repetitions, round-robin: each round runs every method once, so a change in
        // what else the machine runs falls on all of them alike and the ratios stay fair.
        int rounds = 0;
        for (const Turn& t : turns) rounds = std::max(rounds, t.repetitions);
        for (int round = 0; round < rounds; ++round)
            for (Turn& t : turns) {
                if (round >= t.repetitions) continue;
                const Repetition rep = run_once(*t.method, *t.shader, shaders_->images[t.method->name]);
                t.wall.push_back(rep.wall);
                t.shade.push_back(rep.shade);
                if (rep.frame) t.frame.push_back(*rep.frame);
            }

        // 4. The results, and each method's accuracy on the reference's sample.
        for (Turn& t : turns) {
            const Method& method = *t.method;
            Measurement& m = t.measurement;
            m.shade_seconds = summarize(t.shade);
            if (!t.frame.empty()) m.frame_seconds = summarize(t.frame);
            if (sample) {
                m.accuracy = measure_accuracy(gather_pixels(shaders_->images[method.name], sample->indices),
                                              reference_image, sample->gbuffer);
                m.note = "accuracy on the covered pixels of a random sample of " +
                         std::to_string(sample->indices.size()) + " pixels";
            } else {
                m.note = "no accuracy: " + reference_skipped_because.substr(reference_skipped_because.find(':') + 2);
            }
            if (method.needs_mesh()) {
                const std::size_t n = method.kind == MethodKind::per_vertex ? vertices->points.pixel_count()
                                                                            : faces->points.pixel_count();
                m.note += "; shade_s lights " + std::to_string(n) +
                          (method.kind == MethodKind::per_vertex ? " vertices" : " faces") +
                          ", pixel_lights_per_s counts the frame's pixels";
            }
            SweepState& state = states[method.name];
            state.last_wall = summarize(t.wall).median;
            state.last_lights = light_count;
            report(m, method, seconds_text(m.shade_seconds.median));
        }
    }
}

}  // namespace phongcl::bench
