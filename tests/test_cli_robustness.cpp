// The command line with hostile inputs: devices and FIFOs, outputs that are inputs, NaN images,
// failed writes and interrupts. Renders here use the reference method on tiny frames, so no
// kernel program is built.
#include "cli_runner.h"
#include "image/image_io.h"
#include "temp_files.h"
#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <limits>
#include <optional>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

using phongcl::test::run_cli;
using phongcl::testing::TempFolder;
namespace fs = std::filesystem;

namespace {

const std::string kScene = R"({"image": {"width": 16, "height": 12}, "objects": [{"mesh": "sphere"}]})";

std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

std::string file_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_exr(const fs::path& path, const std::vector<float>& rgb, int width, int height) {
    OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::FLOAT);
    auto out = OIIO::ImageOutput::create(path.string());
    REQUIRE(out);
    REQUIRE(out->open(path.string(), spec));
    REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, rgb.data()));
    REQUIRE(out->close());
}

// Everything in `folder` whose name holds ".tmp".
std::vector<std::string> temporaries(const fs::path& folder) {
    std::vector<std::string> found;
    for (const auto& entry : fs::recursive_directory_iterator(folder))
        if (entry.path().filename().string().find(".tmp") != std::string::npos) found.push_back(entry.path());
    return found;
}

}  // namespace

TEST_CASE("compare counts a NaN pixel as a difference", "[cli][robust]") {
    TempFolder folder;
    std::vector<float> clean(4 * 3 * 3, 0.5f);
    std::vector<float> with_nan = clean;
    with_nan[3 * 5 + 1] = std::numeric_limits<float>::quiet_NaN();  // pixel (1, 1), green
    write_exr(folder.path / "a.exr", clean, 4, 3);
    write_exr(folder.path / "b.exr", with_nan, 4, 3);
    const auto differ = run_cli("compare " + quoted(folder.path / "a.exr") + " " + quoted(folder.path / "b.exr"));
    CHECK(differ.exit_code == 1);  // was 0: ImageBufAlgo::compare skips NaN
    CHECK_THAT(differ.output, Catch::Contains("NaN pixels  1, the first at (1, 1)"));
    CHECK_THAT(differ.output, Catch::Contains("pixels over 0.00392157: 1 of 12"));
    const auto same = run_cli("compare " + quoted(folder.path / "a.exr") + " " + quoted(folder.path / "a.exr"));
    CHECK(same.exit_code == 0);
    CHECK_THAT(same.output, !Catch::Contains("NaN"));
}

