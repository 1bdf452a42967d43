// `phongcl render --frames`: the files a sequence writes, its refusals, and its interrupts.
#include "support/test_runtime.h"
#include "cli_runner.h"
#include "errors.h"
#include "image/background_image_writer.h"
#include "image/image_io.h"
#include "render/renderer.h"
#include "scene/animation.h"
#include "scene/scene.h"
#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <thread>

#include <spawn.h>
#include <sys/wait.h>

extern char** environ;

using namespace phongcl;
using phongcl::test::run_cli;
using phongcl::testing::TempFolder;
namespace fs = std::filesystem;

namespace {

const std::string kScene = R"({"image": {"width": 40, "height": 30},
  "lights": [{"position": [1, 1, 1, 0]}, {"position": [2, 0, 2, 1], "quadraticAttenuation": 0.1}],
  "objects": [{"mesh": "sphere", "transform": {"translate": [0.6, 0, 0]}}, {"mesh": "box", "transform": {"translate": [-1.2, 0, 0], "scale": [0.4, 0.8, 0.4]}}],
  "animation": {"lights": [{"light": 1, "keys": [{"time": 0, "position": [2, 0, 2, 1]}, {"time": 1, "position": [-2, 1, 2, 1]}]}]}})";

std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

std::vector<std::string> folder_names(const fs::path& folder) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// An 8-bit file's channels as the bytes it holds (the reader gives them as floats, x / 255).
std::vector<int> file_bytes(const fs::path& path) {
    const RgbImage image = read_rgb_image(path);
    std::vector<int> bytes;
    for (float c : image.rgb) bytes.push_back(int(std::lround(c * 255.0f)));
    return bytes;
}

// The 8-bit image render_scene makes of frame k, as R, G, B bytes.
std::vector<int> single_render_bytes(const Scene& scene, int k, int frames, std::optional<double> orbit,
                                     const RenderOptions& options) {
    const Frame frame = render_scene(test_runtime(), scene_at_frame(scene, k, frames, orbit), options,
                                     ShadeRequest{false, false, true});
    std::vector<int> bytes;
    for (std::uint32_t p : frame.image.rgba8)
        for (int c = 0; c < 3; ++c) bytes.push_back(int((p >> (8 * c)) & 0xFF));
    return bytes;
}

// Whether `pid` catches `signal` (SigCgt of /proc/PID/status), polled for up to 20 s.
bool wait_for_handler(pid_t pid, int signal) {
    for (int attempt = 0; attempt < 2000; ++attempt) {
        std::ifstream status("/proc/" + std::to_string(pid) + "/status");
        for (std::string line; std::getline(status, line);)
            if (line.rfind("SigCgt:", 0) == 0 && (std::stoull(line.substr(7), nullptr, 16) >> (signal - 1) & 1ull))
                return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
}

}  // namespace

TEST_CASE("render --frames writes every frame, each the single render of its scene", "[sequence][cli]") {
    TempFolder folder;
    const fs::path scene_file = folder.write("s.json", kScene);
    const Scene scene = load_scene(scene_file);
    struct Run {
        std::string options;
        RenderOptions render;
    };
    RenderOptions budget;
    budget.error_budget = 1.0 / 510;
    RenderOptions gouraud;
    gouraud.method = ShadingMethod::gouraud;
    for (const Run& run : {Run{"", RenderOptions{}}, Run{" --error-budget 0.00196078431372549", budget},
                           Run{" --method gouraud", gouraud}}) {
        INFO(run.options);
        const fs::path out = folder.path / "out";
        fs::remove_all(out);
        fs::create_directories(out);
        const auto result = run_cli("render " + quoted(scene_file) + " -o " + quoted(out / "f_%03d.png") +
                                    " --frames 4 --orbit 90" + run.options);
        REQUIRE(result.exit_code == 0);
        CHECK_THAT(result.output, Catch::Contains("frame 4/4"));
        CHECK_THAT(result.output, Catch::Contains("per frame: raster"));
        CHECK_THAT(result.output, Catch::Contains("encode"));
        CHECK(folder_names(out) == std::vector<std::string>{"f_000.png", "f_001.png", "f_002.png", "f_003.png"});
        for (int k = 0; k < 4; ++k) {
            INFO("frame " << k);
            CHECK(file_bytes(out / ("f_00" + std::to_string(k) + ".png")) ==
                  single_render_bytes(scene, k, 4, 90.0, run.render));
        }
    }
}

