// Benchmarks, the benchmark program: its options, methods, samples, runner and a --quick run.
#include "support/test_runtime.h"
#include "bench/bench_methods.h"
#include "bench/bench_options.h"
#include "bench/bench_runner.h"
#include "bench/bench_scenes.h"
#include "bench/csv_writer.h"
#include "bench/frames.h"
#include "bench/many_lights.h"
#include "bench/stability.h"
#include "bench/measurement.h"
#include "bench/pixel_sample.h"
#include "cli/cli.h"
#include "shading/reference_shader.h"
#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <sys/wait.h>

using namespace phongcl;
using namespace phongcl::bench;
namespace fs = std::filesystem;

namespace {

BenchOptions parse(const std::vector<std::string>& args) { return parse_bench_options(args, "/tmp/default-out"); }

std::size_t column(const std::vector<std::string>& columns, const std::string& name) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    REQUIRE(it != columns.end());
    return std::size_t(it - columns.begin());
}

std::string header_value(const CsvContents& csv, const std::string& key) {
    for (const auto& [k, v] : csv.header)
        if (k == key) return v;
    return "";
}

}  // namespace

TEST_CASE("the benchmark names every kernel variant once, and each name finds its method", "[bench]") {
    std::set<std::string> names;
    for (const Method& m : all_methods()) {
        CHECK(names.insert(m.name).second);
        CHECK(&method_named(m.name) == &m);
        CHECK((m.kind == MethodKind::reference) == !m.make_shader);
    }
    for (KernelVariant v : all_kernel_variants()) {
        INFO(kernel_variant_name(v));
        CHECK(names.count("opencl-" + kernel_variant_name(v)) == 1);
        CHECK(kernel_variant_from_name(kernel_variant_name(v)) == v);
    }
    for (const char* peer : {"opencl-exact-unspecialized", "cpp-loop", "gouraud", "flat", "reference"})
        CHECK(names.count(peer) == 1);
    CHECK_THROWS_WITH(method_named("opencl-magic"), Catch::Contains("opencl-magic") && Catch::Contains("cpp-loop"));
}

TEST_CASE("the sweep doubles L from 1 and ends at the largest count asked for", "[bench]") {
    CHECK(light_counts(1) == std::vector<int>{1});
    CHECK(light_counts(8) == std::vector<int>{1, 2, 4, 8});
    CHECK(light_counts(100) == std::vector<int>{1, 2, 4, 8, 16, 32, 64, 100});
    const std::vector<int> all = light_counts(65536);
    CHECK(all.size() == 17);
    CHECK(all.back() == 65536);
    CHECK_THROWS_AS(light_counts(0), UsageError);
}

