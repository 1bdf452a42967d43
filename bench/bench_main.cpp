// Benchmarks, the benchmark program: ceilings, then every method against L, frame size and threads.
//
// usage: phongcl_bench [--quick] [--methods A,B] [--lights K] [--size WxH] ... (see --help)
// Writes OUT/results.csv (every measurement, the machine and its ceilings in the header) and
// runs bench/plot.py to draw the charts into OUT. The only place of the benchmark that prints,
// catches and picks exit codes: 0 done, 1 a measurement or the charts failed, 2 bad usage or
// input, 3 the OpenCL device failed.
#include "bench/bench_methods.h"
#include "bench/bench_options.h"
#include "bench/bench_runner.h"
#include "bench/bench_scenes.h"
#include "bench/ceilings.h"
#include "bench/csv_writer.h"
#include "bench/frames.h"
#include "bench/kernel_costs.h"
#include "bench/machine.h"
#include "bench/many_lights.h"
#include "bench/stability.h"
#include "bench/measurement.h"
#include "bench/progress.h"
#include "bench/thread_child.h"
#include "cli/cli.h"
#include "errors.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace {

using namespace phongcl;
using namespace phongcl::bench;
namespace fs = std::filesystem;

constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitDevice = 3;

std::string size_text(FrameSize size) { return std::to_string(size.width) + "x" + std::to_string(size.height); }

// The 1-, 5- and 15-minute load averages: how busy the machine was around the measurements.
std::string load_average() {
    std::ifstream in("/proc/loadavg");
    double one = 0, five = 0, fifteen = 0;
    if (!(in >> one >> five >> fifteen)) return "unknown";
    char text[64];
    std::snprintf(text, sizeof text, "%.2f %.2f %.2f", one, five, fifteen);
    return text;
}

// One call of BenchRunner::run, planned ahead so the progress line knows the whole run.
struct Job {
    std::string scene;
    FrameSize size;
    LightKind kind;
    std::vector<const Method*> methods;
    std::vector<int> lights;
    BenchPart part;
    double shininess = kBenchShininess;  // of the scene's one material
};

// Ends a results file written under `partial_path`: the run's closing entries, then the
// rename that makes it whole, so an interrupted run never leaves a file that looks finished.
// Returns the run's seconds.
double finish_results_file(CsvWriter& csv, std::ofstream& file, std::chrono::steady_clock::time_point start,
                           const fs::path& partial_path, const fs::path& csv_path) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    csv.write_entry("load_average_end", load_average());
    csv.write_entry("run_seconds", format_number(elapsed));
    file.close();
    if (!file) throw std::runtime_error("cannot finish writing " + partial_path.string());
    fs::rename(partial_path, csv_path);
    return elapsed;
}

std::vector<const Method*> selected_methods(const BenchOptions& o) {
    std::vector<const Method*> methods;
    for (const Method& m : all_methods())
        if (o.methods.empty() || std::find(o.methods.begin(), o.methods.end(), m.name) != o.methods.end())
            methods.push_back(&m);
    return methods;
}

// The methods whose speed depends on the thread count: all but the one-thread reference and
// those that need a mesh (the threads part shades the synthetic frame).
std::vector<const Method*> parallel_methods(const std::vector<const Method*>& methods) {
    std::vector<const Method*> parallel;
    for (const Method* m : methods)
        if (m->kind == MethodKind::per_pixel) parallel.push_back(m);
    return parallel;
}

bool has_part(const BenchOptions& o, BenchPart part) {
    return std::find(o.parts.begin(), o.parts.end(), part) != o.parts.end();
}