TEST_CASE("render --help documents --frames and --orbit", "[sequence][cli]") {
    const auto result = run_cli("render --help");
    CHECK(result.exit_code == 0);
    CHECK_THAT(result.output, Catch::Contains("--frames N"));
    CHECK_THAT(result.output, Catch::Contains("out_%04d.png"));
    CHECK_THAT(result.output, Catch::Contains("--orbit D"));
    CHECK_THAT(run_cli("--help").output, Catch::Contains("--frames N: a sequence"));
}

TEST_CASE("render --frames refuses bad patterns, counts and keys with exit 2 and writes nothing", "[sequence][cli]") {
    TempFolder folder;
    const std::string s = quoted(folder.write("s.json", kScene));
    const std::string bad_key = quoted(folder.write(
        "bad.json", R"({"animation": {"camera": [{"time": 0.5}, {"time": 0.25}]}})"));
    // Frame 0 was written, then the valid static light was blamed with no frame number.
    const std::string far_light = quoted(folder.write(
        "far.json", R"({"lights": [{"position": [0, 3, 0, 1]}], "objects": [{"mesh": "sphere"}],
            "animation": {"lights": [{"light": 0, "keys": [{"time": 0, "position": [0, 3, 0, 1]},
                                                           {"time": 1, "position": [3e38, 0, 3, 1]}]}]}})"));
    const std::string o = " -o " + quoted(folder.path / "f_%04d.png");
    struct Case {
        std::string arguments, message;
    };
    const std::vector<Case> cases = {
        {"render " + s + " -o " + quoted(folder.path / "f.png") + " --frames 3", "one frame number field"},
        {"render " + s + " -o " + quoted(folder.path / "f_%s.png") + " --frames 3", "'%s' is not a frame number field"},
        {"render " + s + " -o " + quoted(folder.path / "f_%d_%d.png") + " --frames 3", "more than one frame number"},
        {"render " + s + o + " --frames 0", "--frames wants a whole number of frames from 1"},
        {"render " + s + o + " --frames many", "--frames wants a whole number"},
        {"render " + s + o + " --orbit 90", "--orbit turns the camera over a sequence: it needs --frames"},
        {"render " + s + o + " --frames 2 --orbit north", "--orbit wants an angle"},
        {"render " + s + o + " --frames 2 --orbit 1e7",
         "--orbit wants an angle in degrees from -1000000 to 1000000 (e.g. 360, or -90), not '1e7'"},
        {"render " + s + o + " --frames 2 --gbuffer " + quoted(folder.path / "g.exr"), "not with --frames"},
        {"render " + s + " -o " + quoted(folder.path / "f_%d.xyz") + " --frames 2", "no image format"},
        {"render " + bad_key + o + " --frames 2", "animation.camera[1].time: must be later than the key before it"},
        {"render " + far_light + o + " --frames 3 --method reference",
         "far.json: animation.lights[0].keys[1].position: a positional light must lie within 2^60 of the eye; at this "
         "key's time (1) it lies 3e+38 from it"},
    };
    for (const Case& c : cases) {
        INFO(c.arguments);
        const auto result = run_cli(c.arguments);
        CHECK(result.exit_code == 2);
        CHECK_THAT(result.output, Catch::Contains(c.message));
    }
    CHECK(folder_names(folder.path) == std::vector<std::string>{"bad.json", "far.json", "s.json"});
}

TEST_CASE("A frame that cannot be written is reported on the first line, with no progress line for it",
          "[sequence][cli][robust]") {
    TempFolder folder;
    const std::string s = quoted(folder.write("s.json", kScene));
    const fs::path missing = folder.path / "nodir" / "f_%04d.png";
    const auto result = run_cli("render " + s + " -o " + quoted(missing) + " --frames 2 --method reference");
    CHECK(result.exit_code == 2);
    // The error is the whole of stderr: frame 0 never reached its file, so no "frame 1/2".
    CHECK(result.output == "phongcl: " + (folder.path / "nodir" / "f_0000.png").string() +
                               ": cannot write: No such file or directory\n");
    CHECK(folder_names(folder.path) == std::vector<std::string>{"s.json"});
}