TEST_CASE("benchmark options: the defaults, --quick, and options after it", "[bench]") {
    const BenchOptions defaults = parse({});
    CHECK(defaults.size.width == 1920);
    CHECK(defaults.size.height == 1080);
    CHECK(defaults.lights.back() == 65536);
    CHECK(defaults.light_kinds.size() == 3);
    CHECK(defaults.resolutions.size() == 4);
    CHECK(defaults.out_dir == "/tmp/default-out");
    CHECK(defaults.methods.empty());
    CHECK(defaults.plot);
    CHECK(defaults.shininess == std::vector<double>{1, 8, 32, 96.078431, 128, 300});
    CHECK(std::count(defaults.parts.begin(), defaults.parts.end(), BenchPart::shininess) == 1);
    CHECK(std::count(defaults.parts.begin(), defaults.parts.end(), BenchPart::many_lights) == 1);
    CHECK(defaults.many_lights == std::vector<int>{256, 1024, 4096, 16384, 65536});
    CHECK(std::count(defaults.parts.begin(), defaults.parts.end(), BenchPart::frames) == 1);
    CHECK(defaults.frame_lights == std::vector<int>{1, 2, 4, 8, 16, 32, 64});
    CHECK(defaults.sequence_frames == 24);

    // Without --out, a quick run writes to a temporary folder, not over the committed results.
    CHECK(parse({"--quick"}).out_dir == std::filesystem::temp_directory_path() / "phongcl-bench-quick");
    CHECK(parse({"--out", "/tmp/r", "--quick"}).out_dir == "/tmp/r");
    const BenchOptions quick = parse({"--quick", "--lights", "spot", "--size", "32x16", "--out", "/tmp/q"});
    CHECK(quick.quick);
    CHECK(quick.lights == std::vector<int>{1, 8});
    CHECK(quick.shininess == std::vector<double>{32, 96.078431});
    CHECK(quick.many_lights == std::vector<int>{16, 64});
    CHECK(quick.frame_lights == std::vector<int>{1, 8});
    CHECK(quick.sequence_frames == 4);
    CHECK(quick.min_repetitions == 1);
    CHECK(quick.max_repetitions == 1);
    CHECK_FALSE(quick.plot);
    CHECK(quick.light_kinds == std::vector<LightKind>{LightKind::spot});
    CHECK(quick.size.width == 32);
    CHECK(quick.size.height == 16);
    CHECK(quick.out_dir == "/tmp/q");

    const BenchOptions part = parse({"--methods", "cpp-loop,reference", "--parts", "sweep", "--repetitions", "2-5",
                                     "--max-lights", "4096", "--point-budget", "2.5"});
    CHECK(part.methods == std::vector<std::string>{"cpp-loop", "reference"});
    CHECK(part.parts == std::vector<BenchPart>{BenchPart::sweep});
    CHECK(part.min_repetitions == 2);
    CHECK(part.max_repetitions == 5);
    CHECK(part.lights.back() == 4096);
    CHECK(part.point_budget_seconds == 2.5);

    const BenchOptions shininess = parse({"--parts", "shininess", "--shininess", "0,2.5,1000"});
    CHECK(shininess.parts == std::vector<BenchPart>{BenchPart::shininess});
    CHECK(shininess.shininess == std::vector<double>{0, 2.5, 1000});
    CHECK(std::string(to_string(BenchPart::shininess)) == "shininess");

    const BenchOptions many = parse({"--parts", "many-lights", "--many-lights", "256,4096", "--many-lights-limit", "3"});
    CHECK(many.parts == std::vector<BenchPart>{BenchPart::many_lights});
    CHECK(many.many_lights == std::vector<int>{256, 4096});
    CHECK(many.many_lights_run_limit_seconds == 3);
    CHECK(std::string(to_string(BenchPart::many_lights)) == "many-lights");
    const BenchOptions frames = parse({"--parts", "frames", "--frame-lights", "2,32", "--sequence-frames", "6"});
    CHECK(frames.parts == std::vector<BenchPart>{BenchPart::frames});
    CHECK(frames.frame_lights == std::vector<int>{2, 32});
    CHECK(frames.sequence_frames == 6);
    CHECK(std::string(to_string(BenchPart::frames)) == "frames");

    const BenchOptions stability = parse({"--parts", "stability"});
    CHECK(stability.parts == std::vector<BenchPart>{BenchPart::stability});
    CHECK(std::string(to_string(BenchPart::stability)) == "stability");
    CHECK(std::count(defaults.parts.begin(), defaults.parts.end(), BenchPart::stability) == 1);
}