std::vector<Job> plan_jobs(const BenchOptions& o, bool run_threads_part) {
    const std::vector<const Method*> methods = selected_methods(o);
    const LightKind scaling_kind = o.light_kinds.front();
    std::vector<Job> jobs;
    if (run_threads_part && !parallel_methods(methods).empty())
        jobs.push_back({"synthetic", o.size, scaling_kind, parallel_methods(methods), {o.scaling_lights},
                        BenchPart::threads});
    if (has_part(o, BenchPart::sweep))
        for (const std::string& scene : o.scenes)
            for (LightKind kind : o.light_kinds) jobs.push_back({scene, o.size, kind, methods, o.lights, BenchPart::sweep});
    // The shininess part: the per-pixel methods and the reference (Gouraud and flat need a
    // mesh) on the synthetic frame, one material of each q.
    if (has_part(o, BenchPart::shininess)) {
        std::vector<const Method*> per_pixel;
        for (const Method* m : methods)
            if (!m->needs_mesh()) per_pixel.push_back(m);
        if (!per_pixel.empty())
            for (double q : o.shininess)
                jobs.push_back({"synthetic", o.size, scaling_kind, per_pixel, {o.scaling_lights}, BenchPart::shininess,
                                q});
    }
    if (has_part(o, BenchPart::resolution)) {
        // The reference's time is its sample's, scaled: it says nothing about frame sizes.
        std::vector<const Method*> scaling;
        for (const Method* m : methods)
            if (m->kind != MethodKind::reference) scaling.push_back(m);
        if (!scaling.empty())
            for (const std::string& scene : o.scenes)
                for (FrameSize size : o.resolutions)
                    jobs.push_back({scene, size, scaling_kind, scaling, {o.scaling_lights}, BenchPart::resolution});
    }
    return jobs;
}

// The arguments that make the child measure the threads part as this run would, with fewer threads.
std::vector<std::string> child_arguments(const BenchOptions& o, int threads, const fs::path& folder,
                                         const std::string& csv_name) {
    std::vector<std::string> args;
    if (o.quick) args.push_back("--quick");
    std::string methods;
    for (const Method* m : parallel_methods(selected_methods(o))) methods += (methods.empty() ? "" : ",") + m->name;
    char budget[32], reference_budget[32];
    std::snprintf(budget, sizeof budget, "%g", o.point_budget_seconds);
    std::snprintf(reference_budget, sizeof reference_budget, "%g", o.reference_budget_seconds);
    const std::vector<std::string> rest = {
        "--child-threads", std::to_string(threads), "--parts", "threads", "--scenes", "synthetic",
        "--lights", to_string(o.light_kinds.front()), "--methods", methods, "--size", size_text(o.size),
        "--scaling-lights", std::to_string(o.scaling_lights), "--point-budget", budget,
        "--reference-budget", reference_budget, "--repetitions",
        std::to_string(o.min_repetitions) + "-" + std::to_string(o.max_repetitions), "--out", folder.string(),
        "--csv", csv_name, "--no-plot"};
    args.insert(args.end(), rest.begin(), rest.end());
    return args;
}

std::string header_value(const CsvContents& csv, const std::string& key) {
    for (const auto& [k, v] : csv.header)
        if (k == key) return v;
    return "";
}

class SceneCache {
public:
    explicit SceneCache(fs::path bunny_mesh) : bunny_mesh_(std::move(bunny_mesh)) {}

    // The bunny has the one shininess of bench_material(); the synthetic frame any.
    const BenchScene& get(const std::string& name, FrameSize size, double shininess = kBenchShininess) {
        std::unique_ptr<BenchScene>& scene = scenes_[key(name, size, shininess)];
        if (!scene)
            scene = name == "bunny" ? BenchScene::bunny(size, bunny_mesh_) : BenchScene::synthetic(size, shininess);
        return *scene;
    }
    // Frees a scene once no job needs it: a 3840×2160 G-buffer is 230 MB.
    void drop(const std::string& name, FrameSize size, double shininess) {
        scenes_.erase(key(name, size, shininess));
    }

private:
    using Key = std::tuple<std::string, int, int, double>;
    static Key key(const std::string& name, FrameSize size, double shininess) {
        return {name, size.width, size.height, shininess};
    }

    fs::path bunny_mesh_;
    std::map<Key, std::unique_ptr<BenchScene>> scenes_;
};

