// Tests, stability: every method on every hard input of bench/stability_cases.h, against the
// double reference (bench/stability.h measures; phongcl_bench --parts stability tabulates).
//
// For every case and method: no output NaN or Inf, every colour in [0,1]. Then the error:
// where the case's condition (how far the reference moves under one-ulp perturbations of its
// inputs) and float's own rounding explain it, it must stay within that; where a method errs
// by more (by design, as Schlick's power or Gouraud's interpolation, or by its precision, as the
// half G-buffer far from the eye), the error measured by the committed run is held within 25%
// either way, so an improvement shows as clearly as a regression.
#include "bench/stability.h"
#include "support/test_runtime.h"
#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <sys/wait.h>

using namespace phongcl;
using namespace phongcl::bench;

namespace {

struct MeasuredError {
    const char* case_name;
    const char* method;
    double max_error;  // bench/results/stability.csv, max_error
};

// Generated from bench/results/stability.csv (the rows whose unexplained_error is above 0).
const MeasuredError kMeasured[] = {
    {"normal length, log2 length = -39", "opencl-power-schlick", 0.0192},
    {"normal length, log2 length = -39", "opencl-half-gbuffer", 0.000119},
    {"normal length, log2 length = -20", "opencl-power-table", 8.53e-05},
    {"normal length, log2 length = -20", "opencl-power-schlick", 0.0635},
    {"normal length, log2 length = -20", "opencl-half-gbuffer", 8.74e-05},
    {"normal length, log2 length = -1", "opencl-power-table", 0.000259},
    {"normal length, log2 length = -1", "opencl-power-schlick", 0.0599},
    {"normal length, log2 length = -1", "opencl-half-gbuffer", 0.000105},
    {"normal length, log2 length = 0", "opencl-power-schlick", 0.0624},
    {"normal length, log2 length = 0", "opencl-half-gbuffer", 8.57e-05},
    {"normal length, log2 length = 20", "opencl-power-table", 0.000112},
    {"normal length, log2 length = 20", "opencl-power-schlick", 0.068},
    {"normal length, log2 length = 20", "opencl-half-gbuffer", 7.85e-05},
    {"normal length, log2 length = 39", "opencl-power-schlick", 0.0581},
    {"normal length, log2 length = 39", "opencl-half-gbuffer", 9.12e-05},
    {"grazing light, N·L = 1e-07", "opencl-half-gbuffer", 0.35},
    {"grazing light, N·L = -1e-07", "opencl-half-gbuffer", 0.35},
    {"back faces, twoSide = 1", "opencl-power-table", 0.00016},
    {"back faces, twoSide = 1", "opencl-power-schlick", 0.0658},
    {"back faces, twoSide = 1", "opencl-half-gbuffer", 0.00026},
    {"back faces, twoSide = 1", "gouraud", 0.0701},
    {"back faces, twoSide = 1", "flat", 0.146},
    {"point light distance, d = 1e+08", "opencl-power-schlick", 0.0184},
    {"point light distance, d = 1e+08", "opencl-half-gbuffer", 8.18e-05},
    {"kc = 0 as d -> 0, d = 1e-10", "opencl-half-gbuffer", 0.97},
    {"kc = 0 as d -> 0, d = 1e-20", "opencl-half-gbuffer", 0.97},
    {"L lights of 1/L each, L = 1", "opencl-power-table", 0.000146},
    {"L lights of 1/L each, L = 1", "opencl-power-schlick", 0.0861},
    {"L lights of 1/L each, L = 1", "opencl-half-gbuffer", 0.000111},
    {"L lights of 1/L each, L = 16", "opencl-power-table", 9.72e-05},
    {"L lights of 1/L each, L = 16", "opencl-power-schlick", 0.0401},
    {"L lights of 1/L each, L = 16", "opencl-half-gbuffer", 8.77e-05},
    {"L lights of 1/L each, L = 256", "opencl-power-table", 5.18e-05},
    {"L lights of 1/L each, L = 256", "opencl-power-schlick", 0.0345},
    {"L lights of 1/L each, L = 256", "opencl-half-gbuffer", 8.83e-05},
    {"L lights of 1/L each, L = 4096", "opencl-power-table", 4.55e-05},
    {"L lights of 1/L each, L = 4096", "opencl-power-schlick", 0.0335},
    {"L lights of 1/L each, L = 4096", "opencl-half-gbuffer", 8.84e-05},
    {"L lights of 1/L each, L = 65536", "opencl-power-table", 4.55e-05},
    {"L lights of 1/L each, L = 65536", "opencl-power-schlick", 0.0337},
    {"L lights of 1/L each, L = 65536", "opencl-half-gbuffer", 9.09e-05},
    {"1,000 lights saturating together", "opencl-half-gbuffer", 0.00016},
    {"shininess, q = 0", "opencl-half-gbuffer", 6.63e-05},
    {"shininess, q = 0.001", "opencl-power-table", 0.344},
    {"shininess, q = 0.001", "opencl-power-schlick", 0.344},
    {"shininess, q = 0.001", "opencl-half-gbuffer", 0.344},
    {"shininess, q = 1", "opencl-half-gbuffer", 0.00019},
    {"shininess, q = 32", "opencl-power-table", 0.000494},
    {"shininess, q = 32", "opencl-power-schlick", 0.0648},
    {"shininess, q = 32", "opencl-half-gbuffer", 6.63e-05},
    {"shininess, q = 96.0784", "opencl-power-table", 0.00401},
    {"shininess, q = 96.0784", "opencl-power-schlick", 0.0444},
    {"shininess, q = 96.0784", "opencl-half-gbuffer", 9.05e-05},
    {"shininess, q = 128", "opencl-power-table", 0.00679},
    {"shininess, q = 128", "opencl-power-schlick", 0.056},
    {"shininess, q = 128", "opencl-half-gbuffer", 8.75e-05},
    {"shininess, q = 1000", "opencl-power-table", 0.134},
    {"shininess, q = 1000", "opencl-power-exp2-log2", 3.5e-05},
    {"shininess, q = 1000", "opencl-power-schlick", 0.0462},
    {"shininess, q = 1000", "opencl-half-gbuffer", 6.63e-05},
    {"shininess, q = 1000", "opencl-per-pixel", 3.5e-05},
    {"shininess, q = 1000", "cpp-loop", 3.5e-05},
    {"R·V = 1 - 1e-7, q = 1000", "opencl-power-table", 3.5e-05},
    {"R·V = 1 - 1e-7, q = 1000", "opencl-power-exp2-log2", 3.5e-05},
    {"R·V = 1 - 1e-7, q = 1000", "opencl-power-schlick", 3.5e-05},
    {"R·V = 1 - 1e-7, q = 1000", "opencl-per-pixel", 3.5e-05},
    {"R·V = 1 - 1e-7, q = 1000", "cpp-loop", 3.5e-05},
    {"R·V = -1e-7, q = 0", "opencl-half-gbuffer", 6.35e-05},
    {"R·V = -1e-7, q = 32", "opencl-half-gbuffer", 6.35e-05},
    {"spot exponent, e = 0", "opencl-power-table", 0.43},
    {"spot exponent, e = 0", "opencl-power-schlick", 0.43},
    {"spot exponent, e = 0", "opencl-half-gbuffer", 0.000145},
    {"spot exponent, e = 1", "opencl-power-table", 0.000608},
    {"spot exponent, e = 1", "opencl-power-schlick", 0.0624},
    {"spot exponent, e = 1", "opencl-half-gbuffer", 0.00014},
    {"spot exponent, e = 128", "opencl-power-table", 0.000452},
    {"spot exponent, e = 128", "opencl-power-schlick", 0.00291},
    {"spot exponent, e = 128", "opencl-half-gbuffer", 0.000192},
    {"spot cutoff, cutoff = 90", "opencl-power-table", 0.000607},
    {"spot cutoff, cutoff = 90", "opencl-power-schlick", 0.0586},
    {"spot cutoff, cutoff = 90", "opencl-half-gbuffer", 0.000165},
    {"spot cutoff, cutoff = 180", "opencl-power-table", 0.00061},
    {"spot cutoff, cutoff = 180", "opencl-power-schlick", 0.068},
    {"spot cutoff, cutoff = 180", "opencl-half-gbuffer", 0.000145},
    {"depth cue, z0 outside [zb, zf]", "opencl-power-table", 0.000545},
    {"depth cue, z0 outside [zb, zf]", "opencl-power-schlick", 0.00403},
    {"depth cue, z0 outside [zb, zf]", "opencl-half-gbuffer", 4.55e-05},
    {"depth cue, zf - zb = 1e-6", "opencl-power-table", 0.00196},
    {"depth cue, zf - zb = 1e-6", "opencl-power-schlick", 0.00543},
    {"depth cue, zf - zb = 1e-6", "opencl-half-gbuffer", 0.232},
    {"scene far from the origin, distance = 1000", "opencl-power-table", 0.000624},
    {"scene far from the origin, distance = 1000", "opencl-power-schlick", 0.0685},
    {"scene far from the origin, distance = 1000", "opencl-half-gbuffer", 0.000418},
    {"scene far from the origin, distance = 1000", "gouraud", 0.0831},
    {"scene far from the origin, distance = 1000", "flat", 0.124},
    {"scene far from the origin, distance = 100000", "opencl-power-table", 0.000627},
    {"scene far from the origin, distance = 100000", "opencl-power-schlick", 0.0685},
    {"scene far from the origin, distance = 100000", "opencl-half-gbuffer", 0.000492},
    {"scene far from the origin, distance = 100000", "gouraud", 0.0829},
    {"scene far from the origin, distance = 100000", "flat", 0.124},
    {"scene far from the origin, distance = 1e+06", "opencl-power-table", 0.00063},
    {"scene far from the origin, distance = 1e+06", "opencl-power-schlick", 0.0685},
    {"scene far from the origin, distance = 1e+06", "opencl-half-gbuffer", 0.000321},
    {"scene far from the origin, distance = 1e+06", "gouraud", 0.085},
    {"scene far from the origin, distance = 1e+06", "flat", 0.133},
    {"scene far from the origin, distance = 1e+07", "opencl-power-table", 0.000556},
    {"scene far from the origin, distance = 1e+07", "opencl-power-schlick", 0.0685},
    {"scene far from the origin, distance = 1e+07", "opencl-half-gbuffer", 0.000499},
    {"scene far from the origin, distance = 1e+07", "gouraud", 0.0622},
    {"scene far from the origin, distance = 1e+07", "flat", 0.103},
    {"tiny scene, size = 0.01", "opencl-power-table", 0.000624},
    {"tiny scene, size = 0.01", "opencl-power-schlick", 0.0685},
    {"tiny scene, size = 0.01", "opencl-half-gbuffer", 0.000514},
    {"tiny scene, size = 0.01", "gouraud", 0.0831},
    {"tiny scene, size = 0.01", "flat", 0.124},
    {"tiny scene, size = 0.0001", "opencl-power-table", 0.000627},
    {"tiny scene, size = 0.0001", "opencl-power-schlick", 0.0685},
    {"tiny scene, size = 0.0001", "opencl-half-gbuffer", 0.000575},
    {"tiny scene, size = 0.0001", "gouraud", 0.0831},
    {"tiny scene, size = 0.0001", "flat", 0.124},
    {"tiny scene, size = 1e-06", "opencl-power-table", 0.000623},
    {"tiny scene, size = 1e-06", "opencl-power-schlick", 0.0685},
    {"tiny scene, size = 1e-06", "opencl-half-gbuffer", 0.0114},
    {"tiny scene, size = 1e-06", "gouraud", 0.0831},
    {"tiny scene, size = 1e-06", "flat", 0.124},
    {"distance from the eye, d = 100", "opencl-power-table", 0.000248},
    {"distance from the eye, d = 100", "opencl-power-schlick", 0.0482},
    {"distance from the eye, d = 100", "opencl-half-gbuffer", 0.00514},
    {"distance from the eye, d = 1000", "opencl-power-table", 0.000249},
    {"distance from the eye, d = 1000", "opencl-power-schlick", 0.0482},
    {"distance from the eye, d = 1000", "opencl-half-gbuffer", 0.031},
    {"distance from the eye, d = 2048", "opencl-power-table", 0.000248},
    {"distance from the eye, d = 2048", "opencl-power-schlick", 0.0482},
    {"distance from the eye, d = 2048", "opencl-half-gbuffer", 0.115},
    {"distance from the eye, d = 4096", "opencl-power-schlick", 0.0482},
    {"distance from the eye, d = 4096", "opencl-half-gbuffer", 0.115},
    {"distance from the eye, d = 16384", "opencl-power-schlick", 0.0482},
    {"distance from the eye, d = 16384", "opencl-half-gbuffer", 0.115},
    {"distance from the eye, d = 65504", "opencl-power-schlick", 0.0482},
    {"distance from the eye, d = 65504", "opencl-half-gbuffer", 0.115},
    {"distance from the eye, d = 70000", "opencl-power-schlick", 0.0482},
    {"distance from the eye, d = 70000", "opencl-half-gbuffer", 0.384},
    {"highlight inside a large triangle, tessellation = 1", "opencl-power-table", 0.00324},
    {"highlight inside a large triangle, tessellation = 1", "opencl-power-schlick", 0.0945},
    {"highlight inside a large triangle, tessellation = 1", "opencl-half-gbuffer", 0.000511},
    {"highlight inside a large triangle, tessellation = 1", "gouraud", 0.795},
    {"highlight inside a large triangle, tessellation = 1", "flat", 0.676},
    {"highlight inside a large triangle, tessellation = 4", "opencl-power-table", 0.00325},
    {"highlight inside a large triangle, tessellation = 4", "opencl-power-schlick", 0.0945},
    {"highlight inside a large triangle, tessellation = 4", "opencl-half-gbuffer", 0.000404},
    {"highlight inside a large triangle, tessellation = 4", "gouraud", 0.576},
    {"highlight inside a large triangle, tessellation = 4", "flat", 0.509},
    {"highlight inside a large triangle, tessellation = 16", "opencl-power-table", 0.00324},
    {"highlight inside a large triangle, tessellation = 16", "opencl-power-schlick", 0.0945},
    {"highlight inside a large triangle, tessellation = 16", "opencl-half-gbuffer", 0.000398},
    {"highlight inside a large triangle, tessellation = 16", "gouraud", 0.293},
    {"highlight inside a large triangle, tessellation = 16", "flat", 0.325},
    {"highlight inside a large triangle, tessellation = 64", "opencl-power-table", 0.00324},
    {"highlight inside a large triangle, tessellation = 64", "opencl-power-schlick", 0.0945},
    {"highlight inside a large triangle, tessellation = 64", "opencl-half-gbuffer", 0.000483},
    {"highlight inside a large triangle, tessellation = 64", "gouraud", 0.0738},
    {"highlight inside a large triangle, tessellation = 64", "flat", 0.155},
    {"denormal intermediates", "opencl-power-schlick", 0.00811},
    {"denormal intermediates", "opencl-half-gbuffer", 5.44e-05},
    {"denormal G-buffer values", "opencl-power-table", 6.58e-05},
    {"denormal G-buffer values", "opencl-power-schlick", 0.0665},
    {"many weak lights", "opencl-power-table", 3.88e-05},
    {"many weak lights", "opencl-power-schlick", 0.0258},
    {"many weak lights", "opencl-half-gbuffer", 0.000579},
};

const MeasuredError* measured(const std::string& case_name, const std::string& method) {
    for (const MeasuredError& m : kMeasured)
        if (case_name == m.case_name && method == m.method) return &m;
    return nullptr;
}

void check_method(const StabilityCase& c, const StabilityMethod& method, const StabilityReference& reference) {
    INFO("case '" << c.name << "', method " << method.name);
    const StabilityResult r = run_stability_method(test_runtime(), c, method, reference);
    if (!r.applies) {
        CHECK(method.rate != StabilityRate::per_pixel);
        CHECK_FALSE(c.renders_scene());
        return;
    }
    CHECK(r.non_finite == 0);
    CHECK(r.out_of_range == 0);
    CHECK(r.pixels > 0);
    INFO("max error " << r.max_error << ", condition " << r.condition << ", unexplained " << r.unexplained);
    if (const MeasuredError* m = measured(c.name, method.name)) {
        CHECK(r.max_error == Approx(m->max_error).epsilon(0.25));
    } else {
        CHECK(r.unexplained <= kFloatTolerance);
    }
}

std::vector<StabilityCase> cases_of(const std::string& group) {
    std::vector<StabilityCase> cases;
    for (StabilityCase& c : stability_cases())
        if (c.group == group) cases.push_back(std::move(c));
    return cases;
}

void check_group(const std::string& group, const std::vector<std::string>& method_names = {}) {
    const std::vector<StabilityCase> cases = cases_of(group);
    REQUIRE_FALSE(cases.empty());
    for (const StabilityCase& c : cases) {
        const StabilityReference reference = stability_reference(c);
        for (const StabilityMethod& method : stability_methods())
            if (method_names.empty() ||
                std::find(method_names.begin(), method_names.end(), method.name) != method_names.end())
                check_method(c, method, reference);
    }
}

}  // namespace