TEST_CASE("benchmark options: a bad value names its option and what it wants", "[bench]") {
    CHECK_THROWS_WITH(parse({"--size", "1920"}), Catch::Contains("--size") && Catch::Contains("WIDTHxHEIGHT"));
    CHECK_THROWS_WITH(parse({"--size", "0x10"}), Catch::Contains("--size"));
    CHECK_THROWS_WITH(parse({"--methods", "fast"}), Catch::Contains("--methods") && Catch::Contains("'fast'"));
    CHECK_THROWS_WITH(parse({"--lights", "area"}), Catch::Contains("--lights") && Catch::Contains("area"));
    CHECK_THROWS_WITH(parse({"--scenes", "teapot"}), Catch::Contains("teapot"));
    CHECK_THROWS_WITH(parse({"--parts", "all"}), Catch::Contains("--parts"));
    CHECK_THROWS_WITH(parse({"--point-budget", "-1"}), Catch::Contains("--point-budget"));
    CHECK_THROWS_WITH(parse({"--repetitions", "5-2"}), Catch::Contains("--repetitions"));
    CHECK_THROWS_WITH(parse({"--csv", "a/b.csv"}), Catch::Contains("--csv"));
    CHECK_THROWS_WITH(parse({"--max-lights"}), Catch::Contains("--max-lights needs a value"));
    // The scene format's range: 0 to kMaxShininess.
    CHECK_THROWS_WITH(parse({"--shininess", "32,1000.5"}), Catch::Contains("--shininess") && Catch::Contains("1000.5"));
    CHECK_THROWS_WITH(parse({"--shininess", "-1"}), Catch::Contains("--shininess") && Catch::Contains("'-1'"));
    CHECK_THROWS_WITH(parse({"--shininess", "8,shiny"}), Catch::Contains("'shiny'"));
    CHECK_THROWS_WITH(parse({"--shininess", "nan"}), Catch::Contains("--shininess"));
    CHECK_THROWS_WITH(parse({"--shininess", ","}), Catch::Contains("--shininess"));
    CHECK_THROWS_WITH(parse({"--fast"}), Catch::Contains("unknown option --fast"));
    CHECK_THROWS_WITH(parse({"--many-lights", "0"}), Catch::Contains("--many-lights"));
    CHECK_THROWS_WITH(parse({"--parts", "many"}), Catch::Contains("many-lights"));
}

TEST_CASE("pixel samples are nested, sorted, distinct, and hold the frame's own pixels", "[bench]") {
    const GBuffer frame = make_synthetic_gbuffer(40, 30, 3, 5);
    const PixelSampler sampler(frame, 11);
    const PixelSample small = sampler.sample(50);
    const PixelSample large = sampler.sample(500);
    REQUIRE(small.indices.size() == 50);
    REQUIRE(large.indices.size() == 500);
    CHECK(std::is_sorted(small.indices.begin(), small.indices.end()));
    CHECK(std::adjacent_find(large.indices.begin(), large.indices.end()) == large.indices.end());
    CHECK(std::includes(large.indices.begin(), large.indices.end(), small.indices.begin(), small.indices.end()));
    // Spread over the frame, not its first rows: some pixel of the last quarter is in it.
    CHECK(large.indices.back() >= frame.pixel_count() * 3 / 4);
    CHECK(sampler.sample(5000).indices.size() == frame.pixel_count());
    CHECK_THROWS_AS(sampler.sample(0), std::invalid_argument);

    REQUIRE(large.gbuffer.width == 500);
    REQUIRE(large.gbuffer.height == 1);
    for (std::size_t k = 0; k < large.indices.size(); ++k) {
        const std::size_t i = large.indices[k];
        CHECK(large.gbuffer.pos_z[k] == frame.pos_z[i]);
        CHECK(large.gbuffer.normal_x[k] == frame.normal_x[i]);
        CHECK(large.gbuffer.material[k] == frame.material[i]);
    }

    // The reference on the sample gives each pixel exactly what it gives it in the frame.
    const ShadingInputs inputs = make_synthetic_inputs(LightKind::spot, 5, 3, 5);
    ShadedImage whole, sampled;
    ReferenceShader().shade(frame, inputs, ShadeRequest{}, whole);
    ReferenceShader().shade(small.gbuffer, inputs, ShadeRequest{}, sampled);
    const ShadedImage gathered = gather_pixels(whole, small.indices);
    CHECK(gathered.red == sampled.red);
    CHECK(gathered.blue == sampled.blue);
    CHECK(gathered.rgba8 == sampled.rgba8);
}