std::vector<std::pair<std::string, std::string>> run_header(const BenchOptions& o, ClRuntime& runtime,
                                                            const Ceilings& ceilings, const CsvContents* child,
                                                            const BenchScene* bunny, int opencl_threads,
                                                            int host_threads, const std::string& load_start) {
    auto header = header_entries(describe_machine(runtime, ceilings));
    auto add = [&header](const std::string& key, const std::string& value) { header.emplace_back(key, value); };
    for (LightKind kind : {LightKind::point, LightKind::directional, LightKind::spot})
        add(std::string("flops_per_pixel_light.") + to_string(kind), format_number(flops_per_pixel_light(kind)));
    add("bytes_per_pixel", format_number(kBytesPerPixel));
    if (child) {
        add("fma_peak_gflops_1_thread", header_value(*child, "fma_peak_gflops"));
        add("bandwidth_gbs_1_thread", header_value(*child, "bandwidth_gbs"));
    }
    add("threads_opencl", std::to_string(opencl_threads));
    add("threads_host", std::to_string(host_threads));
    add("load_average_start", load_start);
    add("seed", std::to_string(kBenchSeed));
    char budget[160];
    std::snprintf(budget, sizeof budget, "%g s per point; reference %g s per point; %d-%d repetitions%s",
                  o.point_budget_seconds, o.reference_budget_seconds, o.min_repetitions, o.max_repetitions,
                  o.quick ? " (--quick)" : "");
    add("budget", budget);
    add("scene.synthetic", "every pixel covered, surfaces 3 to 6 units away, normals toward the viewer; "
                           "one material (shininess 32, but in the shininess part); Phong, infinite viewer, "
                           "no depth cue");
    if (bunny) {
        char text[240];
        std::snprintf(text, sizeof text,
                      "Stanford bunny, %zu triangles, %zu vertices, back faces culled; covers %.1f%% of %dx%d; "
                      "the synthetic scene's material, lights and light model",
                      bunny->triangle_count(), bunny->vertex_count(),
                      100.0 * double(bunny->covered_pixels()) / double(bunny->pixel_count()), bunny->width(),
                      bunny->height());
        add("scene.bunny", text);
    }
    if (has_part(o, BenchPart::shininess)) {
        std::string values;
        for (double q : o.shininess) values += (values.empty() ? "" : ", ") + format_number(q);
        add("note.shininess", "the shininess part: the synthetic frame at " + size_text(o.size) + ", L = " +
                                  std::to_string(o.scaling_lights) + " " + to_string(o.light_kinds.front()) +
                                  " lights, its material's shininess q = " + values +
                                  " in turn; every other part's rows have q = 32");
    }
    add("note.shade_s", "OpenCL methods: kernel time from profiling events; cpp-loop and reference: "
                        "wall time of the shade call");
    add("note.frame_s", "scenes with a mesh: geometry + rasterization + shading + the image in host memory "
                        "(zero-copy buffers), wall time");
    add("note.pixel_lights_per_s", "frame pixels x L / median shade_s (Gouraud and flat light fewer points "
                                   "but are credited with the frame's pixels)");
    add("note.reference", "timed on a random sample of the frame's pixels and scaled to the frame; "
                          "the sample shrinks as L grows to keep to its budget");
    add("note.accuracy", "every method against the double reference on the sample's covered pixels "
                         "(accuracy_pixels); Gouraud and flat against the per-pixel reference");
    return header;
}

bool has_classic_part(const BenchOptions& o) {
    for (BenchPart p : {BenchPart::threads, BenchPart::sweep, BenchPart::shininess, BenchPart::resolution})
        if (has_part(o, p)) return true;
    return false;
}

// Draws a results file's charts into `out_dir` with bench/plot.py (its extra `options`
// appended); false, having said so, when the script failed.
bool plot_results(const fs::path& csv_path, const fs::path& out_dir, const std::string& options = "") {
    const std::string command = "'" + std::string(PHONGCL_PLOT_SCRIPT) + "' '" + csv_path.string() + "' --out '" +
                                out_dir.string() + "'" + options + " > /dev/null";
    const int status = std::system(command.c_str());
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return true;
    std::cerr << "phongcl_bench: bench/plot.py failed on " << csv_path << "\n";
    return false;
}

