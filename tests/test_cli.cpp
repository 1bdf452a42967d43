// The command line: subcommands, their errors and exit codes, run as a user would.
#include "cli/cli.h"
#include "cli_runner.h"

#include <catch2/catch.hpp>

using phongcl::test::run_cli;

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