TEST_CASE("An interrupted sequence stops after the frame in flight, its frames whole and no temporary left",
          "[sequence][cli][robust]") {
    TempFolder folder;
    // The reference shader on 200 lights at 160×120: a tenth of a second or so a frame.
    std::string lights;
    for (int i = 0; i < 200; ++i) lights += std::string(i ? "," : "") + R"({"position": [1, 1, 1, 0]})";
    const auto scene = folder.write("slow.json", R"({"image": {"width": 160, "height": 120}, "lights": [)" + lights +
                                                     R"(], "objects": [{"mesh": "sphere", "transform": {"scale": [3, 3, 3]}}]})");
    const int frames = 400;
    for (const int signal_number : {SIGINT, SIGTERM}) {
        INFO("signal " << signal_number);
        const fs::path out = folder.path / ("out" + std::to_string(signal_number));
        fs::create_directories(out);
        const std::string program = PHONGCL_CLI;
        std::vector<std::string> words = {program, "render", scene.string(), "-o", (out / "f_%04d.png").string(),
                                          "--frames", std::to_string(frames), "--method", "reference"};
        std::vector<char*> argv;
        for (auto& w : words) argv.push_back(w.data());
        argv.push_back(nullptr);
        pid_t child = 0;
        REQUIRE(::posix_spawn(&child, program.c_str(), nullptr, nullptr, argv.data(), environ) == 0);
        REQUIRE(wait_for_handler(child, signal_number));
        // Wait for the first frames to land, then interrupt in the middle of the sequence.
        for (int i = 0; i < 2000 && !fs::exists(out / "f_0002.png"); ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        ::kill(child, signal_number);
        int status = 0;
        REQUIRE(::waitpid(child, &status, 0) == child);
        REQUIRE(WIFEXITED(status));
        CHECK(WEXITSTATUS(status) == 128 + signal_number);
        // Only frames, numbered from 0 without a gap, each a whole image; no temporary.
        const std::vector<std::string> names = folder_names(out);
        REQUIRE(names.size() >= 3);
        CHECK(names.size() < std::size_t(frames));
        for (std::size_t k = 0; k < names.size(); ++k) {
            char expected[32];
            std::snprintf(expected, sizeof expected, "f_%04zu.png", k);
            REQUIRE(names[k] == expected);
            const RgbImage image = read_rgb_image(out / names[k]);
            CHECK(image.width == 160);
            CHECK(image.height == 120);
        }
    }
}

TEST_CASE("A sequence's fast PNG setting stores the same pixels as a single render's, as RGB", "[sequence][image]") {
    TempFolder folder;
    ShadedImage image;
    image.allocate(37, 5, ShadeRequest{false, false, true});
    for (std::size_t i = 0; i < image.pixel_count(); ++i)
        image.rgba8[i] = std::uint32_t(i * 7 % 256) | std::uint32_t(i * 13 % 256) << 8 |
                         std::uint32_t(i * 29 % 256) << 16 | 0xFF000000u;
    write_image(folder.path / "small.png", image, false, PngCompression::smallest);
    write_image(folder.path / "fast.png", image, false, PngCompression::fastest);
    const std::vector<int> small = file_bytes(folder.path / "small.png");
    CHECK(small == file_bytes(folder.path / "fast.png"));
    REQUIRE(small.size() == 3 * image.pixel_count());
    CHECK(small[3 * 20 + 0] == 20 * 7 % 256);
    CHECK(small[3 * 20 + 1] == 20 * 13 % 256);
    CHECK(small[3 * 20 + 2] == 20 * 29 % 256);
    CHECK(read_rgb_image(folder.path / "fast.png").width == 37);
}

TEST_CASE("Writer threads write every image handed over whole, and report a failed write by its file",
          "[sequence][image]") {
    TempFolder folder;
    auto frame = [](int k) {
        ShadedImage image;
        image.allocate(24, 16, ShadeRequest{false, false, true});
        for (std::size_t i = 0; i < image.pixel_count(); ++i) image.rgba8[i] = pack_rgba8(k / 16.0f, 0.5f, 0.0f);
        return image;
    };
    {
        BackgroundImageWriter writer(false, 3, PngCompression::fastest);
        for (int k = 0; k < 10; ++k) {
            ShadedImage image = frame(k);
            writer.submit(folder.path / ("w" + std::to_string(k) + ".png"), image);
            // Handed back: empty at first, then the planes of a written frame, for reuse.
            CHECK((image.rgba8.empty() || image.rgba8.size() == 24 * 16));
        }
        writer.finish();
        CHECK(writer.images_written() == 10);
        CHECK(writer.write_seconds() > 0);
    }
    for (int k = 0; k < 10; ++k) {
        INFO("image " << k);
        const std::vector<int> bytes = file_bytes(folder.path / ("w" + std::to_string(k) + ".png"));
        REQUIRE(bytes.size() == 3 * 24 * 16);
        CHECK(bytes[0] == int(quantize_unorm8(k / 16.0f)));
        CHECK(bytes[1] == 128);
    }
    BackgroundImageWriter writer(false, 2, PngCompression::fastest);
    ShadedImage image = frame(0);
    const fs::path missing = folder.path / "missing" / "x.png";
    writer.submit(missing, image);
    CHECK_THROWS_AS(writer.finish(), InputError);
    image = frame(1);
    writer.submit(missing, image);
    CHECK_THROWS_WITH(writer.finish(), Catch::Contains(missing.string()));
}
