// Benchmarks, charts: bench/plot.py draws every chart from a results file the C++ side wrote.
//
// The results here are made up inside the test to exercise the script; they are no measurement.
#include "bench/csv_writer.h"
#include "bench/frames.h"
#include "bench/machine.h"
#include "bench/many_lights.h"
#include "bench/measurement.h"
#include "bench_test_support.h"
#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>

using namespace phongcl;
using namespace phongcl::bench;
using phongcl::test::made_up_point;
namespace fs = std::filesystem;

namespace {

// Made-up rows: `methods` on point and spot lights, L = 1..64 at 320x240 with 2 threads,
// plus 1-thread rows and two more frame sizes at L = 16. The first method has no accuracy and
// one thread, as the double reference.
std::string sample_results(const std::vector<std::string>& methods) {
    MachineDescription machine;
    machine.cpu_model = "Sample CPU";
    machine.cpu_cores = 2;
    machine.fma_peak_gflops = 400;
    machine.bandwidth_gbs = 60;
    auto header = header_entries(machine);
    header.push_back({"flops_per_pixel_light.point", "50"});
    header.push_back({"bytes_per_pixel", "44"});
    std::ostringstream out;
    CsvWriter csv(out, header, measurement_columns());
    auto add = [&](const std::string& method, std::size_t index, const std::string& kind, int lights, int w, int h,
                   int threads) {
        Measurement m = made_up_point("synthetic", method, kind, lights, w, h, threads);
        const double seconds = 1e-3 * double(lights) * double(w * h) / (320.0 * 240.0) / double(index + 1) / threads;
        m.shade_seconds = summarize({seconds, seconds * 1.1, seconds * 0.95});
        if (index > 0) {
            AccuracyMetrics a;
            a.max_abs_error = index == 1 ? 0.0 : 1e-6 * double(index * index);
            a.rmse = a.max_abs_error / 3;
            a.psnr_db = 100;
            a.differing_8bit_share = 1e-4 * double(index);
            m.accuracy = a;
        }
        csv.write_row(measurement_row(m));
    };
    for (std::size_t i = 0; i < methods.size(); ++i) {
        for (const std::string kind : {"point", "spot"}) {
            // The first method, like the reference, runs on one thread only; a one-thread row
            // beside the others' two-thread rows must not pass for a thread comparison.
            const int threads = i == 0 ? 1 : 2;
            for (int lights = 1; lights <= 64; lights *= 2) add(methods[i], i, kind, lights, 320, 240, threads);
            if (i > 0) add(methods[i], i, kind, 16, 320, 240, 1);
            add(methods[i], i, kind, 16, 160, 120, 2);
            add(methods[i], i, kind, 16, 640, 480, 2);
        }
    }
    return out.str();
}

int run_plot(const fs::path& csv, const fs::path& out_dir) {
    const std::string command = std::string(PHONGCL_PLOT_SCRIPT) + " '" + csv.string() + "' --out '" +
                                out_dir.string() + "' > '" + (out_dir / "log.txt").string() + "' 2>&1";
    fs::create_directories(out_dir);
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool nonempty_png(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    char magic[4] = {};
    in.read(magic, 4);
    return in && magic[1] == 'P' && magic[2] == 'N' && magic[3] == 'G' && fs::file_size(path) > 1000;
}

}  // namespace

TEST_CASE("plot.py draws throughput, error-against-speed and scaling charts from a results file", "[bench]") {
    testing::TempFolder folder;
    const fs::path csv = folder.write("sample.csv", sample_results({"reference", "exact", "fast_pow", "table_pow"}));
    const fs::path charts = folder.path / "charts";
    REQUIRE(run_plot(csv, charts) == 0);
    for (const char* name : {"throughput_synthetic_point.png", "throughput_synthetic_spot.png",
                             "error_vs_throughput_synthetic_point_L1.png", "error_vs_throughput_synthetic_point_L64.png",
                             "scaling_resolution_synthetic_point.png", "scaling_threads_synthetic_spot.png"}) {
        INFO(name);
        CHECK(nonempty_png(charts / name));
    }
    // No row of a shininess part: no shininess charts.
    CHECK_FALSE(fs::exists(charts / "shininess_throughput.png"));
    CHECK_FALSE(fs::exists(charts / "shininess_error.png"));
}

TEST_CASE("plot.py charts throughput and error against the shininess part's q, whole or not", "[bench]") {
    testing::TempFolder folder;
    std::ostringstream out;
    CsvWriter csv(out, header_entries(MachineDescription{}), measurement_columns());
    auto add = [&](const std::string& method, double q, const std::string& part) {
        Measurement m = made_up_point("synthetic", method, "point", 64, 320, 240, method == "reference" ? 1 : 2);
        m.shininess = q;
        m.part = part;
        // Made up: dearer with log2 q, and four times dearer where q is no whole number.
        const double seconds = 1e-3 * (1 + std::log2(q + 1)) * (q == std::floor(q) ? 1 : 4);
        m.shade_seconds = summarize({seconds, seconds * 1.1});
        if (method != "reference") {
            AccuracyMetrics a;
            a.max_abs_error = method == "cpp-loop" ? 1e-6 * (1 + q / 100) : 0.0;  // 0: drawn as exact
            m.accuracy = a;
        }
        csv.write_row(measurement_row(m));
    };
    for (const std::string method : {"reference", "opencl-exact", "cpp-loop"}) {
        for (double q : {0.0, 1.0, 32.0, 96.078431, 300.0}) add(method, q, "shininess");
        for (int lights : {1, 4}) {
            // A sweep row beside them, which the shininess charts leave out.
            Measurement m = made_up_point("synthetic", method, "point", lights, 320, 240, 2);
            m.shininess = 32;
            m.part = "sweep";
            m.shade_seconds = summarize({1e-3 * lights});
            csv.write_row(measurement_row(m));
        }
    }
    const fs::path file = folder.write("shininess.csv", out.str());
    const fs::path charts = folder.path / "charts";
    REQUIRE(run_plot(file, charts) == 0);
    CHECK(nonempty_png(charts / "shininess_throughput.png"));
    CHECK(nonempty_png(charts / "shininess_error.png"));
    CHECK(nonempty_png(charts / "throughput_synthetic_point.png"));

    // Only the reference, which has no error: its throughput, and no error chart.
    std::ostringstream reference_only;
    CsvWriter one(reference_only, header_entries(MachineDescription{}), measurement_columns());
    for (double q : {8.0, 96.078431}) {
        Measurement m = made_up_point("synthetic", "reference", "point", 64, 320, 240, 1);
        m.shininess = q;
        m.part = "shininess";
        m.shade_seconds = summarize({0.5});
        one.write_row(measurement_row(m));
    }
    const fs::path reference_file = folder.write("reference.csv", reference_only.str());
    REQUIRE(run_plot(reference_file, folder.path / "reference") == 0);
    CHECK(nonempty_png(folder.path / "reference" / "shininess_throughput.png"));
    CHECK_FALSE(fs::exists(folder.path / "reference" / "shininess_error.png"));
}

TEST_CASE("plot.py reads a results file from before the part and shininess columns", "[bench]") {
    testing::TempFolder folder;
    const fs::path file = folder.write("old.csv",
                                       "# cpu_model = Old CPU\n"
                                       "scene,method,light_kind,lights,width,height,threads,shade_s_median,"
                                       "pixel_lights_per_s\n"
                                       "synthetic,opencl-exact,point,1,100,100,2,0.001,10000000\n"
                                       "synthetic,opencl-exact,point,4,100,100,2,0.002,20000000\n");
    const fs::path charts = folder.path / "charts";
    REQUIRE(run_plot(file, charts) == 0);
    CHECK(nonempty_png(charts / "throughput_synthetic_point.png"));
    CHECK_FALSE(fs::exists(charts / "shininess_throughput.png"));
}

TEST_CASE("plot.py draws what it can when methods are missing, and names a bad file", "[bench]") {
    testing::TempFolder folder;
    const fs::path one = folder.write("one.csv", sample_results({"reference"}));
    REQUIRE(run_plot(one, folder.path / "one") == 0);
    CHECK(nonempty_png(folder.path / "one" / "throughput_synthetic_point.png"));
    // The reference has no accuracy against itself: no error chart, and no failure for it.
    CHECK_FALSE(fs::exists(folder.path / "one" / "error_vs_throughput_synthetic_point_L1.png"));

    const fs::path bad = folder.write("bad.csv", "# cpu_model = x\nscene,method\nsynthetic,exact\n");
    CHECK(run_plot(bad, folder.path / "bad") == 1);
    std::ifstream log(folder.path / "bad" / "log.txt");
    const std::string message((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    CHECK(message.find("bad.csv") != std::string::npos);
    CHECK(message.find("missing columns") != std::string::npos);
}

TEST_CASE("plot.py charts frame times where frames were timed, and only the error charts asked for", "[bench]") {
    testing::TempFolder folder;
    std::ostringstream out;
    CsvWriter csv(out, header_entries(MachineDescription{}), measurement_columns());
    for (const std::string method : {"opencl-exact", "gouraud"}) {
        for (int lights = 1; lights <= 64; lights *= 4) {
            Measurement m = made_up_point("bunny", method, "point", lights, 320, 240, 2);
            m.part = "sweep";
            m.note = "made up, with a comma";
            const double seconds = 1e-4 * lights * (method == "gouraud" ? 0.1 : 1.0);
            m.shade_seconds = summarize({seconds, seconds * 1.2});
            m.frame_seconds = summarize({seconds + 0.01, seconds + 0.012});
            AccuracyMetrics a;
            a.max_abs_error = method == "gouraud" ? 0.1 : 1e-6;
            m.accuracy = a;
            csv.write_row(measurement_row(m));
        }
        // A point the budget skipped: a row without numbers, which the charts leave out.
        Measurement skipped;
        skipped.scene = "bunny";
        skipped.method = method;
        skipped.light_kind = "point";
        skipped.lights = 256;
        skipped.note = "not measured: over the budget";
        csv.write_row(measurement_row(skipped));
    }
    // One repetition: median, min and max are one number, and the rate recomputed from the
    // rounded time falls a hair below the rate in the file, which must not draw a negative bar.
    Measurement once = made_up_point("bunny", "flat", "point", 16, 320, 240, 2);
    once.shade_seconds = summarize({0.00160160481444333});
    once.frame_seconds = summarize({0.0116016048144433});
    csv.write_row(measurement_row(once));
    const fs::path file = folder.write("frames.csv", out.str());
    const fs::path charts = folder.path / "charts";
    fs::create_directories(charts);
    const std::string command = std::string(PHONGCL_PLOT_SCRIPT) + " '" + file.string() + "' --out '" +
                                charts.string() + "' --error-lights 4,64 > '" + (charts / "log.txt").string() +
                                "' 2>&1";
    const int status = std::system(command.c_str());
    REQUIRE(WIFEXITED(status));
    REQUIRE(WEXITSTATUS(status) == 0);
    CHECK(nonempty_png(charts / "frame_time_bunny_point.png"));
    CHECK(nonempty_png(charts / "throughput_bunny_point.png"));
    CHECK(nonempty_png(charts / "error_vs_throughput_bunny_point_L4.png"));
    CHECK(nonempty_png(charts / "error_vs_throughput_bunny_point_L64.png"));
    CHECK_FALSE(fs::exists(charts / "error_vs_throughput_bunny_point_L1.png"));
    CHECK_FALSE(fs::exists(charts / "error_vs_throughput_bunny_point_L256.png"));
}

TEST_CASE("plot.py draws the many-light charts from a many-light results file", "[bench]") {
    MachineDescription machine;
    machine.cpu_model = "Sample CPU";
    std::ostringstream out;
    CsvWriter csv(out, header_entries(machine), many_lights_columns());
    for (const char* scene : {"floor", "bunny"})
        for (int lights : {256, 1024, 4096}) {
            for (double e : {double(NAN), 0.0, 1.0 / 510.0, 4.0 / 255.0}) {
                ManyLightsRow r;
                r.scene = scene;
                r.part = "many-lights";
                r.light_kind = "point";
                r.lights = lights;
                r.width = 320;
                r.height = 240;
                r.method = std::isnan(e) ? "dense" : "culled";
                r.error_budget = e;
                r.repetitions = 3;
                r.shading_s = 1e-4 * lights / (std::isnan(e) ? 1.0 : 1.0 + 100 * e);
                r.binning_s = std::isnan(e) ? 0.0 : 0.01;
                r.total_s = r.shading_s + r.binning_s;
                r.pixel_lights_per_s = 320.0 * 240.0 * lights / r.total_s;
                r.max_error_vs_dense = std::isnan(e) ? NAN : e / 2;
                csv.write_row(many_lights_row(r));
            }
        }
    ManyLightsRow skipped;  // a point not measured: no rate, nothing drawn
    skipped.scene = "floor";
    skipped.part = "many-lights";
    skipped.lights = 65536;
    skipped.method = "dense";
    skipped.note = "not run";
    csv.write_row(many_lights_row(skipped));
    testing::TempFolder folder;
    const fs::path file = folder.write("many_lights.csv", out.str());
    const fs::path charts = folder.path / "charts";
    REQUIRE(run_plot(file, charts) == 0);
    for (const char* scene : {"floor", "bunny"})
        for (const char* chart : {"many_lights_throughput_", "many_lights_time_split_", "many_lights_error_vs_throughput_"}) {
            const std::string name = std::string(chart) + scene + ".png";
            INFO(name);
            CHECK(nonempty_png(charts / name));
        }
}

TEST_CASE("plot.py draws the frame part's charts from a frames results file", "[bench]") {
    MachineDescription machine;
    machine.cpu_model = "Sample CPU";
    std::ostringstream out;
    CsvWriter csv(out, header_entries(machine), frames_columns());
    for (int lights : {1, 8, 64}) {
        FramesRow r;
        r.lights = lights;
        r.width = 320;
        r.height = 240;
        r.frames = 24;
        r.raster_ms = 2;
        r.shade_ms = 0.1 * lights;
        r.raster_shade_ms = r.raster_ms + r.shade_ms;
        r.raster_shade_fps = 1e3 / r.raster_shade_ms;
        r.encode_ms = 10;
        r.png_smallest_ms = 12;
        r.png_fastest_ms = 6;
        r.png_sequence_ms = 11;
        r.writer_threads = 2;
        r.png_core_writers_ms = 14;
        r.png_sequence_fps = 1e3 / r.png_sequence_ms;
        r.process_ms = 900;
        csv.write_row(frames_row(r));
    }
    testing::TempFolder folder;
    const fs::path file = folder.write("frames.csv", out.str());
    const fs::path charts = folder.path / "charts";
    REQUIRE(run_plot(file, charts) == 0);
    CHECK(nonempty_png(charts / "frames_per_second.png"));
    CHECK(nonempty_png(charts / "frames_time_split.png"));
}
