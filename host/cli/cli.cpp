// The command line: argument parsing and the help texts.
#include "cli/cli.h"

#include "shading/kernel_variants.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <limits>
#include <set>

namespace phongcl {

namespace {

const char* kOverview =
    "usage: phongcl <command> [options]\n"
    "\n"
    "commands:\n"
    "  render SCENE -o OUT      render a scene file to an image (--frames N: a sequence of them)\n"
    "  shade GBUFFER -o OUT --scene SCENE\n"
    "                           shade a saved G-buffer (OpenEXR) with a scene's lights and materials\n"
    "  compare A B              report how two images differ\n"
    "  info                     list OpenCL platforms and devices, marking the one used\n"
    "\n"
    "`phongcl <command> --help` describes a command's options.\n"
    "Under mpirun (`mpirun -n R phongcl render ...`) render and shade split each frame into bands\n"
    "across the ranks, and render --frames deals the frames to them (docs/distributed.md).\n";

const char* kMethods = "phong (per pixel, default), gouraud (per vertex), flat (per face), reference (scalar double)";
// The variants' lines come from their table, so a new variant appears here by itself.
std::string kernel_help(const char* methods) {
    return std::string("  --kernel K          the OpenCL kernel that lights the ") + methods + "\n" +
           "                      (README.md, \"Cheaper methods\", charts what each costs and errs):\n" +
           kernel_variant_help();
}

const std::string kErrorBudget =
    "  --error-budget E    light culling: the largest error per pixel and RGB channel, in [0,1] units,\n"
    "                      that dropping far lights may add (0.00196 = 1/510, half an 8-bit step);\n"
    "                      default 0: only lights that add exactly nothing are skipped (phong only)\n";

const std::string kUnderMpirun =
    "under `mpirun -n R`: each rank renders a band of rows of the frame (balanced by predicted cost),\n"
    "  rank 0 gathers and writes the image, the same file one process writes; with --frames the\n"
    "  frames are dealt to the ranks (or each split, with more ranks than frames); each rank runs\n"
    "  PoCL on its share of the machine's cores unless POCL_MAX_PTHREAD_COUNT says (docs/distributed.md)\n";

// Every option, by its long name (-o is --output), and which commands take it: what the
// usage texts above list for each.
const char* const kOptions[] = {"--output", "--scene",  "--gbuffer", "--width",        "--height",
                                "--device", "--method", "--kernel",  "--hdr",          "--frames",
                                "--orbit",  "--fail",   "--error-budget"};

bool takes(Subcommand command, const std::string& option) {
    auto among = [&](std::initializer_list<const char*> names) {
        return std::any_of(names.begin(), names.end(), [&](const char* n) { return option == n; });
    };
    switch (command) {
    case Subcommand::render:
        return among({"--output", "--gbuffer", "--width", "--height", "--device", "--method", "--kernel", "--hdr",
                      "--frames", "--orbit", "--error-budget"});
    case Subcommand::shade:
        return among({"--output", "--scene", "--device", "--method", "--kernel", "--hdr", "--error-budget"});
    case Subcommand::compare:
        return among({"--fail"});
    case Subcommand::info:
        return among({"--device"});
    case Subcommand::help:
        break;
    }
    return false;
}

int parse_int(const std::string& option, const std::string& text) {
    char* end = nullptr;
    const long value = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || value <= 0 || value > 16384)
        throw UsageError(option + " wants a whole number from 1 to 16384, not '" + text + "'");
    return int(value);
}

// A sequence of 1 to a million frames (half an hour's film at 60 frames/s is 108,000).
int parse_frames(const std::string& option, const std::string& text) {
    char* end = nullptr;
    const long value = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || value < 1 || value > 1000000)
        throw UsageError(option + " wants a whole number of frames from 1 to 1000000, not '" + text + "'");
    return int(value);
}

double parse_angle(const std::string& option, const std::string& text) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    // A bound against a mistyped value, not a limit of the math: a million degrees is 2,778 turns.
    if (text.empty() || *end != '\0' || !std::isfinite(value) || std::abs(value) > 1e6)
        throw UsageError(option + " wants an angle in degrees from -1000000 to 1000000 (e.g. 360, or -90), not '" +
                         text + "'");
    return value;
}

double parse_double(const std::string& option, const std::string& text) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !(value >= 0) || value == std::numeric_limits<double>::infinity())
        throw UsageError(option + " wants a non-negative number, not '" + text + "'");
    return value;
}

// Whatever the name, the G-buffer is OpenEXR data: another extension would mislabel it.
bool has_exr_extension(const std::string& name) {
    std::string ext = std::filesystem::path(name).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".exr";
}

}  // namespace