TEST_CASE("Every entry of the measured errors names a case and a method that exist", "[stability]") {
    const std::vector<StabilityCase> cases = stability_cases();
    for (const MeasuredError& m : kMeasured) {
        INFO(m.case_name << " / " << m.method);
        CHECK(std::any_of(cases.begin(), cases.end(), [&](const StabilityCase& c) { return c.name == m.case_name; }));
        CHECK_NOTHROW(stability_method_named(m.method));
    }
}

TEST_CASE("Stability (quick): the exact kernel and the C++ loop per pixel and Gouraud and flat on every hard input", "[stability]") {
    const std::vector<std::string> quick = {"opencl-exact", "cpp-loop", "gouraud", "flat"};
    for (const StabilityCase& c : quick_stability_cases()) {
        const StabilityReference reference = stability_reference(c);
        for (const std::string& name : quick) check_method(c, stability_method_named(name), reference);
    }
}

TEST_CASE("0^0 is 1 as OpenGL defines it: q = 0 gives the full highlight where R.V <= 0", "[stability]") {
    // The shininess case at q = 0, its last point: R.V = -0.3 for L = V = (0,0,1), N at half
    // of acos(-0.3) from +z, so N.L = cos(acos(-0.3)/2) = sqrt(0.35). Red, worked out by hand:
    // e + A ka + Ia ka + Id kd N.L + Is ks 0^0 = 0.02 + 0.1*0.2 + 0.05*0.2 + 0.7*0.6*sqrt(0.35) + 0.7*0.5.
    const double expected_red = 0.02 + 0.02 + 0.01 + 0.42 * std::sqrt(0.35) + 0.35;
    for (const StabilityCase& c : stability_cases()) {
        if (c.name != "shininess, q = 0") continue;
        const std::size_t last = c.gbuffer.pixel_count() - 1;
        const StabilityReference reference = stability_reference(c);
        CHECK(reference.color[last].r == Approx(expected_red).margin(1e-6));
        for (const char* name : {"opencl-exact", "opencl-per-pixel", "opencl-power-table",
                                        "opencl-power-exp2-log2", "opencl-power-schlick", "cpp-loop"}) {
            INFO(name);
            ShadedImage image;
            stability_method_named(name).make_shader(test_runtime())->shade(c.gbuffer, c.inputs,
                                                                              ShadeRequest{true, false, false}, image);
            CHECK(image.red[last] == Approx(expected_red).margin(1e-4));
        }
        return;
    }
    FAIL("no case named 'shininess, q = 0'");
}