namespace {

// The power a benchmark method's kernel variant uses; exact for every other method.
PowerApproximation power_approximation_of_method(const std::string& method) {
    for (KernelVariant variant : all_kernel_variants())
        if (method == "opencl-" + kernel_variant_name(variant)) return power_approximation_of(variant);
    return PowerApproximation::exact;
}

// The largest error against the reference a method may show on a benchmark scene at
// shininess q. The bench lights' Is sum to at most 1.5 and its material's ks is 0.5, so an
// approximate power adds at most its error bound times 0.75. Half positions and normals
// err by a few 10^-3 at 5 units from the eye (tests/test_half_gbuffer.cpp bounds it).
double allowed_error(const std::string& method, double q) {
    if (method == "opencl-half-gbuffer") return std::ldexp(1.0, -6);
    const PowerApproximation approximation = power_approximation_of_method(method);
    if (approximation != PowerApproximation::exact)
        return 0.75 * largest_power_error(approximation, q) + std::ldexp(1.0, -16);
    return std::ldexp(1.0, -16);
}

// Whether the method errs by design, beyond float rounding, on the benchmark scenes.
bool errs_by_design(const std::string& method) {
    const PowerApproximation approximation = power_approximation_of_method(method);
    return method == "opencl-half-gbuffer" || approximation == PowerApproximation::table ||
           approximation == PowerApproximation::schlick;
}

}  // namespace

TEST_CASE("the runner measures every method on a small frame, each within its error bound of the reference",
          "[bench]") {
    const std::unique_ptr<BenchScene> scene = BenchScene::synthetic({48, 16});
    RunnerSettings settings;
    settings.min_repetitions = settings.max_repetitions = 2;
    settings.point_budget_seconds = 60;
    settings.opencl_threads = 2;
    settings.host_threads = 2;
    std::vector<Measurement> rows;
    BenchRunner runner(test_runtime(), settings, [&](const Measurement& m) { rows.push_back(m); });
    std::vector<const Method*> methods;
    for (const Method& m : all_methods()) methods.push_back(&m);
    runner.run(*scene, LightKind::point, methods, {1, 4}, "sweep");

    // Gouraud and flat need a mesh: the synthetic frame has none, so 6 methods × 2 points.
    REQUIRE(rows.size() == 2 * (all_methods().size() - 2));
    for (const Measurement& m : rows) {
        INFO(m.method << " L = " << m.lights << ": " << m.note);
        REQUIRE(m.measured());
        CHECK(m.shade_seconds.count == 2);
        CHECK(std::isfinite(m.pixel_lights_per_second()));
        CHECK(m.pixel_lights_per_second() > 0);
        CHECK_FALSE(m.frame_seconds);  // nothing rasterized
        CHECK(m.fma_peak_gflops_now > 0);
        if (m.method == "reference") {
            CHECK_FALSE(m.accuracy);
            CHECK(m.threads == 1);
            continue;
        }
        REQUIRE(m.accuracy);
        CHECK(m.accuracy->covered_pixels == 48 * 16);  // the whole frame fits the sample
        CHECK(m.accuracy->max_abs_error <= allowed_error(m.method, kBenchShininess));
        // ... and the benchmark sees the error of the methods that err by design.
        if (errs_by_design(m.method)) CHECK(m.accuracy->max_abs_error > std::ldexp(1.0, -16));
    }

    for (const Measurement& m : rows) {
        CHECK(m.part == "sweep");
        CHECK(m.shininess == kBenchShininess);
    }

    // Another part measures the same point again, within its own minutes, and says so.
    runner.run(*scene, LightKind::point, {&method_named("opencl-exact")}, {4}, "resolution");
    REQUIRE(rows.size() == 2 * (all_methods().size() - 2) + 1);
    CHECK(rows.back().part == "resolution");
    CHECK(rows.back().measured());
}