TEST_CASE("compare reports a damaged or oversized PNG on one line, before reading its pixels", "[cli][robust]") {
    TempFolder folder;
    const auto good = folder.path / "good.png";
    {
        // Noise, so that the first 300 bytes end inside the pixel data.
        std::vector<unsigned char> pixels(64 * 64 * 3);
        std::uint32_t state = 12345;
        for (auto& p : pixels) p = static_cast<unsigned char>((state = state * 1664525u + 1013904223u) >> 24);
        OIIO::ImageSpec spec(64, 64, 3, OIIO::TypeDesc::UINT8);
        auto out = OIIO::ImageOutput::create(good.string());
        REQUIRE(out);
        REQUIRE(out->open(good.string(), spec));
        REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
        REQUIRE(out->close());
    }
    const std::string bytes = file_text(good);
    REQUIRE(bytes.size() > 2000);
    const auto truncated = folder.write("truncated.png", bytes.substr(0, 300));
    // libpng printed its own line and phongcl's message took three.
    auto result = run_cli("compare " + quoted(truncated) + " " + quoted(good));
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output,
               Catch::StartsWith("phongcl: " + truncated.string() + ": chunk IDAT: its header claims ") &&
                   Catch::EndsWith(" are left in the file before its CRC (a damaged or truncated PNG file)\n"));
    CHECK(std::count(result.output.begin(), result.output.end(), '\n') == 1);

    // Every chunk whole but no IEND: the header is all there is.
    const auto header_only = folder.write("header.png", bytes.substr(0, 33));
    result = run_cli("compare " + quoted(good) + " " + quoted(header_only));
    CHECK(result.exit_code == 2);
    CHECK(result.output == "phongcl: " + header_only.string() +
                               ": the PNG file ends after a chunk IHDR, before its IEND chunk (a truncated PNG file)\n");

    // 68 bytes whose header claims 100000x100000 pixels: OpenImageIO allocated 120 GB for them.
    const unsigned char huge[] = {
        0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00,
        0x01, 0x86, 0xa0, 0x00, 0x01, 0x86, 0xa0, 0x08, 0x02, 0x00, 0x00, 0x00, 0x27, 0x30, 0x9c, 0x9f, 0x00,
        0x00, 0x00, 0x0b, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0x60, 0x60, 0x00, 0x00, 0x00, 0x03, 0x00,
        0x01, 0xb8, 0xad, 0x3a, 0x63, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
    const auto big = folder.write("huge.png", std::string(reinterpret_cast<const char*>(huge), sizeof huge));
    result = run_cli("compare " + quoted(good) + " " + quoted(big));
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Catch::StartsWith("phongcl: " + big.string() +
                                                ": data window: 100000x100000 pixels: an image may be at most "
                                                "16384x16384 (this one would need ") &&
                                  Catch::EndsWith(" GiB of memory to load)\n") && !Catch::Contains("bad_alloc"));

    // Damage inside a chunk is left to OpenImageIO, whose three lines become one; libpng still
    // prints its own line first (docs/robustness.md).
    std::string damaged = bytes;
    for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 200; ++i) damaged[i] = char(damaged[i] ^ 0x5a);
    const auto bad = folder.write("damaged.png", damaged);
    result = run_cli("compare " + quoted(bad) + " " + quoted(good));
    CHECK(result.exit_code == 2);
    const auto ours = result.output.find("phongcl: ");
    REQUIRE(ours != std::string::npos);
    const std::string message = result.output.substr(ours);
    CHECK_THAT(message, Catch::StartsWith("phongcl: " + bad.string() + ": cannot read image: PNG read error: "));
    CHECK(std::count(message.begin(), message.end(), '\n') == 1);
    CHECK(message.back() == '\n');
}

TEST_CASE("Devices, FIFOs and directories are refused as inputs instead of read forever", "[cli][robust]") {
    TempFolder folder;
    const auto scene = folder.write("s.json", kScene);
    const auto fifo = folder.path / "pipe.exr";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    fs::create_symlink("/dev/zero", folder.path / "zero.exr");
    struct Case {
        std::string arguments;
        std::string message;
    };
    const std::vector<Case> cases = {
        {"shade /dev/zero --scene " + quoted(scene) + " -o " + quoted(folder.path / "o.png"),
         "/dev/zero: is a character device, not a regular G-buffer file"},
        {"shade " + quoted(folder.path / "zero.exr") + " --scene " + quoted(scene) + " -o " +
             quoted(folder.path / "o.png"),
         "is a character device"},
        {"shade " + quoted(fifo) + " --scene " + quoted(scene) + " -o " + quoted(folder.path / "o.png"),
         "is a FIFO (named pipe), not a regular G-buffer file"},
        {"compare /dev/zero " + quoted(fifo), "/dev/zero: is a character device, not a regular image file"},
        {"compare " + quoted(folder.path) + " /dev/zero", "is a directory, not a regular image file"},
        {"render /dev/zero -o " + quoted(folder.path / "o.png"), "not a regular scene file"},
        {"render " + quoted(fifo) + " -o " + quoted(folder.path / "o.png"), "is a FIFO"},
    };
    for (const auto& c : cases) {
        INFO(c.arguments);
        const auto result = run_cli(c.arguments);
        CHECK(result.exit_code == 2);
        CHECK_THAT(result.output, Catch::Contains(c.message));
    }
    CHECK_FALSE(fs::exists(folder.path / "o.png"));
}

