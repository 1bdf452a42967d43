// Benchmarks: the harness's pieces (statistics, accuracy, synthetic inputs, results file,
// progress, ceiling kernels) give the values worked out by hand.
#include "support/test_runtime.h"
#include "bench/accuracy.h"
#include "bench/ceilings.h"
#include "bench/csv_writer.h"
#include "bench/machine.h"
#include "bench/measurement.h"
#include "bench/progress.h"
#include "bench/statistics.h"
#include "bench/synthetic.h"
#include "bench_test_support.h"
#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

using namespace phongcl;
using namespace phongcl::bench;
using phongcl::test::made_up_point;

TEST_CASE("the median of an odd count is the middle value, of an even count the mean of the middle two", "[bench]") {
    const Summary odd = summarize({5.0, 1.0, 3.0});
    CHECK(odd.count == 3);
    CHECK(odd.median == 3.0);
    CHECK(odd.min == 1.0);
    CHECK(odd.max == 5.0);
    CHECK(odd.q1 == 2.0);
    CHECK(odd.q3 == 4.0);

    const Summary even = summarize({4.0, 1.0, 3.0, 2.0});
    CHECK(even.median == 2.5);
    // Positions 0.75 and 2.25 between the sorted values 1, 2, 3, 4.
    CHECK(even.q1 == 1.75);
    CHECK(even.q3 == 3.25);
    CHECK(even.relative_spread() == Approx(3.0 / 2.5));

    CHECK(summarize({7.0}).median == 7.0);
    CHECK_THROWS_AS(summarize({}), std::invalid_argument);
}

namespace {

// A 2x2 G-buffer whose last pixel is background, and an image of it with the given colors.
GBuffer two_by_two_with_background() {
    GBuffer g(2, 2);
    for (std::size_t i = 0; i < 3; ++i) g.material[i] = 0;
    return g;
}

ShadedImage image_of(const std::vector<glm::vec3>& colors) {
    ShadedImage image;
    image.allocate(2, 2, ShadeRequest{true, false, true});
    for (std::size_t i = 0; i < colors.size(); ++i) {
        image.red[i] = colors[i].r;
        image.green[i] = colors[i].g;
        image.blue[i] = colors[i].b;
        image.rgba8[i] = pack_rgba8(colors[i].r, colors[i].g, colors[i].b);
    }
    return image;
}

}  // namespace

TEST_CASE("accuracy metrics give the max error, RMSE, PSNR and differing share of covered pixels", "[bench]") {
    const GBuffer g = two_by_two_with_background();
    const ShadedImage reference = image_of({{0.2f, 0.4f, 0.6f}, {0.3f, 0.3f, 0.3f}, {0.5f, 0.5f, 0.5f}, {0, 0, 0}});
    // Pixel 0: red off by 0.25 (51 → 115 in 8 bits); pixel 1: off by 0.0001 (76.5 stays 77);
    // pixel 2: green off by 0.125 (128 → 96); the background pixel is off by 1 and ignored.
    const ShadedImage test =
        image_of({{0.45f, 0.4f, 0.6f}, {0.3001f, 0.3f, 0.3f}, {0.5f, 0.375f, 0.5f}, {1, 1, 1}});

    const AccuracyMetrics m = measure_accuracy(test, reference, g);
    CHECK(m.covered_pixels == 3);
    CHECK(m.max_abs_error == Approx(0.25).margin(1e-7));
    // Nine channels: squared errors 0.0625 + 1e-8 + 0.015625.
    const double mse = (0.0625 + 1e-8 + 0.015625) / 9.0;
    CHECK(m.rmse == Approx(std::sqrt(mse)).epsilon(1e-5));
    CHECK(m.psnr_db == Approx(10.0 * std::log10(1.0 / mse)).epsilon(1e-5));
    CHECK(m.differing_8bit_pixels == 2);
    CHECK(m.differing_8bit_share == Approx(2.0 / 3.0));

    SECTION("without rgba8 planes the float color is quantized the same way") {
        ShadedImage test_float = test, reference_float = reference;
        test_float.rgba8.clear();
        reference_float.rgba8.clear();
        CHECK(measure_accuracy(test_float, reference_float, g).differing_8bit_pixels == 2);
    }
}