TEST_CASE("a scene of another shininess lights with it, and its rows say which, the kernels within 2^-16", "[bench]") {
    const std::unique_ptr<BenchScene> scene = BenchScene::synthetic({32, 16}, 96.078431);
    CHECK(scene->shininess() == 96.078431);
    const ShadingInputs inputs = scene->inputs(LightKind::point, 4);
    REQUIRE(inputs.materials.size() == 1);
    CHECK(inputs.materials[0].shininess == 96.078431f);
    // The same frame as at the sweep's shininess: only the material differs.
    const std::unique_ptr<BenchScene> sweep = BenchScene::synthetic({32, 16});
    CHECK(scene->gbuffer().normal_x == sweep->gbuffer().normal_x);

    RunnerSettings settings;
    settings.min_repetitions = settings.max_repetitions = 1;
    settings.point_budget_seconds = 60;
    std::vector<Measurement> rows;
    BenchRunner runner(test_runtime(), settings, [&](const Measurement& m) { rows.push_back(m); });
    runner.run(*scene, LightKind::point, {&method_named("opencl-exact"), &method_named("cpp-loop"),
                                          &method_named("reference")},
               {4}, "shininess");
    REQUIRE(rows.size() == 3);
    for (const Measurement& m : rows) {
        INFO(m.method << ": " << m.note);
        REQUIRE(m.measured());
        CHECK(m.shininess == 96.078431);
        CHECK(m.part == "shininess");
        CHECK(measurement_row(m)[column(measurement_columns(), "shininess")] == "96.078431");
        if (m.method == "reference") continue;
        REQUIRE(m.accuracy);
        CHECK(m.accuracy->max_abs_error <= std::ldexp(1.0, -16));
    }
}

TEST_CASE("a point over the budget is reported with its reason, and so is every larger L", "[bench]") {
    const std::unique_ptr<BenchScene> scene = BenchScene::synthetic({64, 32});
    RunnerSettings settings;
    settings.point_budget_seconds = 1e-9;
    std::vector<Measurement> rows;
    BenchRunner runner(test_runtime(), settings, [&](const Measurement& m) { rows.push_back(m); });
    runner.run(*scene, LightKind::directional, {&method_named("opencl-exact"), &method_named("reference")}, {1, 2, 4},
               "sweep");
    REQUIRE(rows.size() == 6);
    for (const Measurement& m : rows) {
        INFO(m.method << " L = " << m.lights);
        if (m.method == "reference") {
            CHECK(m.measured());  // its own budget, not the point budget
            continue;
        }
        CHECK_FALSE(m.measured());
        CHECK(m.note.find("not measured: from L = 1") == 0);
        CHECK(m.note.find("point budget") != std::string::npos);
        CHECK(measurement_row(m)[column(measurement_columns(), "pixel_lights_per_s")].empty());
    }
}

