// The command line: subcommands and their options, parsed without printing or exiting.
#pragma once

#include "errors.h"

#include <optional>
#include <string>
#include <vector>

namespace phongcl {

enum class Subcommand { render, shade, info, compare, help };

struct CliOptions {
    Subcommand subcommand = Subcommand::help;
    bool help = false;                  // --help after a subcommand: print its usage
    std::string input;                  // render: the scene; shade: the G-buffer EXR; compare: image A
    std::string second_input;           // compare: image B
    std::string scene;                  // shade: --scene
    std::string output;                 // -o
    std::string gbuffer_output;         // render: --gbuffer FILE.exr also saves the G-buffer
    std::optional<int> width, height;   // --width/--height override the scene's image size
    std::string device;                 // --device: "" = PoCL's CPU device
    std::string method = "phong";       // --method
    std::string kernel = "exact";       // --kernel: the OpenCL kernel variant (shading/kernel_plan.h)
    bool hdr = false;                   // --hdr: float formats get the sum before the clamp
    double fail_threshold = 1.0 / 255;  // compare --fail
    double error_budget = 0.0;          // render/shade --error-budget: light culling's error per pixel and channel
    std::optional<int> frames;          // render --frames N: a sequence, -o a pattern such as out_%04d.png
    std::optional<double> orbit_degrees;  // render --orbit D: the camera turns D degrees about its target
};

// Throws UsageError on anything it does not understand.
CliOptions parse_command_line(const std::vector<std::string>& args);

// The usage text: the program's overview, or one subcommand's.
std::string usage(std::optional<Subcommand> subcommand);

}  // namespace phongcl