TEST_CASE("identical images have no error and an infinite PSNR", "[bench]") {
    const GBuffer g = two_by_two_with_background();
    const ShadedImage image = image_of({{0.2f, 0.4f, 0.6f}, {0.3f, 0.3f, 0.3f}, {0.5f, 0.5f, 0.5f}, {0, 0, 0}});
    const AccuracyMetrics m = measure_accuracy(image, image, g);
    CHECK(m.max_abs_error == 0.0);
    CHECK(m.rmse == 0.0);
    CHECK(m.differing_8bit_share == 0.0);
    CHECK(m.psnr_db == std::numeric_limits<double>::infinity());
}

TEST_CASE("accuracy refuses images that are not the G-buffer's size", "[bench]") {
    const GBuffer g = two_by_two_with_background();
    ShadedImage small;
    small.allocate(1, 1, ShadeRequest{});
    const ShadedImage image = image_of({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}});
    CHECK_THROWS_AS(measure_accuracy(small, image, g), std::invalid_argument);
    ShadedImage no_color;
    no_color.allocate(2, 2, ShadeRequest{false, false, true});
    CHECK_THROWS_AS(measure_accuracy(image, no_color, g), std::invalid_argument);
}

TEST_CASE("the synthetic G-buffer is fully covered and finite, with unit-ish normals facing the viewer", "[bench]") {
    const int materials = 5;
    const GBuffer g = make_synthetic_gbuffer(64, 48, materials, 42);
    REQUIRE(g.pixel_count() == 64u * 48u);
    std::vector<int> uses(materials, 0);
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
        INFO("pixel " << i);
        REQUIRE(g.covered(i));
        REQUIRE(g.material[i] < std::uint32_t(materials));
        ++uses[g.material[i]];
        const glm::vec3 p(g.pos_x[i], g.pos_y[i], g.pos_z[i]);
        const glm::vec3 n(g.normal_x[i], g.normal_y[i], g.normal_z[i]);
        REQUIRE(std::isfinite(p.x + p.y + p.z + n.x + n.y + n.z));
        REQUIRE(-p.z >= kSyntheticNearestSurface);
        REQUIRE(-p.z <= kSyntheticFarthestSurface);
        REQUIRE(glm::length(n) >= 0.9f - 1e-5f);
        REQUIRE(glm::length(n) <= 1.1f + 1e-5f);
        REQUIRE(glm::dot(n, -p) > 0.0f);  // toward the eye at the origin
    }
    for (int count : uses) CHECK(count > 0);  // several materials, each one used
}

TEST_CASE("the synthetic G-buffer depends only on its seed", "[bench]") {
    const GBuffer a = make_synthetic_gbuffer(32, 16, 3, 7);
    const GBuffer b = make_synthetic_gbuffer(32, 16, 3, 7);
    const GBuffer c = make_synthetic_gbuffer(32, 16, 3, 8);
    CHECK(a.pos_z == b.pos_z);
    CHECK(a.normal_x == b.normal_x);
    CHECK(a.material == b.material);
    CHECK(a.pos_z != c.pos_z);
}