// The many-light part: OUT/many_lights.csv, its own columns (bench/many_lights.h), and its
// charts. 0, or kExitFailed when a row's error exceeded its limit or the charts failed.
int run_many_lights_part(const BenchOptions& o, ClRuntime& runtime, const Ceilings& ceilings,
                         const std::string& load_start, int opencl_threads) {
    const auto start = std::chrono::steady_clock::now();
    ManyLightsSettings settings;
    settings.size = o.size;
    settings.lights = o.many_lights;
    settings.run_limit_seconds = o.many_lights_run_limit_seconds;
    settings.point_budget_seconds = 4 * o.many_lights_run_limit_seconds;
    settings.min_repetitions = o.min_repetitions;
    settings.max_repetitions = o.max_repetitions;
    settings.fallback_repetitions = o.quick ? 1 : 7;
    settings.opencl_threads = opencl_threads;
    if (o.quick) {
        settings.reach_lights = 8;
        settings.reach_pixels = 1024;
    }
    const fs::path csv_path = o.out_dir / "many_lights.csv";
    const fs::path partial_path = o.out_dir / "many_lights.csv.partial";
    std::ofstream file(partial_path);
    if (!file) throw std::runtime_error("cannot write " + partial_path.string());
    auto header = header_entries(describe_machine(runtime, ceilings));
    header.emplace_back("threads_opencl", std::to_string(opencl_threads));
    header.emplace_back("load_average_start", load_start);
    header.emplace_back("seed", std::to_string(kBenchSeed));
    char text[300];
    std::snprintf(text, sizeof text,
                  "one run of a method over %g s predicted (linear in L) skips it from that L on; %d-%d "
                  "repetitions each, round-robin, an equal share of %g s a point; a warm-up where a run is under "
                  "a tenth of the limit%s",
                  settings.run_limit_seconds, settings.min_repetitions, settings.max_repetitions,
                  settings.point_budget_seconds, o.quick ? " (--quick)" : "");
    header.emplace_back("budget", text);
    header.emplace_back("note.methods", "dense: the exact kernel, culling off; culled: the exact kernel culling "
                                        "always within error_budget E; automatic: culling automatic at E (the "
                                        "fallback part)");
    header.emplace_back("note.times", "binning_s: bounds kernel + merge + culling (wall); shading_s: the shading "
                                      "kernel's device time; total_s: their sum per repetition; wall_s: the "
                                      "shade() call; *_ratio: this method's median over the dense kernel's of "
                                      "the same rounds; pixel_lights_per_s: frame pixels x L / total_s");
    header.emplace_back("note.errors", "max_error_vs_dense: every pixel's clamped colour against the dense image "
                                       "of the same point; max_error_vs_reference: the covered pixels of a random "
                                       "sample against the double reference; error_limit = E + 2^-12");
    CsvWriter csv(file, header, many_lights_columns());
    std::size_t rows = 0;
    ProgressLine progress(planned_many_lights_seconds(settings));
    std::cerr << "phongcl_bench: the many-light part\n";
    const ManyLightsSummary summary = run_many_lights(
        runtime, settings, fs::path(PHONGCL_SCENE_DIR) / "meshes" / "stanford-bunny.obj",
        [&](const ManyLightsRow& row) { csv.write_row(many_lights_row(row)), ++rows; }, &progress);
    progress.finish();
    for (const auto& [key, value] : summary.header) csv.write_entry(key, value);
    const double elapsed = finish_results_file(csv, file, start, partial_path, csv_path);
    std::fprintf(stderr, "phongcl_bench: %zu many-light rows in %s after %s\n", rows, csv_path.c_str(),
                 format_duration(elapsed).c_str());
    int status = 0;
    if (summary.violations > 0) {
        std::cerr << "phongcl_bench: " << summary.violations
                  << " many-light rows measured an error over E + 2^-12 (within_limit = 0)\n";
        status = kExitFailed;
    }
    if (o.plot && !plot_results(csv_path, o.out_dir)) return kExitFailed;
    return status;
}

