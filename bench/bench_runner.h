// Benchmarks, the runner: times every method at each point, within a budget, against the reference.
//
// One point is (scene, light kind, L, frame size, the scene's shininess). At each point the runner
//  1. shades a random sample of the frame's pixels with the double reference, its size chosen
//     so the reference keeps to its budget (bench/pixel_sample.h), and reports the reference's
//     time scaled to the whole frame;
//  2. for every other method: shades a small probe (which also builds the kernel program),
//     predicts a repetition's time from the method's previous point (cost linear in L) or
//     from the probe, skips the point when the repetitions would exceed the point budget
//     (and then every larger L of this sweep, which costs more), else warms up on the full
//     frame when that is cheap and picks 3 to 7 repetitions (fewer as they get dearer);
//  3. runs the repetitions round-robin, every method once per round, so that what else the
//     machine runs meanwhile (on a shared machine it comes and goes within seconds) falls on
//     all methods alike and the ratios at a point stay fair;
//  4. measures each method's last image against the reference on the sampled pixels.
#pragma once

#include "bench/bench_methods.h"
#include "bench/bench_options.h"
#include "bench/bench_scenes.h"
#include "bench/measurement.h"
#include "bench/progress.h"
#include "cl/runtime.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace phongcl::bench {

struct RunnerSettings {
    double point_budget_seconds = 9.0;
    double reference_budget_seconds = 0.6;
    int min_repetitions = 3;
    int max_repetitions = 7;
    bool full_warm_up = true;   // an untimed full-frame run before the repetitions of a cheap point
    int opencl_threads = 1;     // what the threads column says for the OpenCL methods
    int host_threads = 1;       // std::threads of the C++ loop
    std::size_t largest_reference_sample = 65536;
    std::size_t smallest_reference_sample = 512;
};

class BenchRunner {
public:
    using RowSink = std::function<void(const Measurement&)>;

    BenchRunner(ClRuntime& runtime, RunnerSettings settings, RowSink sink, ProgressLine* progress = nullptr);
    ~BenchRunner();
    BenchRunner(const BenchRunner&) = delete;
    BenchRunner& operator=(const BenchRunner&) = delete;

    // Every method of `methods` that applies to the scene, at each of `lights` in order, each
    // row marked with `part`. A part measures all its own points, even one another part has
    // measured too: the parts' charts then compare points taken within the same minutes.
    void run(const BenchScene& scene, LightKind kind, const std::vector<const Method*>& methods,
             const std::vector<int>& lights, const std::string& part);

    // The progress line's estimate of what a point costs, in seconds, from the method's
    // planning rate; run() advances the progress line by the same amounts.
    static double planned_seconds(const RunnerSettings& settings, const Method& method, std::size_t pixels,
                                  int lights);

    struct Shaders;

private:
    // The phases of one point, in the order measure_point() calls them (the list at the top).
    struct Sweep;         // one run(): the scene, its sampler, and what carries from one L to the next
    struct Point;         // one L of the sweep: its inputs and the FMA ceiling measured for it
    struct ReferenceRun;  // phase 1's sample, image and times
    struct Turn;          // phase 2's verdict for one method: the repetitions phase 3 runs
    struct Repetition;    // one timed full-frame run
    void measure_point(Sweep& sweep, int light_count);
    ReferenceRun time_reference_on_sample(Sweep& sweep, const Point& point);                 // 1.
    void report_reference(const Sweep& sweep, const Point& point, const Method& method,
                          const ReferenceRun& reference);
    std::optional<Turn> plan_repetitions(Sweep& sweep, const Point& point, const Method& method);  // 2.
    void run_rounds(const Sweep& sweep, const Point& point, std::vector<Turn>& turns);       // 3.
    void report_turn(Sweep& sweep, const Point& point, const ReferenceRun& reference, Turn& turn);  // 4.

    // One run of a method on the whole frame, into its own image, through the frame pipeline
    // (render/frame_pipeline.h), so the benchmark times what the command line renders.
    Repetition run_once(const Sweep& sweep, const Point& point, const Method& method, Shader& shader,
                        ShadedImage& image);
    double probe_seconds(const Point& point, Shader& shader, const GBuffer& probe, const ShadeRequest& request);
    Measurement base_measurement(const Sweep& sweep, const Point& point, const Method& method) const;
    // Hands a row to the sink and advances the progress line.
    void report(const Sweep& sweep, const Point& point, const Measurement& m, const Method& method,
                const std::string& what);

    ClRuntime& runtime_;
    RunnerSettings settings_;
    RowSink sink_;
    ProgressLine* progress_;
    std::unique_ptr<Shaders> shaders_;
};

}  // namespace phongcl::bench