namespace {

double field_number(const std::vector<std::string>& row, const std::vector<std::string>& columns,
                    const std::string& name) {
    const std::string& text = row[column(columns, name)];
    return text.empty() ? NAN : std::atof(text.c_str());
}

// What every many-light results file must hold: its columns; at each of `lights` on both
// scenes a dense row and one per budget, all measured (a small frame fits every limit); the
// fallback check's four rows; every measured error within E + 2^-12; a culled row's kept
// lights no more than L.
void check_many_lights_rows(const CsvContents& csv, const std::vector<int>& lights) {
    REQUIRE(csv.columns == many_lights_columns());
    const auto& c = csv.columns;
    std::multiset<std::string> points;
    int fallback_rows = 0;
    for (const auto& row : csv.rows) {
        const std::string& scene = row[column(c, "scene")];
        const std::string& method = row[column(c, "method")];
        const std::string& part = row[column(c, "part")];
        const int l = std::atoi(row[column(c, "lights")].c_str());
        INFO(scene << " " << part << " " << method << " E = " << row[column(c, "error_budget")] << " L = " << l
                   << ": " << row[column(c, "note")]);
        REQUIRE(std::atoi(row[column(c, "repetitions")].c_str()) >= 1);
        CHECK(field_number(row, c, "shading_s_median") > 0);
        CHECK(field_number(row, c, "total_s_median") >= field_number(row, c, "shading_s_median"));
        CHECK(field_number(row, c, "pixel_lights_per_s") > 0);
        CHECK(row[column(c, "within_limit")] == "1");
        const double limit = field_number(row, c, "error_limit");
        const double e = method == "dense" ? 0.0 : field_number(row, c, "error_budget");
        CHECK(limit == Approx(e + kManyLightsTolerance));
        CHECK(field_number(row, c, "max_error_vs_reference") <= limit);
        if (part == "fallback") {
            ++fallback_rows;
            CHECK(scene == "floor");
            CHECK(l == 256);
            if (method == "automatic") {
                // Directional lights: nothing to bound. Lights that reach everywhere: tried, dense.
                CHECK(row[column(c, "tried")] == (row[column(c, "light_kind")] == "point" ? "1" : "0"));
                CHECK(row[column(c, "culled")] == "0");
                CHECK(field_number(row, c, "max_error_vs_dense") == 0);
            }
            continue;
        }
        CHECK(part == "many-lights");
        points.insert(scene + " " + std::to_string(l) + " " + method);
        if (method == "dense") {
            CHECK(row[column(c, "error_budget")].empty());
            CHECK(field_number(row, c, "shading_ratio") == 1);
            continue;
        }
        REQUIRE((method == "culled" || method == "culled-host"));
        // The host's double bounds and the device's float ones cull the same scene.
        if (method == "culled-host") CHECK(e == Approx(1.0 / 510.0));
        CHECK(row[column(c, "culled")] == "1");
        CHECK(field_number(row, c, "max_error_vs_dense") <= limit);
        CHECK(field_number(row, c, "largest_dropped_bound") <= e);
        CHECK(field_number(row, c, "mean_kept") <= l);
        CHECK(field_number(row, c, "shading_ratio") > 0);
        // E = 0 keeps the dense image bit for bit.
        if (e == 0) CHECK(field_number(row, c, "max_error_vs_dense") == 0);
    }
    CHECK(fallback_rows == 4);
    for (const char* scene : {"floor", "bunny"})
        for (int l : lights) {
            INFO(scene << " L = " << l);
            CHECK(points.count(std::string(scene) + " " + std::to_string(l) + " dense") == 1);
            CHECK(points.count(std::string(scene) + " " + std::to_string(l) + " culled") == 4);
            CHECK(points.count(std::string(scene) + " " + std::to_string(l) + " culled-host") == 1);
        }
}

}  // namespace

