// The command line: subcommands, their errors and exit codes, run as a user would.
#include "cli/cli.h"
#include "cli/render_settings.h"
#include "cli_runner.h"
#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <set>

using phongcl::test::run_cli;

namespace {

// The names of the files in `folder`.
std::set<std::string> files_in(const std::filesystem::path& folder) {
    std::set<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) names.insert(entry.path().filename().string());
    return names;
}

}  // namespace

TEST_CASE("info lists PoCL's CPU device and marks it as the one used", "[cli]") {
    const auto result = run_cli("info");
    REQUIRE(result.exit_code == 0);
    CHECK(result.output.find("* 0:0  Portable Computing Language") != std::string::npos);
}

TEST_CASE("a --device no platform has is the user's mistake: a message and exit code 2", "[cli]") {
    for (const char* command : {"info --device no-such-device", "info --device 9:9",
                                "render " PHONGCL_SCENE_DIR "/default.json -o unused.png --device no-such-device"}) {
        const auto result = run_cli(command);
        INFO(command << ": " << result.output);
        CHECK(result.exit_code == 2);
        CHECK(result.output.find("--device") != std::string::npos);
    }
}

TEST_CASE("every subcommand has its own --help", "[cli]") {
    for (const char* command : {"render", "shade", "compare", "info"}) {
        const auto result = run_cli(std::string(command) + " --help");
        CHECK(result.exit_code == 0);
        CHECK(result.output.find(std::string("usage: phongcl ") + command) != std::string::npos);
    }
}

TEST_CASE("command lines that make no sense exit 2 and say what is wrong", "[cli]") {
    CHECK(run_cli("frobnicate").exit_code == 2);
    CHECK(run_cli("render").output.find("expected one scene file") != std::string::npos);
    CHECK(run_cli("render scene.json").output.find("needs -o") != std::string::npos);
    CHECK(run_cli("render scene.json -o x.png --width -3").exit_code == 2);
    CHECK(run_cli("render scene.json -o x.png --bogus").output.find("unknown option --bogus") != std::string::npos);
    CHECK(run_cli("shade g.exr -o x.png").output.find("--scene") != std::string::npos);
}

TEST_CASE("each command takes the options its --help lists, each once, and refuses the others", "[cli]") {
    using phongcl::parse_command_line;
    using phongcl::Subcommand;
    // A value each option accepts; the options a command needs are in its base line.
    const std::vector<std::pair<std::string, std::vector<std::string>>> options = {
        {"-o", {"o.png"}},       {"--scene", {"s.json"}},  {"--gbuffer", {"g.exr"}},   {"--width", {"8"}},
        {"--height", {"8"}},     {"--device", {"0:0"}},    {"--method", {"phong"}},    {"--kernel", {"exact"}},
        {"--hdr", {}},           {"--frames", {"2"}},      {"--orbit", {"10"}},        {"--fail", {"0.1"}},
        {"--error-budget", {"0"}}};
    const std::vector<std::pair<Subcommand, std::vector<std::string>>> bases = {
        {Subcommand::render, {"render", "s.json", "-o", "o.png"}},
        {Subcommand::shade, {"shade", "g.exr", "--scene", "s.json", "-o", "o.png"}},
        {Subcommand::compare, {"compare", "a.png", "b.png"}},
        {Subcommand::info, {"info"}}};
    for (const auto& [command, base] : bases) {
        const std::string help = phongcl::usage(command);
        for (const auto& [option, value] : options) {
            INFO(base[0] << " " << option);
            // The help's option lines start with two spaces and the option, or it is in the
            // synopsis's brackets.
            const bool listed = help.find("\n  " + option + " ") != std::string::npos ||
                                help.find("[" + option + " ") != std::string::npos ||
                                help.find(" " + option + " OUT") != std::string::npos ||
                                help.find(" " + option + " SCENE") != std::string::npos;
            const bool in_base = std::find(base.begin(), base.end(), option) != base.end();
            std::vector<std::string> args = base;
            if (!in_base) {
                args.push_back(option);
                args.insert(args.end(), value.begin(), value.end());
                if (option == "--orbit") args.insert(args.end(), {"--frames", "2"});  // it needs a sequence
            }
            if (listed) {
                CHECK_NOTHROW(parse_command_line(args));
            } else {
                CHECK_FALSE(in_base);
                CHECK_THROWS_WITH(parse_command_line(args), Catch::Contains(base[0] + " does not take " + option));
            }
            if (!listed) continue;
            // Twice, even with the same value, is a mistake the last one used to hide.
            args.push_back(option);
            args.insert(args.end(), value.begin(), value.end());
            CHECK_THROWS_WITH(parse_command_line(args), Catch::Contains(option + " is given twice"));
        }
    }
    CHECK_THROWS_WITH(parse_command_line({"render", "s.json", "-o", "a.png", "--output", "b.png"}),
                      Catch::Contains("--output is given twice"));
}

