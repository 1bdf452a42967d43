// `mpirun -n R phongcl ...`: a frame's bands and a sequence's frames across the ranks of an MPI
// job on this one machine, against the single process's files byte for byte; and the faults
// (a bad input, a rank that dies, a rank whose OpenCL device fails at its start or that fails in
// the middle of its band). Built only with MPI.
// Every mpirun here is given Open MPI's two allow-root variables (CI runs as root in a container,
// where mpirun refuses to start without both).
#include "cli_runner.h"
#include "image/image_io.h"
#include "temp_folder.h"
#include "undimmed_lights_scene.h"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>

using phongcl::test::CliResult;
using phongcl::test::run_cli;
using phongcl::test::undimmed_lights_scene;
using phongcl::testing::TempFolder;
namespace fs = std::filesystem;

namespace {

std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

std::string scene(const std::string& name) { return quoted(fs::path(PHONGCL_SCENE_DIR) / name); }

const std::string kAllowRoot = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1";

// Under the sanitizer build (LSAN_OPTIONS set by CTest), LeakSanitizer unwinds every
// allocation fully: Open MPI's leaks at exit come from plugins already unloaded, which the
// fast unwinder cannot get past, so they would escape tests/sanitizers/lsan.supp.
std::string leak_options() {
    const char* options = std::getenv("LSAN_OPTIONS");
    return options ? " LSAN_OPTIONS='" + std::string(options) + ":fast_unwind_on_malloc=0'" : "";
}

// A job's limit: far above the few seconds a job of these tests takes, so a job that hangs
// fails its test (timeout's exit code, 124) instead of holding up the suite.
const std::string kJobTimeLimit = "timeout -k 10 150";

// Each rank's own exit code, printed after it as "rank exited N": mpirun's status tells only
// the first non-zero one. With the variable, mpirun waits for every rank to exit rather than
// killing the others once one exits non-zero.
const std::string kReportEachRank = R"(sh -c '"$0" "$@"; code=$?; echo "rank exited $code"; exit $code')";
const std::string kWaitForEveryRank = "OMPI_MCA_orte_abort_on_non_zero_status=0";

// `ranks` processes of phongcl under mpirun (two cores: --oversubscribe lets three share them),
// each started through `launcher` when one is given.
CliResult run_mpi(int ranks, const std::string& arguments, const std::string& environment = "",
                  const std::string& launcher = "") {
    const std::string command = kJobTimeLimit + " env " + kAllowRoot + leak_options() + " " + environment + " '" +
                                PHONGCL_MPIEXEC + "' -n " + std::to_string(ranks) + " --oversubscribe " + launcher +
                                " '" + PHONGCL_CLI + "' " + arguments + " 2>&1";
    CliResult result;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return result;
    char chunk[4096];
    while (std::fgets(chunk, sizeof chunk, pipe)) result.output += chunk;
    const int status = ::pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

std::string file_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Whether two files hold the same bytes (a plain bool: Catch would print binary files whole).
// An OpenEXR file's header holds the time it was written, so two of them are compared by
// OpenImageIO's idiff instead, every channel of every pixel exactly (-fail 0).
bool same_bytes(const fs::path& a, const fs::path& b) {
    if (a.extension() == ".exr")
        return std::system(("idiff -q -fail 0 -warn 0 " + quoted(a) + " " + quoted(b) + " >/dev/null 2>&1").c_str()) == 0;
    const std::string x = file_bytes(a), y = file_bytes(b);
    return !x.empty() && x == y;
}

int count_of(const std::string& text, const std::string& part) {
    int n = 0;
    for (std::size_t at = 0; (at = text.find(part, at)) != std::string::npos; at += part.size()) ++n;
    return n;
}

std::size_t files_in(const fs::path& folder) {
    return std::size_t(std::distance(fs::directory_iterator(folder), fs::directory_iterator()));
}


// Renders `arguments` (with -o OUT appended) in one process, then under mpirun with each of
// `rank_counts`; every job's file must be the single process's byte for byte.
void check_ranks_match_single(const std::string& arguments, const std::string& extension,
                              std::initializer_list<int> rank_counts = {1, 2, 3}) {
    const TempFolder folder;
    const fs::path single = folder.path / ("single" + extension);
    const CliResult one = run_cli(arguments + " -o " + quoted(single));
    INFO(one.output);
    REQUIRE(one.exit_code == 0);
    REQUIRE(fs::file_size(single) > 100);
    for (int ranks : rank_counts) {
        const fs::path out = folder.path / ("ranks" + std::to_string(ranks) + extension);
        const CliResult job = run_mpi(ranks, arguments + " -o " + quoted(out));
        INFO(ranks << " ranks: " << job.output);
        REQUIRE(job.exit_code == 0);
        CHECK(job.output.find(std::to_string(ranks) + " ranks") != std::string::npos);
        CHECK(same_bytes(out, single));
    }
}

}  // namespace

TEST_CASE("mpirun with 1, 2 and 3 ranks writes the single process's image byte for byte", "[mpi]") {
    SECTION("the default scene, 1, 2 and 3 ranks") {
        check_ranks_match_single("render " + scene("default.json") + " --width 160 --height 120", ".png");
    }
    SECTION("a mesh scene, the bunny, 3 ranks") {
        check_ranks_match_single("render " + scene("bunny.json") + " --width 200 --height 150", ".png", {3});
    }
    SECTION("the many-light scene, 2 ranks") {
        check_ranks_match_single("render " + scene("many_lights.json") + " --width 320 --height 200", ".png", {2});
    }
}

// With an error budget the bands decide light culling as the whole frame (shading/band_counts.h):
// at 640x400 and E = 0.05, a band of 2 or 3 deciding alone is culled or dense other than the
// whole frame, and its pixels are then only within E of the single process's.
TEST_CASE("mpirun with an error budget writes the single process's image byte for byte", "[mpi]") {
    check_ranks_match_single("render " + scene("many_lights.json") + " --width 640 --height 400 --error-budget 0.05",
                             ".png", {1, 2, 3});
}

// The other budgets, a frame that is culled, and one the look ahead sends to the dense kernel.
TEST_CASE("mpirun with error budgets: culled, dense and looked-ahead frames match the single process", "[mpi][slow]") {
    const std::string many = "render " + scene("many_lights.json");
    // Bands of 128 and 72 rows, and at 3 ranks an empty one.
    check_ranks_match_single(many + " --width 320 --height 200 --error-budget 0.00196078431372549", ".png", {3});
    check_ranks_match_single(many + " --width 256 --height 400 --error-budget 0.1", ".png", {2});
    check_ranks_match_single(many + " --width 200 --height 300 --error-budget 0.02 --hdr", ".exr", {3});
    const TempFolder folder;
    check_ranks_match_single("render " + quoted(folder.write("undimmed.json", undimmed_lights_scene())) +
                                 " --error-budget 0.00196078431372549",
                             ".png", {2});
}

// The other rank counts, planes and methods, once each: a few seconds of mpirun apiece (a
// minute under the sanitizers), so among the slow sweeps.
TEST_CASE("mpirun writes the single process's image for other rank counts, planes and methods", "[mpi][slow]") {
    check_ranks_match_single("render " + scene("bunny.json") + " --width 200 --height 150", ".png", {2});
    check_ranks_match_single("render " + scene("many_lights.json") + " --width 200 --height 150", ".png", {3});
    check_ranks_match_single("render " + scene("many_lights.json") + " --width 160 --height 100 --hdr", ".exr", {3});
    check_ranks_match_single("render " + scene("teapot.json") + " --width 120 --height 90 --method gouraud", ".png", {2});
    check_ranks_match_single("render " + scene("default.json") + " --width 120 --height 90 --method flat", ".png", {3});
}

TEST_CASE("mpirun shade of a saved G-buffer and render --gbuffer match the single process", "[mpi][slow]") {
    const TempFolder folder;
    const fs::path gbuffer = folder.path / "g.exr", gbuffer_job = folder.path / "g3.exr";
    const std::string render = "render " + scene("many_lights.json") + " --width 240 --height 150 -o ";
    REQUIRE(run_cli(render + quoted(folder.path / "a.png") + " --gbuffer " + quoted(gbuffer)).exit_code == 0);
    const CliResult job = run_mpi(3, render + quoted(folder.path / "b.png") + " --gbuffer " + quoted(gbuffer_job));
    INFO(job.output);
    REQUIRE(job.exit_code == 0);
    CHECK(same_bytes(gbuffer_job, gbuffer));

    const std::string shade = "shade " + quoted(gbuffer) + " --scene " + scene("many_lights.json") + " -o ";
    REQUIRE(run_cli(shade + quoted(folder.path / "shaded.png")).exit_code == 0);
    for (int ranks : {2, 3}) {
        const fs::path out = folder.path / ("shaded" + std::to_string(ranks) + ".png");
        const CliResult shaded = run_mpi(ranks, shade + quoted(out));
        INFO(ranks << " ranks: " << shaded.output);
        REQUIRE(shaded.exit_code == 0);
        CHECK(same_bytes(out, folder.path / "shaded.png"));
    }
}

TEST_CASE("mpirun --frames deals frames to ranks, or splits each frame when ranks outnumber them", "[mpi]") {
    const std::string sequence = "render " + scene("bunny.json") + " --width 120 --height 90 --orbit 90 ";
    for (const auto& [frames, ranks] : {std::pair{4, 2}, std::pair{2, 3}}) {
        const TempFolder folder;
        const std::string frames_option = "--frames " + std::to_string(frames);
        REQUIRE(run_cli(sequence + frames_option + " -o " + quoted(folder.path / "one_%d.png")).exit_code == 0);
        const CliResult job = run_mpi(ranks, sequence + frames_option + " -o " + quoted(folder.path / "job_%d.png"));
        INFO(frames << " frames on " << ranks << " ranks: " << job.output);
        REQUIRE(job.exit_code == 0);
        CHECK(job.output.find(frames >= ranks ? "frames dealt to ranks" : "each frame split into bands") !=
              std::string::npos);
        for (int k = 0; k < frames; ++k) {
            INFO("frame " << k);
            CHECK(same_bytes(folder.path / ("job_" + std::to_string(k) + ".png"),
                             folder.path / ("one_" + std::to_string(k) + ".png")));
        }
        CHECK(files_in(folder.path) == std::size_t(2 * frames));
    }
}

TEST_CASE("The help names what mpirun does", "[mpi]") {
    const CliResult help = run_mpi(2, "render --help");
    CHECK(help.exit_code == 0);
    CHECK(count_of(help.output, "usage: phongcl render") == 1);  // rank 0 alone prints it
    CHECK(help.output.find("docs/distributed.md") != std::string::npos);
}

TEST_CASE("Under mpirun a bad input is reported once, by rank 0, and every rank exits 2", "[mpi]") {
    const TempFolder folder;
    const fs::path bad = folder.write("bad.json", R"({"image": {"width": -3}})");
    const CliResult job = run_mpi(3, "render " + quoted(bad) + " -o " + quoted(folder.path / "out.png"));
    INFO(job.output);
    CHECK(job.exit_code == 2);
    CHECK(count_of(job.output, "image.width: must be in [1, 16384], got -3") == 1);
    CHECK(count_of(job.output, "phongcl: ") == 1);
    // mpirun names the first rank to exit non-zero; every rank's code was 2.
    CHECK(job.output.find("Exit code:    2") != std::string::npos);
    CHECK(files_in(folder.path) == 1);  // the scene alone
}

TEST_CASE("Under mpirun a rank that dies fails the job, named, with no file written", "[mpi]") {
    const TempFolder folder;
    const fs::path out = folder.path / "out.png";
    const CliResult job = run_mpi(3, "render " + scene("default.json") + " --width 64 --height 48 -o " + quoted(out),
                                  "PHONGCL_TEST_ABORT_RANK=1");
    INFO(job.output);
    CHECK(job.exit_code != 0);
    CHECK(job.output.find("process rank 1 with PID") != std::string::npos);  // mpirun's report
    CHECK(job.output.find("exited on signal 9") != std::string::npos);
    CHECK(files_in(folder.path) == 0);  // neither the image nor a temporary
}

TEST_CASE("Under mpirun a rank that dies or fails in a split sequence fails the job, with no frame written", "[mpi][slow]") {
    const TempFolder folder;
    const CliResult sequence = run_mpi(3, "render " + scene("default.json") + " --width 64 --height 48 --frames 2 -o " +
                                              quoted(folder.path / "f_%d.png"),
                                       "PHONGCL_TEST_ABORT_RANK=2");
    INFO(sequence.output);
    CHECK(sequence.exit_code != 0);
    CHECK(sequence.output.find("process rank 2 with PID") != std::string::npos);
    CHECK(files_in(folder.path) == 0);
    const CliResult usage = run_mpi(2, "render " + scene("default.json") + " --no-such-option");
    CHECK(usage.exit_code == 2);
    CHECK(count_of(usage.output, "--no-such-option") == 1);
    // A rank that fails at its culling counts in the first frame: every rank leaves the sequence.
    const CliResult failed = run_mpi(3, "render " + scene("many_lights.json") +
                                            " --width 320 --height 256 --error-budget 0.05 --frames 2 -o " +
                                            quoted(folder.path / "g_%d.png"),
                                     kWaitForEveryRank + " PHONGCL_TEST_FAIL_RANK=1:counts", kReportEachRank);
    INFO(failed.output);
    CHECK(count_of(failed.output, "rank exited 3") == 3);
    CHECK(count_of(failed.output, "rank exited") == 3);
    CHECK(count_of(failed.output, "phongcl: rank 1 of 3 failed (exit 3): frames 0 on were not written") == 1);
    CHECK(files_in(folder.path) == 0);
}

TEST_CASE("Ctrl-C on mpirun during a dealt sequence leaves whole frames and no temporary", "[mpi][slow]") {
    // mpirun turns SIGINT into SIGTERM to every rank and SIGKILL a second later: a rank that
    // waited out its frame in flight was killed inside its write. 4K float EXRs, about a second
    // to write each, left both ranks' temporaries in every try; with SIGTERM taken at once,
    // none in every try.
    const TempFolder folder;
    const fs::path log = folder.path / "job.log";
    const fs::path frames = folder.path / "frames";
    fs::create_directories(frames);
    const std::string job = kJobTimeLimit + " env " + kAllowRoot + leak_options() + " '" + PHONGCL_MPIEXEC +
                            "' -n 2 --oversubscribe '" + PHONGCL_CLI + "' render " + scene("default.json") +
                            " --width 3840 --height 2160 --hdr --frames 200 -o " + quoted(frames / "f_%04d.exr");
    // timeout hands the SIGINT on to mpirun. The second frame of rank 0 (frame 2) on disk: the
    // ranks are writing their next ones.
    const std::string script = job + " > " + quoted(log) + " 2>&1 & job=$!; for i in $(seq 1200); do [ -e " +
                               quoted(frames / "f_0002.exr") + " ] && break; sleep 0.1; done; kill -INT $job; wait $job";
    const fs::path script_file = folder.path / "interrupt.sh";
    std::ofstream(script_file) << script << "\n";
    const int status = std::system(("sh " + quoted(script_file)).c_str());
    INFO(file_bytes(log));
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) != 0);  // mpirun's own, not a finished sequence
    CHECK(WEXITSTATUS(status) != 124);  // not the time limit
    std::size_t written = 0;
    for (const auto& entry : fs::directory_iterator(frames)) {
        const std::string name = entry.path().filename().string();
        INFO(name);
        CHECK(name.find(".tmp") == std::string::npos);
        REQUIRE(name.rfind("f_", 0) == 0);
        const phongcl::RgbImage image = phongcl::read_rgb_image(entry.path());
        CHECK(image.width == 3840);
        CHECK(image.height == 2160);
        ++written;
    }
    CHECK(written >= 3);
    CHECK(written < 200);
}