TEST_CASE("An output that names an input, or the other output, is refused and the input kept", "[cli][robust]") {
    TempFolder folder;
    const auto scene = folder.write("s.json", kScene);
    fs::create_symlink(scene, folder.path / "link.json");
    const std::string s = quoted(scene);

    auto result = run_cli("render " + s + " -o " + s + " --method reference");
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Catch::Contains("-o " + scene.string() + " is the scene file: refusing to overwrite"));
    result = run_cli("render " + s + " -o " + quoted(folder.path / "link.json") + " --method reference");
    CHECK(result.exit_code == 2);
    result = run_cli("render " + s + " -o " + quoted(folder.path / "./x.exr") + " --gbuffer " +
                     quoted(folder.path / "x.exr") + " --method reference");
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Catch::Contains("is the -o image as well"));
    CHECK(file_text(scene) == kScene);
    CHECK_FALSE(fs::exists(folder.path / "x.exr"));

    // A real G-buffer, then shade asked to write over it.
    const auto gbuffer = folder.path / "g.exr";
    REQUIRE(run_cli("render " + s + " -o " + quoted(folder.path / "a.exr") + " --gbuffer " + quoted(gbuffer) +
                    " --method reference")
                .exit_code == 0);
    const std::string before = file_text(gbuffer);
    result = run_cli("shade " + quoted(gbuffer) + " --scene " + s + " -o " + quoted(gbuffer) + " --method reference");
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Catch::Contains("is the G-buffer file: refusing to overwrite"));
    CHECK(file_text(gbuffer) == before);
}

TEST_CASE("A failed write names the target file, not its temporary", "[cli][robust]") {
    TempFolder folder;
    const auto scene = folder.write("s.json", kScene);
    const auto target = folder.path / "missing" / "out.png";
    const auto result = run_cli("render " + quoted(scene) + " -o " + quoted(target) + " --method reference");
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Catch::Contains(target.string()));
    CHECK_THAT(result.output, !Catch::Contains(".tmp"));
    const auto gbuffer = folder.path / "missing" / "g.exr";
    const auto g = run_cli("render " + quoted(scene) + " -o " + quoted(folder.path / "ok.png") + " --gbuffer " +
                           quoted(gbuffer) + " --method reference");
    CHECK(g.exit_code == 2);
    CHECK_THAT(g.output, Catch::Contains(gbuffer.string() + ": cannot write the G-buffer"));
    CHECK_THAT(g.output, !Catch::Contains(".tmp"));
}

TEST_CASE("An interrupt removes the temporary file in flight and exits 128 + the signal, unless deferred",
          "[cli][robust]") {
    // Exit 0: the signal was kept for the loop to read; 128 + the signal: it ended the process.
    // A DeferredInterrupt keeps the first SIGINT, and SIGTERM unless told not to.
    enum class Deferral { none, every_signal, sigint_only };
    struct Case {
        Deferral deferral;
        int signal_number;
        bool kept;
    };
    const Case cases[] = {{Deferral::none, SIGINT, false},        {Deferral::none, SIGTERM, false},
                          {Deferral::every_signal, SIGINT, true}, {Deferral::every_signal, SIGTERM, true},
                          {Deferral::sigint_only, SIGINT, true},  {Deferral::sigint_only, SIGTERM, false}};
    TempFolder folder;
    for (const Case& c : cases) {
        INFO("deferral " << int(c.deferral) << ", signal " << c.signal_number);
        const auto temporary = folder.write(".out.tmp1_0.png", "half an image");
        const pid_t child = ::fork();
        REQUIRE(child >= 0);
        if (child == 0) {
            phongcl::install_interrupt_cleanup();
            const phongcl::InFlightTemporary in_flight(temporary);
            std::optional<phongcl::DeferredInterrupt> interrupt;
            if (c.deferral != Deferral::none) interrupt.emplace(c.deferral == Deferral::every_signal);
            ::raise(c.signal_number);
            ::_exit(interrupt && interrupt->signal() == c.signal_number ? 0 : 1);
        }
        int status = 0;
        REQUIRE(::waitpid(child, &status, 0) == child);
        REQUIRE(WIFEXITED(status));
        CHECK(WEXITSTATUS(status) == (c.kept ? 0 : 128 + c.signal_number));
        CHECK(fs::exists(temporary) == c.kept);
        fs::remove(temporary);
    }
}