TEST_CASE("an option its command does not take exits 2 and writes nothing", "[cli]") {
    const phongcl::testing::TempFolder folder;
    const std::string gbuffer = (folder.path / "g.exr").string(), pattern = (folder.path / "o_%04d.png").string();
    REQUIRE(run_cli("render " PHONGCL_SCENE_DIR "/default.json -o " + (folder.path / "x.png").string() +
                    " --width 32 --height 24 --gbuffer " + gbuffer).exit_code == 0);
    const auto before = files_in(folder.path);
    // Before, shade wrote one image named o_%04d.png here, and compare compared.
    for (const std::string& command : {"shade " + gbuffer + " --scene " PHONGCL_SCENE_DIR "/default.json -o " + pattern +
                                           " --frames 3",
                                       "compare " + gbuffer + " " + gbuffer + " --method phong",
                                       std::string("info --scene " PHONGCL_SCENE_DIR "/default.json")}) {
        INFO(command);
        const auto result = run_cli(command);
        CHECK(result.exit_code == 2);
        CHECK(result.output.find(" does not take --") != std::string::npos);
        CHECK(files_in(folder.path) == before);
    }
}

TEST_CASE("a render too large for memory is blamed on --width and --height when they set its size", "[cli]") {
    // A petabyte a pixel is more than any machine has; 128 bytes a pixel of one pixel is not.
    constexpr double kTooMuch = 1e15;
    phongcl::CliOptions options = phongcl::parse_command_line({"render", "s.json", "-o", "o.png"});
    CHECK_NOTHROW(phongcl::require_render_memory(options, 1, 1, phongcl::kRenderBytesPerPixel));
    try {
        phongcl::require_render_memory(options, 2, 3, kTooMuch);
        FAIL("not refused");
    } catch (const phongcl::InputError& e) {
        CHECK(e.file() == "s.json");
        CHECK(e.where() == "image");
        CHECK_THAT(e.reason(), Catch::StartsWith("a 2x3 render would need about ") && Catch::Contains("of memory"));
    }
    options = phongcl::parse_command_line({"render", "s.json", "-o", "o.png", "--width", "2"});
    CHECK_THROWS_WITH(phongcl::require_render_memory(options, 2, 3, kTooMuch),
                      Catch::StartsWith("--width 2: a 2x3 render would need about "));
    options = phongcl::parse_command_line({"render", "s.json", "-o", "o.png", "--width", "2", "--height", "3"});
    CHECK_THROWS_WITH(phongcl::require_render_memory(options, 2, 3, kTooMuch, "on rank 1"),
                      Catch::StartsWith("--width 2 --height 3: a 2x3 render's part on rank 1 would need about "));
    options = phongcl::parse_command_line({"render", "s.json", "-o", "o.png", "--height", "3"});
    CHECK_THROWS_AS(phongcl::require_render_memory(options, 2, 3, kTooMuch), phongcl::UsageError);
}

TEST_CASE("parse_command_line fills the options a render asks for", "[cli]") {
    const auto o = phongcl::parse_command_line(
        {"render", "s.json", "-o", "out.exr", "--width", "320", "--height", "200", "--method", "gouraud", "--hdr",
         "--kernel", "power-table"});
    CHECK(o.subcommand == phongcl::Subcommand::render);
    CHECK(o.input == "s.json");
    CHECK(o.output == "out.exr");
    CHECK(o.width == 320);
    CHECK(o.height == 200);
    CHECK(o.method == "gouraud");
    CHECK(o.kernel == "power-table");
    CHECK(o.hdr);
}

TEST_CASE("The error budget option is parsed, bounded to [0, 1], and refused where no kernel lights pixels", "[cli][culling]") {
    const auto o = phongcl::parse_command_line({"render", "s.json", "-o", "out.png", "--error-budget", "0.00196"});
    CHECK(o.error_budget == Approx(0.00196));
    CHECK(phongcl::parse_command_line({"shade", "g.exr", "--scene", "s.json", "-o", "o.png", "--error-budget", "0"})
              .error_budget == 0.0);
    CHECK(phongcl::parse_command_line({"render", "s.json", "-o", "out.png"}).error_budget == 0.0);
    const std::string render = "render " PHONGCL_SCENE_DIR "/default.json -o unused.png --error-budget ";
    for (const char* bad : {"-0.1", "2", "nan", "inf", "half"}) {
        INFO(bad);
        const auto result = run_cli(render + bad);
        CHECK(result.exit_code == 2);
        CHECK(result.output.find("--error-budget") != std::string::npos);
    }
    const auto gouraud = run_cli(render + "0.01 --method gouraud");
    CHECK(gouraud.exit_code == 2);
    CHECK(gouraud.output.find("--method phong only") != std::string::npos);
    CHECK(run_cli("render --help").output.find("--error-budget E") != std::string::npos);
    CHECK(run_cli("shade --help").output.find("--error-budget E") != std::string::npos);
}

TEST_CASE("HDR output with Gouraud or flat shading is the user's mistake, said as such", "[cli]") {
    for (const char* method : {"gouraud", "flat"}) {
        INFO(method);
        const auto result = run_cli(std::string("render " PHONGCL_SCENE_DIR "/default.json -o unused.exr --hdr --method ") + method);
        CHECK(result.exit_code == 2);
        CHECK(result.output.find("--hdr needs per-pixel lighting") != std::string::npos);
    }
}
