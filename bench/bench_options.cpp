// Benchmarks, the benchmark program's command line: parsing, validation and the usage text.
#include "bench/bench_options.h"

#include "bench/bench_methods.h"
#include "cli/cli.h"
#include "scene/scene.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace phongcl::bench {

namespace {

std::vector<std::string> split_list(const std::string& text) {
    std::vector<std::string> items;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ','))
        if (!item.empty()) items.push_back(item);
    return items;
}

double parse_positive(const std::string& text, const std::string& option) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(value > 0) || value > 1e6)
        throw UsageError(option + " wants a positive number of seconds, not '" + text + "'");
    return value;
}

int parse_count(const std::string& text, const std::string& option, int largest) {
    char* end = nullptr;
    const long value = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || value < 1 || value > largest)
        throw UsageError(option + " wants a whole number from 1 to " + std::to_string(largest) + ", not '" + text +
                         "'");
    return int(value);
}

}  // namespace

const char* to_string(BenchPart part) {
    switch (part) {
    case BenchPart::threads: return "threads";
    case BenchPart::sweep: return "sweep";
    case BenchPart::shininess: return "shininess";
    case BenchPart::resolution: return "resolution";
    case BenchPart::many_lights: return "many-lights";
    case BenchPart::frames: return "frames";
    case BenchPart::stability: return "stability";
    }
    return "sweep";
}

std::vector<int> light_counts(int max_lights) {
    if (max_lights < 1) throw UsageError("the largest light count must be at least 1");
    std::vector<int> counts;
    for (int l = 1; l <= max_lights; l *= 2) {
        counts.push_back(l);
        if (l > max_lights / 2) break;
    }
    if (counts.back() != max_lights) counts.push_back(max_lights);
    return counts;
}

FrameSize parse_frame_size(const std::string& text, const std::string& option) {
    const std::size_t x = text.find('x');
    if (x != std::string::npos) {
        try {
            const FrameSize size{parse_count(text.substr(0, x), option, 16384),
                                 parse_count(text.substr(x + 1), option, 16384)};
            return size;
        } catch (const UsageError&) {
        }
    }
    throw UsageError(option + " wants WIDTHxHEIGHT with sides from 1 to 16384, e.g. 1920x1080, not '" + text + "'");
}

std::vector<double> parse_shininess_list(const std::string& text, const std::string& option) {
    std::vector<double> values;
    for (const std::string& item : split_list(text)) {
        char* end = nullptr;
        const double q = std::strtod(item.c_str(), &end);
        if (*end != '\0' || !(q >= 0) || q > double(kMaxShininess))
            throw UsageError(option + " wants shininess values from 0 to " + std::to_string(int(kMaxShininess)) +
                             " separated by commas, not '" + item + "'");
        values.push_back(q);
    }
    if (values.empty()) throw UsageError(option + " wants shininess values separated by commas, e.g. 1,32,96.078431");
    return values;
}