TEST_CASE("A scene 1e6 units from the origin: float would move eye space by a hundredth and double keeps it", "[stability]") {
    for (const StabilityCase& c : stability_cases()) {
        if (c.name != "scene far from the origin, distance = 1e+06") continue;
        // Composing the camera's and the object's transforms in float loses 1e6 * 2^-24 and more;
        // the geometry stage composes them in double (camera_matrices.h).
        CHECK(float_eye_space_error(c) > 0.01);
        const StabilityResult r = run_stability_method(test_runtime(), c, stability_method_named("opencl-exact"),
                                                       stability_reference(c));
        CHECK(r.max_error < kHalfStep / 10.0);
        return;
    }
    FAIL("no case named 'scene far from the origin, distance = 1e+06'");
}

TEST_CASE("Stability of the normals cases: every method", "[stability][slow]") { check_group("normals"); }
TEST_CASE("Stability of the lights cases: every method", "[stability][slow]") { check_group("lights"); }
TEST_CASE("Stability of the powers cases: every method", "[stability][slow]") { check_group("powers"); }
TEST_CASE("Stability of the depth cue cases: every method", "[stability][slow]") { check_group("depth cue"); }
TEST_CASE("Stability of the scale cases: every method", "[stability][slow]") { check_group("scale"); }
TEST_CASE("Stability of the interpolation cases: every method", "[stability][slow]") { check_group("interpolation"); }
TEST_CASE("Stability of the denormal and non-finite G-buffer cases: every method", "[stability][slow]") {
    check_group("denormals");
}
TEST_CASE("Stability of light culling at its adversarial case: every method", "[stability][slow]") { check_group("culling"); }