// The stability part: OUT/stability.csv (bench/stability.h) and its charts. Every method on
// every case; 0, or kExitFailed when a method wrote NaN, Inf or a colour outside [0,1] (the
// engine promises it never does) or the charts failed.
int run_stability_part(const BenchOptions& o, ClRuntime& runtime, const Ceilings& ceilings,
                       const std::string& load_start, int opencl_threads) {
    const auto start = std::chrono::steady_clock::now();
    std::cerr << "phongcl_bench: the stability part\n";
    const std::vector<StabilityCase> cases = o.quick ? quick_stability_cases() : stability_cases();
    const fs::path csv_path = o.out_dir / "stability.csv";
    const fs::path partial_path = o.out_dir / "stability.csv.partial";
    std::ofstream file(partial_path);
    if (!file) throw std::runtime_error("cannot write " + partial_path.string());
    auto header = header_entries(describe_machine(runtime, ceilings));
    header.emplace_back("threads_opencl", std::to_string(opencl_threads));
    header.emplace_back("load_average_start", load_start);
    header.emplace_back("note.errors", "max_error, rms_error: the clamped, depth-cued colour against the double "
                                       "reference over the pixels both cover, [0,1] units (_lsb: times 255); "
                                       "max_relative_error: over max(reference, 1/255)");
    header.emplace_back("note.condition", "condition: the largest move of the double reference when every input "
                                          "float is moved one ulp in a random direction (the largest of several "
                                          "such perturbations); unexplained_error: the largest error beyond 8 x "
                                          "condition + 2^-16 (+ the culling budget)");
    header.emplace_back("note.verdict", "fails: NaN or Inf, fails: out of range, fails (unexplained error over "
                                        "half an 8-bit step), ill-conditioned (error over half a step, explained "
                                        "by the condition), ok; n/a: Gouraud and flat on a G-buffer case");
    CsvWriter csv(file, header, stability_columns());
    const std::vector<StabilityMethod>& methods = stability_methods();
    ProgressLine progress(double(cases.size()) * double(methods.size()) * 0.05);
    std::size_t rows = 0;
    int broken = 0;
    for (const StabilityCase& c : cases) {
        const StabilityReference reference = stability_reference(c);
        for (const StabilityMethod& method : methods) {
            const StabilityResult result = run_stability_method(runtime, c, method, reference);
            csv.write_row(stability_row(c, result)), ++rows;
            if (result.non_finite > 0 || result.out_of_range > 0) {
                std::cerr << "\nphongcl_bench: " << method.name << " on '" << c.name << "': " << result.verdict()
                          << "\n";
                ++broken;
            }
            progress.advance(0.05, c.name + ", " + method.name);
        }
        if (c.family == "scene far from the origin") {
            char key[64];
            std::snprintf(key, sizeof key, "eye_space_float_error.d%.0f", c.value);
            csv.write_entry(key, format_number(float_eye_space_error(c)));
        }
        if (c.family == "L lights of 1/L each") {
            const SummationStudy study = study_summation(c);
            const std::string key = "summation.l" + std::to_string(study.lights) + ".";
            csv.write_entry(key + "largest_sum", format_number(study.largest_sum));
            csv.write_entry(key + "plain_float_error", format_number(study.plain_float_error));
            csv.write_entry(key + "kahan_float_error", format_number(study.kahan_float_error));
            csv.write_entry(key + "pairwise_float_error", format_number(study.pairwise_float_error));
        }
    }
    progress.finish();
    // What each family's cases hold, for the docs' table (bench/stability_table.py).
    std::vector<std::string> described;
    for (const StabilityCase& c : cases) {
        if (std::find(described.begin(), described.end(), c.family) != described.end()) continue;
        described.push_back(c.family);
        csv.write_entry("family." + stability_key(c.family), c.description);
    }
    const double elapsed = finish_results_file(csv, file, start, partial_path, csv_path);
    std::fprintf(stderr, "phongcl_bench: %zu stability rows in %s after %s\n", rows, csv_path.c_str(),
                 format_duration(elapsed).c_str());
    int status = broken > 0 ? kExitFailed : 0;
    if (o.plot && !plot_results(csv_path, o.out_dir)) return kExitFailed;
    return status;
}