BenchOptions parse_bench_options(const std::vector<std::string>& args, const std::filesystem::path& default_out_dir) {
    BenchOptions o;
    o.out_dir = default_out_dir;
    bool out_given = false;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& arg = args[i];
        auto value = [&]() -> const std::string& {
            if (i + 1 >= args.size()) throw UsageError(arg + " needs a value (see phongcl_bench --help)");
            return args[++i];
        };
        if (arg == "--help" || arg == "-h") {
            o.help = true;
        } else if (arg == "--list-methods") {
            o.list_methods = true;
        } else if (arg == "--quick") {
            o.quick = true;
            o.size = {64, 64};
            o.lights = {1, 8};
            o.scaling_lights = 8;
            o.resolutions = {{32, 32}, {64, 64}};
            o.shininess = {32, 96.078431};  // one whole exponent and one that takes pow
            o.min_repetitions = o.max_repetitions = 1;
            o.point_budget_seconds = 60;
            o.many_lights = {16, 64};
            o.frame_lights = {1, 8};
            o.sequence_frames = 4;
            o.plot = false;
        } else if (arg == "--methods") {
            o.methods.clear();
            for (const std::string& name : split_list(value())) {
                try {
                    method_named(name);
                } catch (const std::invalid_argument& e) {
                    throw UsageError(std::string("--methods: ") + e.what());
                }
                o.methods.push_back(name);
            }
            if (o.methods.empty()) throw UsageError("--methods wants a comma-separated list of method names");
        } else if (arg == "--lights") {
            o.light_kinds.clear();
            for (const std::string& name : split_list(value())) {
                try {
                    o.light_kinds.push_back(parse_light_kind(name));
                } catch (const std::invalid_argument& e) {
                    throw UsageError(std::string("--lights: ") + e.what());
                }
            }
            if (o.light_kinds.empty()) throw UsageError("--lights wants point, directional and/or spot");
        } else if (arg == "--scenes") {
            o.scenes = split_list(value());
            for (const std::string& s : o.scenes)
                if (s != "synthetic" && s != "bunny")
                    throw UsageError("--scenes: '" + s + "' is neither synthetic nor bunny");
            if (o.scenes.empty()) throw UsageError("--scenes wants synthetic and/or bunny");
        } else if (arg == "--parts") {
            o.parts.clear();
            for (const std::string& p : split_list(value())) {
                if (p == "threads") o.parts.push_back(BenchPart::threads);
                else if (p == "sweep") o.parts.push_back(BenchPart::sweep);
                else if (p == "shininess") o.parts.push_back(BenchPart::shininess);
                else if (p == "resolution") o.parts.push_back(BenchPart::resolution);
                else if (p == "many-lights") o.parts.push_back(BenchPart::many_lights);
                else if (p == "frames") o.parts.push_back(BenchPart::frames);
                else if (p == "stability") o.parts.push_back(BenchPart::stability);
                else throw UsageError("--parts: '" + p +
                                      "' is none of threads, sweep, shininess, resolution, many-lights, frames, stability");
            }
            if (o.parts.empty())
                throw UsageError("--parts wants threads, sweep, shininess, resolution, many-lights, frames and/or stability");
        } else if (arg == "--size") {
            o.size = parse_frame_size(value(), arg);
        } else if (arg == "--max-lights") {
            o.lights = light_counts(parse_count(value(), arg, 1 << 20));
        } else if (arg == "--many-lights") {
            o.many_lights.clear();
            for (const std::string& l : split_list(value())) o.many_lights.push_back(parse_count(l, arg, 1 << 20));
            if (o.many_lights.empty()) throw UsageError("--many-lights wants light counts separated by commas");
        } else if (arg == "--many-lights-limit") {
            o.many_lights_run_limit_seconds = parse_positive(value(), arg);
        } else if (arg == "--frame-lights") {
            o.frame_lights.clear();
            for (const std::string& l : split_list(value())) o.frame_lights.push_back(parse_count(l, arg, 1 << 16));
            if (o.frame_lights.empty()) throw UsageError("--frame-lights wants light counts separated by commas");
        } else if (arg == "--sequence-frames") {
            o.sequence_frames = parse_count(value(), arg, 10000);
        } else if (arg == "--scaling-lights") {
            o.scaling_lights = parse_count(value(), arg, 1 << 20);
        } else if (arg == "--resolutions") {
            o.resolutions.clear();
            for (const std::string& r : split_list(value())) o.resolutions.push_back(parse_frame_size(r, arg));
            if (o.resolutions.empty()) throw UsageError("--resolutions wants WxH sizes separated by commas");
        } else if (arg == "--shininess") {
            o.shininess = parse_shininess_list(value(), arg);
        } else if (arg == "--point-budget") {
            o.point_budget_seconds = parse_positive(value(), arg);
        } else if (arg == "--reference-budget") {
            o.reference_budget_seconds = parse_positive(value(), arg);
        } else if (arg == "--repetitions") {
            const std::string text = value();
            const std::size_t dash = text.find('-');
            o.min_repetitions = parse_count(text.substr(0, dash), arg, 1000);
            o.max_repetitions = dash == std::string::npos ? o.min_repetitions
                                                          : parse_count(text.substr(dash + 1), arg, 1000);
            if (o.max_repetitions < o.min_repetitions)
                throw UsageError("--repetitions wants MIN-MAX with MIN ≤ MAX, not '" + text + "'");
        } else if (arg == "--out") {
            o.out_dir = value();
            out_given = true;
        } else if (arg == "--csv") {
            o.csv_name = value();
            if (o.csv_name.find('/') != std::string::npos)
                throw UsageError("--csv wants a file name inside --out, not a path");
        } else if (arg == "--no-plot") {
            o.plot = false;
        } else if (arg == "--plot") {
            o.plot = true;
        } else if (arg == "--child-threads") {
            o.child_threads = parse_count(value(), arg, 1024);
        } else {
            throw UsageError("unknown option " + arg + " (see phongcl_bench --help)");
        }
    }
    // A quick run's numbers are no results to keep: they must not replace the committed ones.
    if (o.quick && !out_given) o.out_dir = std::filesystem::temp_directory_path() / "phongcl-bench-quick";
    return o;
}