namespace {

namespace fs = std::filesystem;

const fs::path kBenchDir = fs::path(PHONGCL_PLOT_SCRIPT).parent_path();
const fs::path kCommittedCsv = kBenchDir / "results" / "stability.csv";

// Runs a command with its output in `folder`/log.txt, shown when a check fails; its exit status.
int run_script(const std::string& command, const fs::path& folder) {
    const int status = std::system((command + " > '" + (folder / "log.txt").string() + "' 2>&1").c_str());
    std::ifstream log(folder / "log.txt");
    INFO(command << "\n" << std::string(std::istreambuf_iterator<char>(log), {}));
    REQUIRE(WIFEXITED(status));
    return WEXITSTATUS(status);
}

}  // namespace

TEST_CASE("The committed stability tables are what bench/stability_table.py writes from the committed CSV",
          "[stability][bench]") {
    const testing::TempFolder folder;
    const std::string script = "'" + (kBenchDir / "stability_table.py").string() + "'";
    CHECK(run_script(script + " '" + kCommittedCsv.string() + "' --check", folder.path) == 0);
    // A file that is not the stability part's is refused, naming it.
    std::ofstream(folder.path / "other.csv") << "a,b\n1,2\n";
    CHECK(run_script(script + " '" + (folder.path / "other.csv").string() + "' --check", folder.path) == 2);
}

TEST_CASE("plot.py draws a chart per stability family that varies a parameter", "[stability][bench][slow]") {
    const testing::TempFolder folder;
    CHECK(run_script("'" + std::string(PHONGCL_PLOT_SCRIPT) + "' '" + kCommittedCsv.string() + "' --out '" +
                         folder.path.string() + "'",
                     folder.path) == 0);
    for (const char* chart : {"stability_shininess.png", "stability_distance_from_the_eye.png",
                              "stability_scene_far_from_the_origin.png", "stability_highlight_inside_a_large_triangle.png"})
        CHECK(fs::file_size(folder.path / chart) > 10000);
}