TEST_CASE("phongcl_bench --quick measures every method and writes them all to its results file", "[bench][slow]") {
    testing::TempFolder folder;
    const fs::path out = folder.path / "results";
    const std::string command = std::string("'") + PHONGCL_BENCH + "' --quick --no-plot --out '" + out.string() +
                                "' > '" + (folder.path / "log.txt").string() + "' 2>&1";
    const int status = std::system(command.c_str());
    std::ifstream log_file(folder.path / "log.txt");
    const std::string log((std::istreambuf_iterator<char>(log_file)), std::istreambuf_iterator<char>());
    INFO(log);
    REQUIRE(WIFEXITED(status));
    REQUIRE(WEXITSTATUS(status) == 0);
    CHECK_FALSE(fs::exists(out / "results.csv.partial"));

    std::ifstream in(out / "results.csv");
    REQUIRE(in);
    const CsvContents csv = read_csv(in, "results.csv");
    CHECK(csv.columns == measurement_columns());
    CHECK(std::atof(header_value(csv, "fma_peak_gflops").c_str()) > 0);
    CHECK(std::atof(header_value(csv, "bandwidth_gbs").c_str()) > 0);
    CHECK(std::atof(header_value(csv, "flops_per_pixel_light.point").c_str()) > 0);
    CHECK_FALSE(header_value(csv, "run_seconds").empty());
    // The ceilings measured again at the end of the run, so a disturbed first reading shows.
    for (const char* key : {"fma_peak_gflops_end", "bandwidth_gbs_end"}) {
        INFO(key);
        const double value = std::atof(header_value(csv, key).c_str());
        CHECK(std::isfinite(value));
        CHECK(value > 0);
    }

    const std::size_t method = column(csv.columns, "method"), rate = column(csv.columns, "pixel_lights_per_s"),
                      scene = column(csv.columns, "scene"), threads = column(csv.columns, "threads"),
                      rmse = column(csv.columns, "rmse"), part = column(csv.columns, "part"),
                      shininess = column(csv.columns, "shininess"), max_error = column(csv.columns, "max_abs_error"),
                      lights = column(csv.columns, "lights"), width = column(csv.columns, "width"),
                      kind = column(csv.columns, "light_kind");
    std::set<std::string> measured, scenes, parts, thread_counts;
    std::multiset<std::pair<std::string, std::string>> shininess_points;  // (method, q) of the shininess part
    for (const auto& row : csv.rows) {
        INFO(row[method] << " on " << row[scene] << ", part " << row[part] << ", q = " << row[shininess]);
        const double r = std::atof(row[rate].c_str());
        REQUIRE(std::isfinite(r));
        REQUIRE(r > 0);  // --quick measures every point: nothing is over its budget
        const double q = std::atof(row[shininess].c_str());
        REQUIRE(std::isfinite(q));
        REQUIRE(q > 0);
        if (row[part] == "shininess") {
            shininess_points.insert({row[method], row[shininess]});
            CHECK(row[scene] == "synthetic");
            CHECK(row[kind] == "point");
            CHECK(row[lights] == "8");   // --quick's scaling lights
            CHECK(row[width] == "64");   // --quick's frame
            if (row[method] != "reference") {
                const double e = std::atof(row[max_error].c_str());
                REQUIRE_FALSE(row[max_error].empty());
                CHECK(std::isfinite(e));
                CHECK(e >= 0);
                CHECK(e <= allowed_error(row[method], q));
            }
        } else {
            CHECK(q == kBenchShininess);
        }
        measured.insert(row[method]);
        scenes.insert(row[scene]);
        parts.insert(row[part]);
        thread_counts.insert(row[threads]);
        if (row[method] == "opencl-exact") CHECK(std::atof(row[rmse].c_str()) < 1e-5);
    }
    for (const Method& m : all_methods()) {
        INFO(m.name);
        CHECK(measured.count(m.name) == 1);
    }
    CHECK(scenes == std::set<std::string>{"bunny", "synthetic"});
    CHECK(parts == std::set<std::string>{"threads", "sweep", "shininess", "resolution"});
    // Every per-pixel method and the reference at each of --quick's two q, once; Gouraud and
    // flat need a mesh, which the synthetic frame has not.
    std::multiset<std::pair<std::string, std::string>> expected;
    for (const Method& m : all_methods())
        if (!m.needs_mesh())
            for (const char* q : {"32", "96.078431"}) expected.insert({m.name, q});
    CHECK(shininess_points == expected);
    if (test_runtime().description().compute_units > 1) CHECK(thread_counts.count("1") == 1);

    // The many-light part, in a file of its own: every row measured, each error within E + 2^-12.
    std::ifstream many_file(out / "many_lights.csv");
    REQUIRE(many_file);
    const CsvContents many = read_csv(many_file, "many_lights.csv");
    check_many_lights_rows(many, {16, 64});
    CHECK(std::atof(header_value(many, "fma_peak_gflops").c_str()) > 0);
    CHECK_FALSE(header_value(many, "reach_share.floor").empty());
    CHECK_FALSE(header_value(many, "run_seconds").empty());

    // The frame part, in a file of its own: a row per light count, each stage timed, and a
    // process per frame dearer than a frame of the sequence (it starts the platform first).
    std::ifstream frames_file(out / "frames.csv");
    REQUIRE(frames_file);
    const CsvContents frames = read_csv(frames_file, "frames.csv");
    REQUIRE(frames.columns == frames_columns());
    REQUIRE(frames.rows.size() == 2);
    const auto& fc = frames.columns;
    for (std::size_t i = 0; i < frames.rows.size(); ++i) {
        const auto& row = frames.rows[i];
        CHECK(row[column(fc, "lights")] == (i == 0 ? "1" : "8"));
        CHECK(row[column(fc, "width")] == "64");
        CHECK(row[column(fc, "frames")] == "4");
        for (const char* name :
             {"raster_ms", "shade_ms", "encode_ms", "png_smallest_ms", "png_fastest_ms", "png_sequence_ms",
              "png_core_writers_ms", "process_ms", "writer_threads"}) {
            INFO(name);
            CHECK(field_number(row, fc, name) > 0);
        }
        CHECK(field_number(row, fc, "raster_shade_fps") == Approx(1e3 / field_number(row, fc, "raster_shade_ms")));
        CHECK(field_number(row, fc, "process_ms") > field_number(row, fc, "png_sequence_ms"));
    }
    CHECK_FALSE(header_value(frames, "run_seconds").empty());
    // The stability part, in a file of its own: every method on every quick case, none of
    // them NaN, Inf or out of range.
    std::ifstream stability_file(out / "stability.csv");
    REQUIRE(stability_file);
    const CsvContents stability = read_csv(stability_file, "stability.csv");
    REQUIRE(stability.columns == stability_columns());
    CHECK(stability.rows.size() == quick_stability_cases().size() * stability_methods().size());
    const std::size_t verdict = std::size_t(std::find(stability.columns.begin(), stability.columns.end(), "verdict") -
                                            stability.columns.begin());
    for (const auto& row : stability.rows) CHECK(row[verdict].rfind("fails: ", 0) != 0);
    CHECK_FALSE(header_value(stability, "run_seconds").empty());
}