// The frame part: OUT/frames.csv (bench/frames.h) and its chart. 0, or kExitFailed when the
// chart failed.
int run_frames_part(const BenchOptions& o, ClRuntime& runtime, const Ceilings& ceilings,
                    const std::string& load_start, int opencl_threads) {
    const auto start = std::chrono::steady_clock::now();
    FramesSettings settings;
    settings.size = o.size;
    settings.lights = o.frame_lights;
    settings.frames = o.sequence_frames;
    if (o.quick) settings.repetitions = settings.png_repetitions = settings.process_runs = 1;
    settings.cli = PHONGCL_CLI_PATH;
    settings.scratch = fs::temp_directory_path() / ("phongcl-bench-frames-" + std::to_string(::getpid()));
    const fs::path csv_path = o.out_dir / "frames.csv";
    const fs::path partial_path = o.out_dir / "frames.csv.partial";
    std::ofstream file(partial_path);
    if (!file) throw std::runtime_error("cannot write " + partial_path.string());
    auto header = header_entries(describe_machine(runtime, ceilings));
    header.emplace_back("threads_opencl", std::to_string(opencl_threads));
    header.emplace_back("load_average_start", load_start);
    char text[300];
    std::snprintf(text, sizeof text,
                  "%d passes over the sequence without files after a 2-frame warm-up, %d PNG sequences, %d "
                  "processes after one warm-up, per light count%s",
                  settings.repetitions, settings.png_repetitions, settings.process_runs, o.quick ? " (--quick)" : "");
    header.emplace_back("budget", text);
    header.emplace_back("note.times",
                        "raster_ms: eye space + rasterization, shade_ms: the shader's call (wall), medians per "
                        "frame; encode_ms: the writer thread's PNG encode and write per frame; png_sequence_ms: "
                        "wall time per frame of the PNG sequence, encode overlapped (png_core_writers_ms: on "
                        "writer_threads writers); png_smallest_ms, png_fastest_ms: one frame's PNG alone at zlib "
                        "level 6 and 1; process_ms: one `phongcl "
                        "render` to PNG, start to exit (platform, kernel from the cache, mesh, one frame, file)");
    CsvWriter csv(file, header, frames_columns());
    std::cerr << "phongcl_bench: the frame part\n";
    ProgressLine progress(double(settings.lights.size()));
    const auto entries = run_frames(runtime, settings, fs::path(PHONGCL_SCENE_DIR) / "meshes" / "stanford-bunny.obj",
                                    [&](const FramesRow& row) {
                                        csv.write_row(frames_row(row));
                                        char label[160];
                                        std::snprintf(label, sizeof label,
                                                      "frames: L = %d, %.1f frames/s raster + shade, %.1f PNG, "
                                                      "process %.0f ms",
                                                      row.lights, row.raster_shade_fps, row.png_sequence_fps,
                                                      row.process_ms);
                                        progress.advance(1.0, label);
                                    });
    progress.finish();
    for (const auto& [key, value] : entries) csv.write_entry(key, value);
    const double elapsed = finish_results_file(csv, file, start, partial_path, csv_path);
    std::fprintf(stderr, "phongcl_bench: frame rows in %s after %s\n", csv_path.c_str(), format_duration(elapsed).c_str());
    if (o.plot && !plot_results(csv_path, o.out_dir)) return kExitFailed;
    return 0;
}