TEST_CASE("Under mpirun a rank whose OpenCL device fails makes the job exit 3, naming it", "[mpi]") {
    const TempFolder folder;
    const fs::path out = folder.path / "out.png";
    const std::string render = " '" + std::string(PHONGCL_CLI) + "' render " + scene("default.json") +
                               " --width 64 --height 48 -o " + quoted(out);
    // Two application contexts: rank 0 as usual, rank 1 with no OpenCL device (PoCL lists none).
    const std::string command = "env " + kAllowRoot + leak_options() + " '" + PHONGCL_MPIEXEC + "' --oversubscribe -n 1" + render +
                                " : -n 1 env POCL_DEVICES=nonexistent" + render + " 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    REQUIRE(pipe);
    std::string output;
    char chunk[4096];
    while (std::fgets(chunk, sizeof chunk, pipe)) output += chunk;
    const int status = ::pclose(pipe);
    INFO(output);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 3);
    CHECK(output.find("phongcl: rank 1: no OpenCL platform found") != std::string::npos);
    CHECK(output.find("phongcl: rank 1 of 2 failed (exit 3): nothing was written") != std::string::npos);
    CHECK(files_in(folder.path) == 0);
}

namespace {

// A rank that throws in the middle of its band (a device lost, an allocation refused) while
// the others carry on: at the culling counts, the others are in the counts' exchange; at the
// gather, in the gather. Every rank must leave at the next exchange with the failed rank's code.
struct FailingRank {
    int ranks, failing;
    const char* where;
    bool culled;            // the many-light scene culled (else the default scene, small)
    bool plain_mpirun_too;  // also as users run it: mpirun ends the job at the first rank's exit
};

void check_failing_ranks(std::initializer_list<FailingRank> cases) {
    const std::string culled = "render " + scene("many_lights.json") + " --width 320 --height 256 --error-budget 0.05";
    const std::string small = "render " + scene("default.json") + " --width 64 --height 48";
    for (const FailingRank& c : cases) {
        const TempFolder folder;
        const std::string render = (c.culled ? culled : small) + " -o " + quoted(folder.path / "out.png");
        const std::string fail = "PHONGCL_TEST_FAIL_RANK=" + std::to_string(c.failing) + ":" + c.where;
        const CliResult job = run_mpi(c.ranks, render, kWaitForEveryRank + " " + fail, kReportEachRank);
        INFO("rank " << c.failing << " of " << c.ranks << " fails at its " << c.where << ": " << job.output);
        CHECK(count_of(job.output, "rank exited 3") == c.ranks);  // none hung (a timeout prints none)
        CHECK(count_of(job.output, "rank exited") == c.ranks);
        const std::string failed = "this rank fails at its band's " + std::string(c.where);
        if (c.failing == 0) {
            // Rank 0 tells its own failure, once; nothing else is said.
            CHECK(count_of(job.output, "phongcl: PHONGCL_TEST_FAIL_RANK: " + failed) == 1);
            CHECK(count_of(job.output, "phongcl: ") == 1);
        } else {
            const std::string rank = std::to_string(c.failing);
            CHECK(count_of(job.output, "phongcl: rank " + rank + ": PHONGCL_TEST_FAIL_RANK: " + failed) == 1);
            CHECK(count_of(job.output, "phongcl: rank " + rank + " of " + std::to_string(c.ranks) +
                                           " failed (exit 3): nothing was written") == 1);
            CHECK(count_of(job.output, "phongcl: ") == 2);
        }
        CHECK(files_in(folder.path) == 0);  // neither the image nor a temporary
        if (c.plain_mpirun_too) {
            const CliResult plain = run_mpi(c.ranks, render, fail);
            INFO("plain mpirun: " << plain.output);
            CHECK(plain.exit_code == 3);
            CHECK(files_in(folder.path) == 0);
        }
    }
}

}  // namespace

// Each exchange once, with a rank other than 0 failing at one and rank 0 at the other, each
// also under plain mpirun; the other ranks and rank counts are among the slow sweeps.
TEST_CASE("Under mpirun a rank that fails while shading or gathering ends the job: every rank exits 3", "[mpi]") {
    check_failing_ranks({{2, 1, "counts", true, true}, {3, 0, "gather", false, true}});
}

TEST_CASE("Under mpirun a rank that fails while shading or gathering ends the job, at other ranks and rank counts",
          "[mpi][slow]") {
    check_failing_ranks({{3, 2, "counts", true, false}, {3, 0, "counts", true, false}, {2, 1, "gather", false, false}});
}