TEST_CASE("synthetic light sets have the asked count and kind, around the box of surfaces", "[bench]") {
    for (LightKind kind : {LightKind::point, LightKind::directional, LightKind::spot}) {
        INFO(to_string(kind));
        const std::vector<Light> lights = make_synthetic_lights(kind, 50, 3);
        REQUIRE(lights.size() == 50);
        for (const Light& light : lights) {
            CHECK(light.is_directional() == (kind == LightKind::directional));
            CHECK(light.is_spot() == (kind == LightKind::spot));
            CHECK(std::isfinite(light.position.x + light.position.y + light.position.z));
            // Intensities share 1/count, so fifty lights sum to the order of one.
            CHECK(light.diffuse.r <= 1.5f / 50 + 1e-6f);
            if (kind == LightKind::directional) {
                CHECK(glm::length(glm::vec3(light.position)) == Approx(1.0f));
            } else {
                const float d = glm::length(glm::vec3(light.position) - glm::vec3(0, 0, -4.5f));
                CHECK(d >= 2.0f - 1e-4f);
                CHECK(d <= 5.0f + 1e-4f);
            }
            if (kind == LightKind::spot) {
                CHECK(light.spot_cutoff >= 15.0f);
                CHECK(light.spot_cutoff <= 60.0f);
                CHECK(light.spot_exponent == std::floor(light.spot_exponent));
            }
        }
    }
    CHECK(parse_light_kind("spot") == LightKind::spot);
    CHECK_THROWS_AS(parse_light_kind("area"), std::invalid_argument);
}

TEST_CASE("synthetic materials cycle whole shininess, or half-integer ones on request", "[bench]") {
    const std::vector<Material> whole = make_synthetic_materials(6, 1);
    const std::vector<Material> half = make_synthetic_materials(6, 1, false);
    CHECK(whole[0].shininess == 1.0f);
    CHECK(whole[5].shininess == 128.0f);
    CHECK(half[3].shininess == 32.5f);
}

namespace {

MachineDescription sample_machine() {
    MachineDescription m;
    m.cpu_model = "Example CPU, 2 cores";
    m.cpu_cores = 2;
    m.opencl_platform_version = "OpenCL 3.0 PoCL 3.1";
    m.opencl_device = "pthread-cpu";
    m.opencl_device_version = "OpenCL 3.0 PoCL";
    m.opencl_driver_version = "3.1";
    m.compute_units = 2;
    m.fma_peak_gflops = 431.5;
    m.bandwidth_gbs = 70.25;
    return m;
}

}  // namespace

TEST_CASE("the CSV header carries the machine's keys, then the column names", "[bench]") {
    std::ostringstream out;
    CsvWriter csv(out, header_entries(sample_machine()), {"method", "rate"});
    csv.write_row({"cpp_loop, 2 threads", "1.5"});
    const std::string text = out.str();
    CHECK(text ==
          "# cpu_model = Example CPU, 2 cores\n"
          "# cpu_cores = 2\n"
          "# opencl_platform_version = OpenCL 3.0 PoCL 3.1\n"
          "# opencl_device = pthread-cpu\n"
          "# opencl_device_version = OpenCL 3.0 PoCL\n"
          "# opencl_driver_version = 3.1\n"
          "# compute_units = 2\n"
          "# fma_peak_gflops = 431.5\n"
          "# bandwidth_gbs = 70.25\n"
          "method,rate\n"
          "\"cpp_loop, 2 threads\",1.5\n");
    CHECK_THROWS_AS(csv.write_row({"only one"}), std::invalid_argument);
    CHECK_THROWS_AS(CsvWriter(out, {{"two words", "x"}}, {"a"}), std::invalid_argument);
}

TEST_CASE("CSV fields with commas or quotes are quoted, and numbers round-trip", "[bench]") {
    CHECK(csv_field("plain") == "plain");
    CHECK(csv_field("a,b") == "\"a,b\"");
    CHECK(csv_field("say \"hi\"") == "\"say \"\"hi\"\"\"");
    CHECK(format_number(0.1) == "0.1");
    CHECK(std::stod(format_number(1.0 / 3.0)) == Approx(1.0 / 3.0).epsilon(1e-9));
    CHECK(format_number(std::numeric_limits<double>::infinity()) == "inf");
    CHECK(format_number(std::nan("")) == "");
}

TEST_CASE("the CPU model and core count come from cpuinfo", "[bench]") {
    testing::TempFolder folder;
    const auto cpuinfo = folder.write("cpuinfo",
                                      "processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel name\t: AMD EPYC 9B45\n\n"
                                      "processor\t: 1\nmodel name\t: AMD EPYC 9B45\n");
    CHECK(read_cpu_model(cpuinfo) == "AMD EPYC 9B45");
    CHECK(count_cpu_cores(cpuinfo) == 2);
    CHECK(read_cpu_model(folder.path / "missing") == "unknown");
}