// The parts that write OUT/results.csv (threads, sweep, shininess, resolution): 0, or kExitFailed.
int run_classic_parts(const BenchOptions& o, ClRuntime& runtime, const Ceilings& ceilings,
                      const CeilingOptions& ceiling_options, const std::string& load_start, int opencl_threads,
                      int host_threads) {
    const auto start = std::chrono::steady_clock::now();
    const bool child_mode = o.child_threads > 0;
    // The threads part's fewer-thread half, first, in a child process of its own.
    const bool threads_part = has_part(o, BenchPart::threads);
    std::unique_ptr<CsvContents> child;
    if (threads_part && !child_mode && opencl_threads > 1 && !parallel_methods(selected_methods(o)).empty()) {
        std::cerr << "phongcl_bench: the threads part with 1 PoCL thread, in a child process\n";
        const std::string child_csv = ".results-1-thread.csv";
        child = std::make_unique<CsvContents>(
            run_thread_child(1, child_arguments(o, 1, o.out_dir, child_csv), o.out_dir / child_csv));
        fs::remove(o.out_dir / child_csv);
        if (child->columns != measurement_columns())
            throw std::runtime_error("the 1-thread run wrote other columns than this run");
    }

    SceneCache scenes(fs::path(PHONGCL_SCENE_DIR) / "meshes" / "stanford-bunny.obj");
    const bool with_bunny = std::find(o.scenes.begin(), o.scenes.end(), "bunny") != o.scenes.end();
    const BenchScene* bunny = with_bunny ? &scenes.get("bunny", o.size) : nullptr;

    // Written under a temporary name and renamed when complete, so a results.csv is never a
    // half run; an interrupted run leaves its finished rows in the .partial file.
    const fs::path csv_path = o.out_dir / o.csv_name;
    const fs::path partial_path = o.out_dir / (o.csv_name + ".partial");
    std::ofstream file(partial_path);
    if (!file) throw std::runtime_error("cannot write " + partial_path.string());
    CsvWriter csv(file, run_header(o, runtime, ceilings, child.get(), bunny, opencl_threads, host_threads, load_start),
                  measurement_columns());
    std::size_t rows = 0;
    if (child)
        for (const auto& row : child->rows) csv.write_row(row), ++rows;

    RunnerSettings settings;
    settings.point_budget_seconds = o.point_budget_seconds;
    settings.reference_budget_seconds = o.reference_budget_seconds;
    settings.min_repetitions = o.min_repetitions;
    settings.max_repetitions = o.max_repetitions;
    settings.full_warm_up = !o.quick;
    settings.opencl_threads = opencl_threads;
    settings.host_threads = host_threads;
    const std::vector<Job> jobs = plan_jobs(o, threads_part);
    double planned = 0;
    for (const Job& job : jobs)
        for (int lights : job.lights)
            for (const Method* m : job.methods)
                if (!m->needs_mesh() || job.scene == "bunny")
                    planned += BenchRunner::planned_seconds(settings, *m,
                                                            std::size_t(job.size.width) * job.size.height, lights);
    ProgressLine progress(planned);
    BenchRunner runner(
        runtime, settings, [&](const Measurement& m) { csv.write_row(measurement_row(m)), ++rows; }, &progress);
    for (std::size_t j = 0; j < jobs.size(); ++j) {
        const Job& job = jobs[j];
        runner.run(scenes.get(job.scene, job.size, job.shininess), job.kind, job.methods, job.lights,
                   to_string(job.part));
        const bool needed_later = std::any_of(jobs.begin() + std::ptrdiff_t(j) + 1, jobs.end(), [&](const Job& k) {
            return k.scene == job.scene && k.size.width == job.size.width && k.size.height == job.size.height &&
                   k.shininess == job.shininess;
        });
        if (!needed_later) scenes.drop(job.scene, job.size, job.shininess);
    }
    progress.finish();

    // The ceilings once more: a reading at the start that something else disturbed shows as
    // a lower one here (plot.py charts the higher).
    const Ceilings ceilings_end = measure_ceilings(runtime, ceiling_options);
    csv.write_entry("fma_peak_gflops_end", format_number(ceilings_end.fma.rate));
    csv.write_entry("bandwidth_gbs_end", format_number(ceilings_end.copy.rate));
    std::fprintf(stderr, "phongcl_bench: at the end, FMA peak %.0f GFLOP/s, copy bandwidth %.0f GB/s\n",
                 ceilings_end.fma.rate, ceilings_end.copy.rate);

    const double elapsed = finish_results_file(csv, file, start, partial_path, csv_path);
    std::fprintf(stderr, "phongcl_bench: %zu rows in %s after %s (load average %s at the start, %s at the end)\n",
                 rows, csv_path.c_str(), format_duration(elapsed).c_str(), load_start.c_str(), load_average().c_str());

    if (o.plot && !child_mode) {
        // Speed against accuracy at three light counts: the per-pixel setup dominating, balanced,
        // and the light loop dominating; every count would be a chart per L.
        if (!plot_results(csv_path, o.out_dir, " --error-lights 1,64,1024")) return kExitFailed;
        std::cerr << "phongcl_bench: charts in " << o.out_dir.string() << "\n";
    }
    return 0;
}