TEST_CASE("phongcl_bench refuses a bad option with exit status 2 and names it", "[bench]") {
    testing::TempFolder folder;
    const std::string command = std::string("'") + PHONGCL_BENCH + "' --size 12 > '" +
                                (folder.path / "log.txt").string() + "' 2>&1";
    const int status = std::system(command.c_str());
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 2);
    std::ifstream log_file(folder.path / "log.txt");
    const std::string log((std::istreambuf_iterator<char>(log_file)), std::istreambuf_iterator<char>());
    CHECK(log.find("--size") != std::string::npos);
}

TEST_CASE("the many-light floor fills the frame, one light's reach covers under 5% of it, and its lights nest",
          "[bench]") {
    const std::unique_ptr<ManyLightScene> floor =
        ManyLightScene::make("floor", {1920, 1080}, fs::path(PHONGCL_SCENE_DIR) / "meshes" / "stanford-bunny.obj");
    CHECK(floor->covered_pixels() == floor->gbuffer().pixel_count());  // the floor fills the frame
    const double reach = light_reach_share(*floor, 32, 1.0 / 510.0, 8192);
    CHECK(reach > 0);
    CHECK(reach < 0.05);
    // The lights of a smaller count are the first of a larger one.
    const ShadingInputs few = floor->inputs(4), more = floor->inputs(8);
    REQUIRE(more.lights.size() == 8);
    for (std::size_t k = 0; k < 4; ++k) CHECK(few.lights[k].position == more.lights[k].position);
    CHECK_THROWS_AS(ManyLightScene::make("teapot", {64, 64}, ""), std::invalid_argument);
}