TEST_CASE("the machine description names this device's OpenCL versions", "[bench]") {
    ClRuntime& runtime = test_runtime();
    Ceilings ceilings;
    ceilings.fma.rate = 400;
    ceilings.copy.rate = 60;
    const MachineDescription m = describe_machine(runtime, ceilings);
    CHECK(m.opencl_platform_version.rfind("OpenCL ", 0) == 0);
    CHECK(m.opencl_device_version.rfind("OpenCL ", 0) == 0);
    CHECK(m.opencl_device == runtime.description().device_name);
    CHECK(m.cpu_cores >= 1);
    CHECK(m.fma_peak_gflops == 400);
    CHECK(m.bandwidth_gbs == 60);
}

TEST_CASE("a measurement row has one field per column, empty where nothing was measured", "[bench]") {
    Measurement m = made_up_point("synthetic", "cpp_loop", "point", 64, 100, 10, 2);
    m.shade_seconds = summarize({0.002, 0.001, 0.003});
    m.shininess = 96.078431;
    const std::vector<std::string> row = measurement_row(m);
    const std::vector<std::string>& columns = measurement_columns();
    REQUIRE(row.size() == columns.size());
    auto field = [&](const std::string& name) {
        for (std::size_t i = 0; i < columns.size(); ++i)
            if (columns[i] == name) return row[i];
        FAIL("no column " << name);
        return std::string();
    };
    CHECK(field("repetitions") == "3");
    CHECK(field("shade_s_median") == "0.002");
    CHECK(field("pixel_lights_per_s") == "32000000");  // 1000 pixels × 64 lights / 2 ms
    CHECK(field("frame_s_median").empty());
    CHECK(field("max_abs_error").empty());
    CHECK(field("shininess") == "96.078431");  // as asked for, not the float the kernels get

    m.shininess = std::numeric_limits<double>::quiet_NaN();
    CHECK(measurement_row(m)[std::size_t(std::find(columns.begin(), columns.end(), "shininess") - columns.begin())]
              .empty());
}

TEST_CASE("a results file reads back as written, quoted notes and trailing entries included", "[bench]") {
    std::ostringstream out;
    {
        CsvWriter csv(out, {{"cpu_model", "Sample CPU"}, {"fma_peak_gflops", "430"}}, {"method", "note", "rate"});
        csv.write_row({"exact", "plain", "1e9"});
        csv.write_row({"cpp-loop", "a note, with a comma and \"quotes\"", ""});
        csv.write_entry("run_seconds", "12.5");
    }
    std::istringstream in(out.str());
    const CsvContents back = read_csv(in, "sample.csv");
    CHECK(back.columns == std::vector<std::string>{"method", "note", "rate"});
    REQUIRE(back.rows.size() == 2);
    CHECK(back.rows[1][1] == "a note, with a comma and \"quotes\"");
    CHECK(back.rows[1][2].empty());
    REQUIRE(back.header.size() == 3);
    CHECK(back.header[0] == std::make_pair(std::string("cpu_model"), std::string("Sample CPU")));
    CHECK(back.header[2] == std::make_pair(std::string("run_seconds"), std::string("12.5")));

    std::istringstream short_row("a,b\n1,2\n3\n");
    CHECK_THROWS_WITH(read_csv(short_row, "short.csv"), Catch::Contains("short.csv: line 3"));
    CHECK_THROWS_AS(split_csv_line("\"open"), std::invalid_argument);
    CHECK(split_csv_line("a,,\"b\"\"c\"") == std::vector<std::string>{"a", "", "b\"c"});
}