int run(const BenchOptions& o) {
    const std::string load_start = load_average();
    const bool child_mode = o.child_threads > 0;
    ClRuntime runtime;
    const int opencl_threads = child_mode ? o.child_threads : int(runtime.description().compute_units);
    const int host_threads = child_mode ? o.child_threads : std::max(1, int(std::thread::hardware_concurrency()));
    fs::create_directories(o.out_dir);

    std::cerr << "phongcl_bench: measuring the ceilings (" << opencl_threads << " PoCL thread"
              << (opencl_threads > 1 ? "s" : "") << ")\n";
    CeilingOptions ceiling_options;
    if (o.quick) {
        ceiling_options.repetitions = 2;
        ceiling_options.fma_iterations = 1024;
        ceiling_options.copy_bytes = 16u << 20;
    }
    const Ceilings ceilings = measure_ceilings(runtime, ceiling_options);
    std::fprintf(stderr, "phongcl_bench: FMA peak %.0f GFLOP/s, copy bandwidth %.0f GB/s\n", ceilings.fma.rate,
                 ceilings.copy.rate);

    int status = 0;
    if (has_classic_part(o))
        status = std::max(status, run_classic_parts(o, runtime, ceilings, ceiling_options, load_start, opencl_threads,
                                                    host_threads));
    if (has_part(o, BenchPart::many_lights) && !child_mode)
        status = std::max(status, run_many_lights_part(o, runtime, ceilings, load_start, opencl_threads));
    if (has_part(o, BenchPart::stability) && !child_mode)
        status = std::max(status, run_stability_part(o, runtime, ceilings, load_start, opencl_threads));
    if (has_part(o, BenchPart::frames) && !child_mode)
        status = std::max(status, run_frames_part(o, runtime, ceilings, load_start, opencl_threads));
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    BenchOptions options;
    try {
        options = parse_bench_options(std::vector<std::string>(argv + 1, argv + argc), PHONGCL_BENCH_RESULTS_DIR);
    } catch (const UsageError& e) {
        std::cerr << "phongcl_bench: " << e.what() << "\n";
        return kExitBadInput;
    }
    if (options.help) {
        std::cout << bench_usage();
        return 0;
    }
    if (options.list_methods) {
        for (const Method& m : all_methods()) std::cout << m.name << "\t" << m.description << "\n";
        return 0;
    }
    try {
        return run(options);
    } catch (const UsageError& e) {
        std::cerr << "\nphongcl_bench: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const InputError& e) {
        std::cerr << "\nphongcl_bench: " << e.what() << "\n";
        return kExitBadInput;
    } catch (const DeviceError& e) {
        std::cerr << "\nphongcl_bench: OpenCL: " << e.what() << "\n";
        return kExitDevice;
    } catch (const cl::Error& e) {
        std::cerr << "\nphongcl_bench: OpenCL: " << e.what() << " (error " << e.err() << ")\n";
        return kExitDevice;
    } catch (const std::exception& e) {
        std::cerr << "\nphongcl_bench: " << e.what() << "\n";
        return kExitFailed;
    }
}
