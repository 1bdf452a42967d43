// Benchmarks, the benchmark program's command line: which parts, methods, lights and sizes to run.
#pragma once

#include "bench/synthetic.h"

#include <filesystem>
#include <string>
#include <vector>

namespace phongcl::bench {

struct FrameSize {
    int width = 0;
    int height = 0;
};

// The parts of one run, in the order they run: one PoCL thread against two first (it starts
// a child process), then the sweep over the number of lights, then the material's shininess,
// then the frame sizes; then the many-light part, the frame part and the stability part
// (bench/stability.h), each with a results file of its own.
enum class BenchPart { threads, sweep, shininess, resolution, many_lights, frames, stability };

const char* to_string(BenchPart part);

// The sweep's light counts: 1, 2, 4, … up to max_lights (and max_lights itself when it is no
// power of two). Throws UsageError when max_lights < 1.
std::vector<int> light_counts(int max_lights);

struct BenchOptions {
    bool help = false;
    bool list_methods = false;
    bool quick = false;
    std::vector<std::string> methods;    // empty: every method (see bench/bench_methods.h)
    std::vector<LightKind> light_kinds{LightKind::point, LightKind::directional, LightKind::spot};
    std::vector<std::string> scenes{"synthetic", "bunny"};
    std::vector<BenchPart> parts{BenchPart::threads, BenchPart::sweep, BenchPart::shininess, BenchPart::resolution,
                                 BenchPart::many_lights, BenchPart::frames, BenchPart::stability};
    FrameSize size{1920, 1080};                     // the sweep's frame
    std::vector<int> lights = light_counts(65536);  // the sweep's light counts
    // Lights of the scaling parts (resolution, threads): enough that every method's cost is
    // mostly its light loop, few enough that the slower methods still fit the budget.
    int scaling_lights = 64;
    std::vector<FrameSize> resolutions{{640, 480}, {1280, 720}, {1920, 1080}, {3840, 2160}};
    // The shininess part's exponents q, on the synthetic frame at `size` with `scaling_lights`
    // point lights: the exact kernel squares for whole q (dearer with log2 q, and on 1 − s
    // above 32) and takes the library pow otherwise, as for the 96.078431 Blender writes.
    std::vector<double> shininess{1, 8, 32, 96.078431, 128, 300};
    // Seconds one measurement may take, warm-up and repetitions together; a point predicted
    // to cost more is skipped, the results say so, and the method's sweep ends there.
    double point_budget_seconds = 9.0;
    // Seconds the double reference may take at each point; they size its pixel sample.
    double reference_budget_seconds = 0.4;
    int min_repetitions = 3;
    int max_repetitions = 7;
    // The many-light part (bench/many_lights.h), on `size`: its light counts, and what one
    // method's run may take before the part stops raising L for it.
    std::vector<int> many_lights{256, 1024, 4096, 16384, 65536};
    double many_lights_run_limit_seconds = 10.0;
    // The frame part (bench/frames.h), the bunny on `size`: its point-light counts and the
    // frames of each sequence.
    std::vector<int> frame_lights{1, 2, 4, 8, 16, 32, 64};
    int sequence_frames = 24;
    std::filesystem::path out_dir;       // where results.csv (and the charts) go
    std::string csv_name = "results.csv";
    bool plot = true;                    // run bench/plot.py on the results at the end
    // Set only in the child process that measures with fewer PoCL threads (bench/thread_child.h).
    int child_threads = 0;
};

// Parses argv[1..]; `default_out_dir` is used when --out is not given. --quick changes the
// defaults (a 64×64 frame, L ∈ {1, 8}, q ∈ {32, 96.078431}, the many-light part at L ∈ {16, 64},
// one repetition, no charts), and options after it still
// apply. Throws UsageError (cli/cli.h) naming the option and what it wants.
BenchOptions parse_bench_options(const std::vector<std::string>& args, const std::filesystem::path& default_out_dir);

// The --help text.
std::string bench_usage();

// "1920x1080" → {1920, 1080}; throws UsageError naming `option` for anything else.
FrameSize parse_frame_size(const std::string& text, const std::string& option);

// "1,8,96.078431" → {1, 8, 96.078431}: shininess values from 0 to kMaxShininess, as a scene
// file may hold them; throws UsageError naming `option` for anything else.
std::vector<double> parse_shininess_list(const std::string& text, const std::string& option);

}  // namespace phongcl::bench