TEST_CASE("a point not measured has a row with its reason and no numbers", "[bench]") {
    Measurement m = made_up_point("synthetic", "opencl-per-pixel", "point", 512, 1920, 1080, 2);
    m.part = "sweep";
    m.shininess = 32;
    m.note = "not measured: over the budget";
    const std::vector<std::string> row = measurement_row(m);
    const std::vector<std::string>& columns = measurement_columns();
    REQUIRE(row.size() == columns.size());
    for (std::size_t i = 0; i < columns.size(); ++i) {
        INFO(columns[i]);
        if (columns[i] == "note") CHECK(row[i] == m.note);
        else if (columns[i] == "part") CHECK(row[i] == "sweep");
        else if (columns[i] == "lights") CHECK(row[i] == "512");
        else if (columns[i] == "shininess") CHECK(row[i] == "32");  // an input, kept
        else if (i >= 7) CHECK(row[i].empty());
    }
}

TEST_CASE("the progress line estimates the time left from the rate so far", "[bench]") {
    CHECK(format_duration(0.25) == "250ms");
    CHECK(format_duration(42.4) == "42s");
    CHECK(format_duration(187) == "3m07s");
    CHECK(format_duration(7500) == "2h05m");

    std::ostringstream out;
    ProgressLine progress(400.0, out);
    progress.advance(100.0, "cpp_loop point L=64");
    // A quarter done in 30 s: three quarters left at that rate take 90 s.
    CHECK(progress.line("cpp_loop point L=64", 30.0) == "[ 25%] cpp_loop point L=64, 30s elapsed, about 1m30s left");
    CHECK(out.str().rfind("\r[ 25%] cpp_loop point L=64", 0) == 0);
    progress.advance(300.0, "done");
    CHECK(progress.line("done", 60.0) == "[100%] done, 1m00s elapsed");
    progress.finish();
    CHECK(out.str().back() == '\n');
}

TEST_CASE("the FMA ceiling kernel computes each chain as the host replays it", "[bench]") {
    const std::size_t work_items = 70;  // past 64, so the (16·g + k) mod 1024 start wraps
    const int iterations = 9;
    const float multiplier = 0.75f, addend = 0.125f;
    const std::vector<float> device = run_fma_kernel(test_runtime(), work_items, iterations, multiplier, addend);
    REQUIRE(device.size() == work_items * 16);
    for (std::size_t g = 0; g < work_items; ++g) {
        for (int j = 0; j < 16; ++j) {
            float sum = 0.0f;
            for (int k = 0; k < 16; ++k) {
                float a = float((16 * g + std::size_t(k)) % 1024) / 1024.0f + float(j) / 16384.0f;
                for (int i = 0; i < iterations; ++i) a = std::fma(a, multiplier, addend);
                sum = k == 0 ? a : sum + a;
            }
            INFO("work-item " << g << " lane " << j);
            REQUIRE(device[g * 16 + std::size_t(j)] == sum);
        }
    }
}

TEST_CASE("the copy ceiling kernel copies every float", "[bench]") {
    std::vector<float> source(16 * 37);
    for (std::size_t i = 0; i < source.size(); ++i) source[i] = float(i) * 0.5f - 100.0f;
    CHECK(run_copy_kernel(test_runtime(), source) == source);
    CHECK_THROWS_AS(run_copy_kernel(test_runtime(), std::vector<float>(15)), std::invalid_argument);
}

TEST_CASE("the ceilings are measured as work over the median kernel time", "[bench]") {
    CeilingOptions small;
    small.repetitions = 3;
    small.fma_iterations = 64;
    small.fma_work_items_per_compute_unit = 4;
    small.copy_bytes = 1 << 20;
    ClRuntime& runtime = test_runtime();
    const Ceilings c = measure_ceilings(runtime, small);
    CHECK(c.fma.seconds.count == 3);
    CHECK(c.fma.work_per_run == double(runtime.description().compute_units) * 4 * 64 * 512);
    CHECK(c.fma.rate == Approx(c.fma.work_per_run / c.fma.seconds.median * 1e-9));
    CHECK(c.copy.work_per_run == 2.0 * (1 << 20));
    CHECK(c.copy.rate == Approx(c.copy.work_per_run / c.copy.seconds.median * 1e-9));
    CHECK(c.fma.seconds.min > 0);
}