std::string usage(std::optional<Subcommand> subcommand) {
    if (!subcommand) return kOverview;
    switch (*subcommand) {
    case Subcommand::render:
        return std::string("usage: phongcl render SCENE -o OUT [options]\n"
                           "  -o OUT              the image; its extension picks any format OpenImageIO writes (.png 8-bit, .exr float)\n"
                           "  --width W           override the scene's image width\n"
                           "  --height H          override the scene's image height\n"
                           "  --method M          ") + kMethods + "\n" + kernel_help("phong, gouraud and flat methods") +
               "  --device D          OpenCL device: P:D indices or part of its name (see `phongcl info`)\n"
               "  --hdr               store the sum before the clamp (.exr .hdr .tif .dpx .fits .rla: formats that store float)\n"
               "  --gbuffer FILE.exr  also save the G-buffer, every plane (a render without it stores only\n"
               "                      the planes its kernel reads)\n" + kErrorBudget +
               "  --frames N          render N frames in one process; OUT is a pattern with one frame\n"
               "                      number field, e.g. out_%04d.png (frame 7: out_0007.png); the scene's\n"
               "                      animation keys (docs/scene-format.md) move the camera and lights\n"
               "  --orbit D           with --frames: turn the camera D degrees (at most 1000000 either way)\n"
               "                      about its target over the sequence, D*k/N at frame k (360: a loop)\n" + kUnderMpirun;
    case Subcommand::shade:
        return "usage: phongcl shade GBUFFER.exr --scene SCENE -o OUT [options]\n"
               "  --scene SCENE       the scene whose lights and materials (matched by the file's names) shade the G-buffer\n"
               "  -o OUT              the image; its extension picks the format\n"
               "  --method M          phong (default) or reference\n" + kernel_help("phong method's pixels") +
               "  --device D          OpenCL device (see `phongcl info`)\n"
               "  --hdr               store the sum before the clamp (.exr .hdr .tif .dpx .fits .rla: formats that store float)\n" + kErrorBudget +
               kUnderMpirun;
    case Subcommand::compare:
        return "usage: phongcl compare A B [--fail T]\n"
               "  prints the largest and mean absolute difference, RMS, PSNR and the pixels that\n"
               "  differ by more than T (default 1/255, one 8-bit step); exit 0 when none do, 1 otherwise\n";
    case Subcommand::info:
        return "usage: phongcl info [--device D]\n"
               "  lists every OpenCL platform and device; '*' marks the one phongcl will use\n";
    case Subcommand::help:
        break;
    }
    return kOverview;
}

CliOptions parse_command_line(const std::vector<std::string>& args) {
    CliOptions options;
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") return options;

    const std::string& command = args[0];
    if (command == "render") options.subcommand = Subcommand::render;
    else if (command == "shade") options.subcommand = Subcommand::shade;
    else if (command == "compare") options.subcommand = Subcommand::compare;
    else if (command == "info") options.subcommand = Subcommand::info;
    else throw UsageError("unknown command '" + command + "' (see phongcl --help)");

    const std::string help_hint = " (see phongcl " + command + " --help)";
    std::vector<std::string> positional;
    std::set<std::string> given;  // each option's long name, once
    for (std::size_t i = 1; i < args.size(); ++i) {
        const std::string& arg = args[i];
        if (arg == "--help" || arg == "-h") {
            options.help = true;
            continue;
        }
        if (arg.empty() || arg[0] != '-') {
            positional.push_back(arg);
            continue;
        }
        const std::string name = arg == "-o" ? "--output" : arg;
        if (std::find(std::begin(kOptions), std::end(kOptions), name) == std::end(kOptions))
            throw UsageError("unknown option " + arg + help_hint);
        // An option a command does not read was silently ignored before: `shade --frames 3`
        // wrote one image under the pattern's literal name, and `shade --gbuffer G` no G-buffer.
        if (!takes(options.subcommand, name))
            throw UsageError(command + " does not take " + arg + help_hint);
        // The last of two used to win, so a typo in a long command line went unseen.
        if (!given.insert(name).second) throw UsageError(arg + " is given twice" + help_hint);
        auto value = [&]() -> const std::string& {
            if (i + 1 >= args.size()) throw UsageError(arg + " needs a value" + help_hint);
            return args[++i];
        };
        if (name == "--output") options.output = value();
        else if (name == "--scene") options.scene = value();
        else if (name == "--gbuffer") options.gbuffer_output = value();
        else if (name == "--width") options.width = parse_int(arg, value());
        else if (name == "--height") options.height = parse_int(arg, value());
        else if (name == "--device") options.device = value();
        else if (name == "--method") options.method = value();
        else if (name == "--kernel") options.kernel = value();
        else if (name == "--hdr") options.hdr = true;
        else if (name == "--frames") options.frames = parse_frames(arg, value());
        else if (name == "--orbit") options.orbit_degrees = parse_angle(arg, value());
        else if (name == "--fail") options.fail_threshold = parse_double(arg, value());
        else if (name == "--error-budget") {
            options.error_budget = parse_double(arg, value());
            if (options.error_budget > 1.0)
                throw UsageError("--error-budget wants a number in [0, 1] (1/510 is half an 8-bit step)" + help_hint);
        }
    }
    if (options.help) return options;

    auto expect_positional = [&](std::size_t count, const char* what) {
        if (positional.size() != count) throw UsageError(std::string("expected ") + what + help_hint);
    };
    switch (options.subcommand) {
    case Subcommand::render:
        expect_positional(1, "one scene file");
        if (options.output.empty()) throw UsageError("render needs -o OUT" + help_hint);
        options.input = positional[0];
        if (options.orbit_degrees && !options.frames)
            throw UsageError("--orbit turns the camera over a sequence: it needs --frames N" + help_hint);
        if (options.frames && !options.gbuffer_output.empty())
            throw UsageError("--gbuffer saves one frame's G-buffer: not with --frames" + help_hint);
        if (!options.gbuffer_output.empty() && !has_exr_extension(options.gbuffer_output))
            throw UsageError("--gbuffer " + options.gbuffer_output +
                             ": a G-buffer is an OpenEXR file, so its name must end in .exr" + help_hint);
        break;
    case Subcommand::shade:
        expect_positional(1, "one G-buffer file");
        if (options.output.empty()) throw UsageError("shade needs -o OUT" + help_hint);
        if (options.scene.empty()) throw UsageError("shade needs --scene SCENE" + help_hint);
        options.input = positional[0];
        break;
    case Subcommand::compare:
        expect_positional(2, "two image files");
        options.input = positional[0];
        options.second_input = positional[1];
        break;
    case Subcommand::info:
        expect_positional(0, "no file arguments");
        break;
    case Subcommand::help:
        break;
    }
    return options;
}

}  // namespace phongcl