namespace {

// Whether `pid` catches `signal`, read from the SigCgt mask of /proc/PID/status, polled for up
// to 20 s.
bool wait_for_handler(pid_t pid, int signal) {
    for (int attempt = 0; attempt < 2000; ++attempt) {
        std::ifstream status("/proc/" + std::to_string(pid) + "/status");
        for (std::string line; std::getline(status, line);)
            if (line.rfind("SigCgt:", 0) == 0 &&
                (std::stoull(line.substr(7), nullptr, 16) >> (signal - 1) & 1ull) != 0)
                return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
}

}  // namespace

TEST_CASE("phongcl interrupted during a render exits 130 and leaves the earlier image intact", "[cli][robust]") {
    TempFolder folder;
    // 200 lights on a frame-filling sphere, by the single-threaded reference shader: seconds,
    // long enough to interrupt.
    std::string lights;
    for (int i = 0; i < 200; ++i) lights += std::string(i ? "," : "") + R"({"position": [1, 1, 1, 0]})";
    const auto scene = folder.write("slow.json", R"({"image": {"width": 1024, "height": 1024}, "lights": [)" + lights +
                                                     R"(], "objects": [{"mesh": "sphere", "transform": {"scale": [3, 3, 3]}}]})");
    const auto target = folder.write("out.png", "the earlier image");
    const std::string program = PHONGCL_CLI;
    std::vector<std::string> words = {program, "render", scene.string(), "-o", target.string(), "--method", "reference"};
    std::vector<char*> argv;
    for (auto& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    pid_t child = 0;
    REQUIRE(::posix_spawn(&child, program.c_str(), nullptr, nullptr, argv.data(), environ) == 0);
    // Interrupt only once the handler is installed: before main() the default action would
    // kill the process, and loading the libraries can take a second on a busy machine.
    REQUIRE(wait_for_handler(child, SIGINT));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(child, SIGINT);
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    REQUIRE(WIFEXITED(status));  // by the handler, not killed by the signal
    CHECK(WEXITSTATUS(status) == 130);
    CHECK(file_text(target) == "the earlier image");
    CHECK(temporaries(folder.path).empty());
}

namespace {

// The names in `folder` (not below it), sorted.
std::vector<std::string> names_in(const fs::path& folder) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// The line that starts `output`.
std::string first_line(const std::string& output) { return output.substr(0, output.find('\n')); }

}  // namespace

TEST_CASE("An --hdr image whose sum overflows float is refused, counting its pixels; the clamped one is written",
          "[cli][robust]") {
    TempFolder folder;
    // Two lights of ambient 3e38 on a material of ambient 1: every covered pixel sums 6e38,
    // past float's 3.4e38, and the background stays finite.
    const auto scene = folder.write("inf.json", R"({"image": {"width": 32, "height": 24},
      "lights": [{"ambient": [3e38, 3e38, 3e38], "diffuse": [0, 0, 0], "specular": [0, 0, 0]},
                 {"ambient": [3e38, 3e38, 3e38], "diffuse": [0, 0, 0], "specular": [0, 0, 0]}],
      "objects": [{"mesh": "sphere", "material": {"ambient": [1, 1, 1]}}]})");
    const std::string s = quoted(scene);

    // Clamped, the same scene is finite: written, saturated where covered. Its G-buffer's mask
    // says which pixels the --hdr sum overflows at.
    const auto clamped = folder.path / "clamped.exr";
    const auto gbuffer = folder.path / "g.exr";
    REQUIRE(run_cli("render " + s + " -o " + quoted(clamped) + " --gbuffer " + quoted(gbuffer) + " --method reference")
                .exit_code == 0);
    auto in = OIIO::ImageInput::open(gbuffer.string());
    REQUIRE(in);
    const int mask_channel = in->spec().channelindex("mask");
    REQUIRE(mask_channel >= 0);
    std::vector<float> mask(32 * 24);
    REQUIRE(in->read_image(0, 0, mask_channel, mask_channel + 1, OIIO::TypeDesc::FLOAT, mask.data()));
    in.reset();
    const auto covered = std::size_t(std::count(mask.begin(), mask.end(), 1.0f));
    const auto first = std::size_t(std::find(mask.begin(), mask.end(), 1.0f) - mask.begin());
    REQUIRE(covered > 100);
    REQUIRE(covered < mask.size());
    const std::string expected = "--hdr: " + std::to_string(covered) + " of 768 pixels hold Inf or NaN, the first at x " +
                                 std::to_string(first % 32) + ", y " + std::to_string(first / 32) +
                                 ": the sum of the lights before the clamp overflows float";
    const phongcl::RgbImage image = phongcl::read_rgb_image(clamped);
    for (std::size_t i = 0; i < mask.size(); ++i) {
        INFO("pixel " << i);
        for (int c = 0; c < 3; ++c) {
            REQUIRE(std::isfinite(image.rgb[3 * i + c]));
            if (mask[i] == 1.0f) REQUIRE(image.rgb[3 * i + c] == 1.0f);
        }
    }

    const auto before = names_in(folder.path);
    struct Case {
        std::string arguments;
        fs::path target;
    };
    const std::vector<Case> cases = {
        {"render " + s + " -o " + quoted(folder.path / "inf.exr") + " --hdr --method reference", folder.path / "inf.exr"},
        {"render " + s + " -o " + quoted(folder.path / "inf.tif") + " --hdr --method reference", folder.path / "inf.tif"},
        {"render " + s + " -o " + quoted(folder.path / "f_%02d.exr") + " --hdr --frames 2 --method reference",
         folder.path / "f_00.exr"},
        {"shade " + quoted(gbuffer) + " --scene " + s + " -o " + quoted(folder.path / "shaded.exr") +
             " --hdr --method reference",
         folder.path / "shaded.exr"},
    };
    for (const Case& c : cases) {
        INFO(c.arguments);
        const auto result = run_cli(c.arguments);
        CHECK(result.exit_code == 2);
        CHECK(first_line(result.output).rfind("phongcl: " + c.target.string() + ": " + expected, 0) == 0);
        CHECK_THAT(result.output, Catch::Contains("without --hdr the clamped image is finite"));
        CHECK(names_in(folder.path) == before);  // no image, no temporary
    }
}

TEST_CASE("A render whose image cannot be written leaves no G-buffer either", "[cli][robust]") {
    TempFolder folder;
    const std::string s = quoted(folder.write("s.json", kScene));
    fs::create_directories(folder.path / "out");
    fs::create_directories(folder.path / "taken.png");
    const auto gbuffer = folder.path / "out" / "g.exr";
    struct Case {
        fs::path image;
        std::string reason;
    };
    const std::vector<Case> cases = {
        {folder.path / "nodir" / "o.png", "cannot write: No such file or directory"},
        {"/proc/phongcl-test-o.png", "cannot write: No such file or directory"},
        {folder.path / "taken.png", "cannot write: it is a directory"},
    };
    for (const Case& c : cases) {
        INFO(c.image);
        const auto result = run_cli("render " + s + " --gbuffer " + quoted(gbuffer) + " -o " + quoted(c.image) +
                                    " --method reference");
        CHECK(result.exit_code == 2);
        CHECK(first_line(result.output) == "phongcl: " + c.image.string() + ": " + c.reason);
        CHECK_FALSE(fs::exists(gbuffer));
        CHECK(temporaries(folder.path).empty());
    }
    // The other way round: a G-buffer that cannot be written leaves no image.
    const auto result = run_cli("render " + s + " --gbuffer " + quoted(folder.path / "nodir" / "g.exr") + " -o " +
                                quoted(folder.path / "out" / "o.png") + " --method reference");
    CHECK(result.exit_code == 2);
    CHECK_FALSE(fs::exists(folder.path / "out" / "o.png"));
    CHECK(names_in(folder.path / "out").empty());
}

TEST_CASE("Staged files are committed all together, or the ones already in place are undone", "[cli][robust]") {
    TempFolder folder;
    auto staged_text = [](const phongcl::StagedFile& file, const std::string& text) {
        std::ofstream(file.temporary(), std::ios::binary) << text;
    };
    {
        phongcl::StagedFile a(folder.path / "a.txt", "cannot write"), b(folder.path / "b.txt", "cannot write");
        staged_text(a, "A");
        staged_text(b, "B");
        phongcl::commit_staged({&a, &b});
    }
    CHECK(file_text(folder.path / "a.txt") == "A");
    CHECK(file_text(folder.path / "b.txt") == "B");
    fs::remove(folder.path / "a.txt");
    fs::remove(folder.path / "b.txt");
    {
        // b's rename fails (its temporary is gone) after a's has put a in place.
        phongcl::StagedFile a(folder.path / "a.txt", "cannot write"), b(folder.path / "b.txt", "cannot write");
        staged_text(a, "A");
        fs::remove(b.temporary());
        CHECK_THROWS_WITH(phongcl::commit_staged({&a, &b}),
                          Catch::Contains((folder.path / "b.txt").string() +
                                          ": cannot write: cannot rename the finished file into place: No such file "
                                          "or directory (written with it: " + (folder.path / "a.txt").string() +
                                          " removed again)"));
    }
    CHECK(names_in(folder.path).empty());
    {
        // The same with earlier files at both targets: a's comes back as it was, b's is untouched.
        std::ofstream(folder.path / "a.txt", std::ios::binary) << "earlier A";
        std::ofstream(folder.path / "b.txt", std::ios::binary) << "earlier B";
        phongcl::StagedFile a(folder.path / "a.txt", "cannot write"), b(folder.path / "b.txt", "cannot write");
        staged_text(a, "A");
        fs::remove(b.temporary());
        CHECK_THROWS_WITH(phongcl::commit_staged({&a, &b}),
                          Catch::EndsWith("(written with it: " + (folder.path / "a.txt").string() + " back as it was)"));
    }
    CHECK(file_text(folder.path / "a.txt") == "earlier A");
    CHECK(file_text(folder.path / "b.txt") == "earlier B");
    CHECK(names_in(folder.path) == std::vector<std::string>{"a.txt", "b.txt"});
}

TEST_CASE("A staged file passes over temporary names another writer holds, and leaves theirs alone",
          "[cli][robust]") {
    // Ranks on other hosts (or in other PID namespaces) can share this process's PID and so
    // its names: the names it would take next are made here first, as such a writer would.
    TempFolder folder;
    std::string first_name;
    {
        const phongcl::StagedFile probe(folder.path / "out.png", "cannot write", ".png");
        first_name = probe.temporary().filename().string();
    }
    // `.phongcl-PID-N.tmp.png`: the same PID and the next numbers.
    const std::size_t dash = first_name.rfind('-'), dot = first_name.find(".tmp");
    REQUIRE(dash != std::string::npos);
    REQUIRE(dot != std::string::npos);
    const std::string prefix = first_name.substr(0, dash + 1);
    const unsigned next = unsigned(std::stoul(first_name.substr(dash + 1, dot - dash - 1))) + 1;
    for (unsigned k = next; k < next + 3; ++k)
        std::ofstream(folder.path / (prefix + std::to_string(k) + ".tmp.png"), std::ios::binary) << "theirs";
    {
        phongcl::StagedFile file(folder.path / "out.png", "cannot write", ".png");
        CHECK(file.temporary().filename().string() == prefix + std::to_string(next + 3) + ".tmp.png");
        std::ofstream(file.temporary(), std::ios::binary) << "ours";
        phongcl::commit_staged({&file});
    }
    CHECK(file_text(folder.path / "out.png") == "ours");
    for (unsigned k = next; k < next + 3; ++k)
        CHECK(file_text(folder.path / (prefix + std::to_string(k) + ".tmp.png")) == "theirs");
}

TEST_CASE("--gbuffer takes only a .exr name, refused before the scene is read", "[cli][robust]") {
    TempFolder folder;
    const std::string s = quoted(folder.write("s.json", kScene));
    const std::string o = " -o " + quoted(folder.path / "o.png") + " --method reference";
    for (const std::string name : {"g.png", "g", "g.exr.png", "g.exr/"}) {
        INFO(name);
        const auto value = (folder.path / name).string();
        // A missing scene: the --gbuffer check comes first.
        const auto result = run_cli("render " + quoted(folder.path / "missing.json") + " --gbuffer '" + value + "'" + o);
        CHECK(result.exit_code == 2);
        CHECK(first_line(result.output) == "phongcl: --gbuffer " + value +
                                               ": a G-buffer is an OpenEXR file, so its name must end in .exr (see "
                                               "phongcl render --help)");
        CHECK(names_in(folder.path) == std::vector<std::string>{"s.json"});
    }
    // A per-pixel method too, found before the device is opened (here one that does not exist).
    const auto gouraud = run_cli("render " + s + " --gbuffer " + quoted(folder.path / "g.exr") + " -o " +
                                 quoted(folder.path / "o.png") + " --method gouraud --device no-such-device");
    CHECK(gouraud.exit_code == 2);
    CHECK(first_line(gouraud.output) == "phongcl: --gbuffer needs a per-pixel method (phong or reference)");
    CHECK(names_in(folder.path) == std::vector<std::string>{"s.json"});

    const auto upper = folder.path / "g.EXR";
    REQUIRE(run_cli("render " + s + " --gbuffer " + quoted(upper) + o).exit_code == 0);
    auto in = OIIO::ImageInput::open(upper.string());
    REQUIRE(in);
    CHECK(std::string(in->format_name()) == "openexr");
    CHECK(in->spec().channelindex("mask") >= 0);
}

TEST_CASE("Outputs with names up to NAME_MAX are written; a failed write says the system's reason", "[cli][robust]") {
    TempFolder folder;
    const std::string s = quoted(folder.write("s.json", kScene));
    const auto image = folder.path / (std::string(245, 'a') + ".png");     // 249 bytes
    const auto gbuffer = folder.path / (std::string(251, 'b') + ".exr");   // 255 bytes, NAME_MAX
    const auto result = run_cli("render " + s + " -o " + quoted(image) + " --gbuffer " + quoted(gbuffer) +
                                " --method reference");
    REQUIRE(result.exit_code == 0);
    const phongcl::RgbImage written = phongcl::read_rgb_image(image);
    CHECK(written.width == 16);
    CHECK(written.height == 12);
    auto in = OIIO::ImageInput::open(gbuffer.string());
    REQUIRE(in);
    CHECK(in->spec().width == 16);
    CHECK(names_in(folder.path) == std::vector<std::string>{image.filename().string(), gbuffer.filename().string(),
                                                           "s.json"});
    // One byte past NAME_MAX: refused before any rename, so the G-buffer of the render above,
    // which this one would replace, is left as it was (a rollback once removed it).
    const std::string earlier = file_text(gbuffer);
    const auto too_long = folder.path / (std::string(252, 'c') + ".png");
    const auto refused =
        run_cli("render " + s + " -o " + quoted(too_long) + " --gbuffer " + quoted(gbuffer) + " --method reference");
    CHECK(refused.exit_code == 2);
    CHECK(first_line(refused.output) == "phongcl: " + too_long.string() +
                                            ": cannot write: File name too long (its name has 256 bytes, its folder "
                                            "takes at most 255)");
    CHECK(file_text(gbuffer) == earlier);
    CHECK(names_in(folder.path) == std::vector<std::string>{image.filename().string(), gbuffer.filename().string(),
                                                           "s.json"});
}

namespace {

// phongcl given `words` under a file size limit of `limit` bytes (RLIMIT_FSIZE), with SIGXFSZ
// ignored: a write past the limit then fails with EFBIG, as one on a full disk fails with
// ENOSPC, where the same writer calls leave a file cut short. Its exit code and stderr (kept in
// `log`, which the limit allows: one line).
std::pair<int, std::string> run_cli_with_file_limit(std::vector<std::string> words, rlim_t limit, const fs::path& log) {
    words.insert(words.begin(), PHONGCL_CLI);
    std::vector<char*> argv;
    for (auto& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    const pid_t child = ::fork();
    if (child == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0) ::_exit(125);
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        const struct rlimit file_size {limit, limit};
        ::setrlimit(RLIMIT_FSIZE, &file_size);
        ::signal(SIGXFSZ, SIG_IGN);
        ::execv(argv[0], argv.data());
        ::_exit(126);
    }
    int status = 0;
    if (child < 0 || ::waitpid(child, &status, 0) != child || !WIFEXITED(status)) return {-1, ""};
    return {WEXITSTATUS(status), file_text(log)};
}

}  // namespace

TEST_CASE("A write cut short (a full disk, a file size limit) fails naming the file and the reason, in every "
          "format, and leaves nothing",
          "[cli][robust]") {
    // On a full disk the PNG writer reported success over an empty file, libjpeg ended the
    // process with its own message and left the temporary, TIFF blamed its format's size limit.
    TempFolder folder;
    const fs::path out = folder.path / "out";
    fs::create_directories(out);
    const auto scene = folder.write("s.json", R"({"image": {"width": 640, "height": 480}, "objects": [{"mesh": "sphere"}]})");
    struct Case {
        std::vector<std::string> options;
        std::string message;
    };
    const std::string too_large = ": cannot write: File too large\n";
    const Case cases[] = {
        {{"-o", (out / "a.png").string()}, (out / "a.png").string() + too_large},
        {{"-o", (out / "a.jpg").string()}, (out / "a.jpg").string() + too_large},
        {{"-o", (out / "a.exr").string(), "--hdr"}, (out / "a.exr").string() + too_large},
        {{"-o", (out / "a.tif").string()}, (out / "a.tif").string() + too_large},
        {{"-o", (out / "f_%d.png").string(), "--frames", "3"}, (out / "f_0.png").string() + too_large},
        // SGI's writer takes no proxy: the file is read back.
        {{"-o", (out / "a.sgi").string()},
         (out / "a.sgi").string() + ": cannot write: the file written does not read back as the image (is the disk full?)\n"},
    };
    for (const Case& c : cases) {
        std::vector<std::string> words = {"render", scene.string(), "--method", "reference"};
        words.insert(words.end(), c.options.begin(), c.options.end());
        INFO(c.options[1]);
        std::ofstream(out / "a.png") << "the earlier image";
        const auto [code, said] = run_cli_with_file_limit(words, 512, folder.path / "log.txt");
        CHECK(code == 2);
        CHECK(said == "phongcl: " + c.message);
        CHECK(names_in(out) == std::vector<std::string>{"a.png"});  // no image, no temporary
        CHECK(file_text(out / "a.png") == "the earlier image");
    }
    // The G-buffer beside an image that fits: neither is written.
    std::ofstream(out / "a.png") << "the earlier image";
    const auto [code, said] = run_cli_with_file_limit(
        {"render", scene.string(), "--method", "reference", "--width", "8", "--height", "6", "-o",
         (out / "small.png").string(), "--gbuffer", (out / "g.exr").string()},
        512, folder.path / "log.txt");
    CHECK(code == 2);
    CHECK(said == "phongcl: " + (out / "g.exr").string() + ": cannot write the G-buffer: File too large\n");
    CHECK(names_in(out) == std::vector<std::string>{"a.png"});
}