std::string bench_usage() {
    std::string methods;
    for (const Method& m : all_methods()) methods += "                    " + m.name + ": " + m.description + "\n";
    return "usage: phongcl_bench [options]\n"
           "\n"
           "Measures the machine's ceilings (FMA peak, memory bandwidth), then times every shading\n"
           "method against the number of lights, frame size and PoCL threads, measures each one's\n"
           "error against the double reference, writes every measurement to OUT/results.csv and\n"
           "draws the charts with bench/plot.py into OUT. A progress line on stderr estimates the\n"
           "time left. Points predicted to exceed the point budget are skipped, and the CSV says why.\n"
           "\n"
           "options:\n"
           "  --quick           every method once on a 64x64 frame, L = 1 and 8, shininess 32 and\n"
           "                    96.078431, the many-light part at L = 16 and 64, the stability part\n"
           "                    without its cases of 4,096 lights and more, no charts (seconds)\n"
           "  --methods A,B     only these methods:\n" +
           methods +
           "  --lights K,...    light kinds: point, directional, spot (default all; the threads,\n"
           "                    shininess and resolution parts use the first)\n"
           "  --scenes S,...    synthetic (fully covered G-buffer), bunny (default both)\n"
           "  --parts P,...     threads (1 vs all PoCL threads), sweep (against L), shininess\n"
           "                    (against the material's exponent q), resolution, many-lights (light\n"
           "                    culling within error budgets against the dense kernel, on a floor\n"
           "                    under pools of light and on the bunny; writes DIR/many_lights.csv),\n"
           "                    frames (a sequence of the bunny in one process: raster, shade and PNG\n"
           "                    encode per frame, against a `phongcl render` process per frame; writes\n"
           "                    DIR/frames.csv),\n"
           "                    stability (every method on every hard input against the double\n"
           "                    reference, with each case's condition; writes DIR/stability.csv)\n"
           "                    (default all)\n"
           "  --size WxH        the sweep's, the many-light part's and the frame part's frame (default\n"
           "                    1920x1080)\n"
           "  --max-lights N    sweep L = 1, 2, 4, ... up to N (default 65536)\n"
           "  --many-lights L,...  light counts of the many-lights part (default 256,1024,4096,\n"
           "                    16384,65536)\n"
           "  --many-lights-limit S  seconds one run of a many-lights method may take before larger L\n"
           "                    are skipped for it (default 10)\n"
           "  --frame-lights L,...  point-light counts of the frames part (default 1,2,4,8,16,32,64)\n"
           "  --sequence-frames N  frames of each of its sequences, a 360 degree orbit (default 24)\n"
           "  --scaling-lights N  L of the threads, shininess and resolution parts (default 64)\n"
           "  --shininess Q,...  q of the shininess part, 0 to 1000 (default 1,8,32,96.078431,\n"
           "                    128,300; every other part uses 32)\n"
           "  --resolutions WxH,...  frames of the resolution part (default 640x480,1280x720,\n"
           "                    1920x1080,3840x2160)\n"
           "  --point-budget S  seconds one measurement may take, warm-up and repetitions (default 9)\n"
           "  --reference-budget S  seconds the double reference may take per point (default 0.4)\n"
           "  --repetitions N[-M]  timed repetitions per point (default 3-7, fewer when slow)\n"
           "  --out DIR         results folder (default the source tree's bench/results; with --quick\n"
           "                    $TMPDIR/phongcl-bench-quick, so a quick run never replaces the results)\n"
           "  --csv NAME        results file name inside DIR (default results.csv)\n"
           "  --no-plot, --plot  whether to run bench/plot.py at the end (default: plot, not with --quick)\n"
           "  --list-methods    print the methods and exit\n"
           "  --help            this text\n";
}

}  // namespace phongcl::bench
