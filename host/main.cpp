// The phongcl command-line program: the only place that prints, catches and picks exit codes.
#include "cl/runtime.h"
#include "cli/cli.h"
#include "errors.h"
#include "gbuffer/gbuffer_exr.h"
#include "image/image_compare.h"
#include "image/frame_pattern.h"
#include "image/image_io.h"
#include "input_file.h"
#include "render/frame_sequence.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "temp_files.h"

#include <chrono>
#include <cstdio>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

using namespace phongcl;

// Exit codes, the error ladder of errors.h: 0 success, 1 a comparison found differences, 2 the
// user's mistake (command line, input file, --device), 3 the OpenCL device failed, 4 a bug in
// phongcl (a broken invariant, or an error nothing expected).
constexpr int kExitDifferent = 1;
constexpr int kExitUserError = 2;
constexpr int kExitDevice = 3;
constexpr int kExitInternal = 4;

int internal_error(const char* what) {
    std::fprintf(stderr,
                 "phongcl: internal error: %s\n"
                 "phongcl: this is a bug in phongcl, not in your input; please report it with the command line "
                 "and the files it read\n",
                 what);
    return kExitInternal;
}

// What an image file could not hold (write_image's note), said on stderr: the image was written.
// Refuses an output that is one of the program's inputs (or another output): writing it
// would destroy the input, or the first output, before the user sees any result.
void refuse_overwriting(const std::string& output, const char* option, const std::string& other,
                        const std::string& other_name) {
    if (!output.empty() && !other.empty() && same_file(output, other))
        throw UsageError(std::string(option) + " " + output + " is " + other_name +
                         ": refusing to overwrite it (name another file)");
}

// The memory a render holds per pixel: G-buffer, depth, shaded planes, the file's copy.
constexpr double kRenderBytesPerPixel = 128.0;
// A sequence also holds the frame its writer thread encodes: its shaded planes and the file's copy.
constexpr double kWrittenFrameBytesPerPixel = 32.0;

RenderOptions render_options(const CliOptions& options) {
    const std::optional<ShadingMethod> method = shading_method_from_name(options.method);
    if (!method)
        throw UsageError("--method " + options.method + ": not one of phong, gouraud, flat, reference");
    RenderOptions render;
    render.method = *method;
    try {
        render.kernel = kernel_variant_from_name(options.kernel);
    } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--kernel: ") + e.what());
    }
    render.error_budget = options.error_budget;
    if (options.error_budget > 0.0 && render.method != ShadingMethod::phong)
        throw UsageError("--error-budget applies to --method phong only (the kernels' per-pixel lighting)");
    // Gouraud and flat interpolate colours clamped per point: there is no sum before the clamp.
    if (options.hdr && render.method != ShadingMethod::phong && render.method != ShadingMethod::reference)
        throw UsageError("--hdr needs per-pixel lighting (--method phong or reference): " + options.method +
                         " interpolates colours already clamped");
    if (render.method == ShadingMethod::reference && options.kernel != "exact")
        throw UsageError("--kernel " + options.kernel + ": --method reference runs no kernel");
    return render;
}

// The progress line: rewritten in place on a terminal, a few times a second at most.
class SequenceProgressLine {
public:
    void operator()(const SequenceProgress& p) {
        const auto now = std::chrono::steady_clock::now();
        const bool last = p.frame + 1 == p.frames;
        if (!last && now - printed_ < std::chrono::milliseconds(250)) return;
        printed_ = now;
        const double rate = double(p.frame + 1) / std::max(p.elapsed_seconds, 1e-9);
        std::fprintf(stderr, "%sframe %d/%d  %.1f frames/s  %.0f s left%s", terminal_ ? "\r" : "", p.frame + 1,
                     p.frames, rate, double(p.frames - p.frame - 1) / rate, terminal_ ? "   " : "\n");
        std::fflush(stderr);
    }
    void end() const {
        if (terminal_) std::fputc('\n', stderr);
    }

private:
    const bool terminal_ = ::isatty(STDERR_FILENO) != 0;
    std::chrono::steady_clock::time_point printed_{};
};

// render --frames: every frame in this one process (render/frame_sequence.h).
int run_render_sequence(const CliOptions& options, const Scene& scene, const RenderOptions& render,
                        const ShadeRequest& request) {
    const FramePattern pattern(options.output, "-o");
    const int frames = *options.frames;
    // Each frame's name, checked before any work: none may be the scene file.
    for (int k = 0; k < frames; ++k) refuse_overwriting(pattern.name(k), "-o", options.input, "the scene file");
    ClRuntime runtime(options.device);
    SequenceSettings settings;
    settings.frames = frames;
    settings.orbit_degrees = options.orbit_degrees;
    FrameSequence sequence(runtime, scene, render, request, settings);
    const DeferredInterrupt interrupt;
    SequenceProgressLine progress;
    const SequenceSummary summary =
        render_sequence(sequence, pattern, options.hdr, std::ref(progress), [&interrupt] { return interrupt.signal(); });
    progress.end();
    const double n = double(summary.frames_rendered);
    std::fprintf(stderr,
                 "phongcl: %d frames in %.2f s (%.1f frames/s); per frame: raster %.1f ms (%d of %d frames "
                 "rasterized), shade %.1f ms, encode %.1f ms (on its own thread, overlapped)\n",
                 summary.frames_written, summary.wall_seconds, n / std::max(summary.wall_seconds, 1e-9),
                 1e3 * summary.raster_seconds / n, summary.frames_rasterized, summary.frames_rendered,
                 1e3 * summary.shade_seconds / n, 1e3 * summary.encode_seconds / std::max(1, summary.frames_written));
    if (summary.interrupted_by) {
        std::fprintf(stderr, "phongcl: interrupted: stopped after frame %d; %s to %s are whole\n",
                     summary.frames_rendered - 1, pattern.name(0).c_str(),
                     pattern.name(summary.frames_rendered - 1).c_str());
        return 128 + summary.interrupted_by;
    }
    std::printf("wrote %s to %s (%d frames, %dx%d, %s, kernel %s)\n", pattern.name(0).c_str(),
                pattern.name(frames - 1).c_str(), frames, scene.image.width, scene.image.height,
                options.method.c_str(), options.kernel.c_str());
    return 0;
}

int run_render(const CliOptions& options) {
    Scene scene = load_scene(options.input);
    if (options.width) scene.image.width = *options.width;
    if (options.height) scene.image.height = *options.height;
    refuse_overwriting(options.output, "-o", options.input, "the scene file");
    refuse_overwriting(options.gbuffer_output, "--gbuffer", options.input, "the scene file");
    refuse_overwriting(options.gbuffer_output, "--gbuffer", options.output, "the -o image as well");
    require_memory(options.input, "image",
                   "a " + std::to_string(scene.image.width) + "x" + std::to_string(scene.image.height) + " render",
                   double(scene.image.width) * double(scene.image.height) *
                       (kRenderBytesPerPixel + (options.frames ? kWrittenFrameBytesPerPixel : 0.0)));
    // Refuses an unwritable format before any work is done.
    const ShadeRequest request = request_for(options.frames ? FramePattern(options.output, "-o").name(0) : options.output,
                                             options.hdr);
    RenderOptions render = render_options(options);
    // Only a G-buffer that is saved needs the planes the scene's shading does not read.
    render.complete_gbuffer = !options.gbuffer_output.empty();
    if (options.frames) return run_render_sequence(options, scene, render, request);
    ClRuntime runtime(options.device);
    const Frame frame = render_scene(runtime, scene, render, request);
    if (!options.gbuffer_output.empty()) {
        if (render.method != ShadingMethod::phong && render.method != ShadingMethod::reference)
            throw UsageError("--gbuffer needs a per-pixel method (phong or reference)");
        save_gbuffer_exr(options.gbuffer_output, frame.gbuffer, frame.camera, frame.material_names);
    }
    write_image(options.output, frame.image, options.hdr);
    std::printf("wrote %s (%dx%d, %s, kernel %s)\n", options.output.c_str(), frame.image.width, frame.image.height,
                options.method.c_str(), options.kernel.c_str());
    return 0;
}

int run_shade(const CliOptions& options) {
    refuse_overwriting(options.output, "-o", options.input, "the G-buffer file");
    refuse_overwriting(options.output, "-o", options.scene, "the scene file");
    const Scene scene = load_scene(options.scene);
    const GBufferFile file = load_gbuffer_exr(options.input);
    const ShadeRequest request = request_for(options.output, options.hdr);
    const RenderOptions render = render_options(options);
    ClRuntime runtime(options.device);
    const ShadedImage image = shade_saved_gbuffer(runtime, file.gbuffer, file.camera, file.material_names, scene, render,
                                                   request, options.input);
    write_image(options.output, image, options.hdr);
    std::printf("wrote %s (%dx%d)\n", options.output.c_str(), image.width, image.height);
    return 0;
}

int run_info(const CliOptions& options) {
    const std::vector<DeviceDescription> devices = list_devices();
    const DeviceDescription chosen = choose_device(devices, options.device);
    for (const DeviceDescription& d : devices) {
        const bool used = d.platform_index == chosen.platform_index && d.device_index == chosen.device_index;
        std::printf("%c %d:%d  %s  |  %s  |  %s  |  %u compute units\n", used ? '*' : ' ', d.platform_index,
                    d.device_index, d.platform_name.c_str(), d.device_name.c_str(), d.version.c_str(),
                    d.compute_units);
    }
    return 0;
}

int run_compare(const CliOptions& options) {
    const ImageDifference d = compare_images(options.input, options.second_input, options.fail_threshold);
    std::printf("max error   %.6g at (%d, %d)\n", d.max_error, d.max_x, d.max_y);
    std::printf("mean error  %.6g\n", d.mean_error);
    std::printf("RMS error   %.6g\n", d.rms_error);
    std::printf("PSNR        %.2f dB\n", d.psnr);
    if (d.nan_pixels > 0)
        std::printf("NaN pixels  %lld, the first at (%d, %d)\n", d.nan_pixels, d.first_nan_x, d.first_nan_y);
    std::printf("pixels over %.6g: %lld of %lld\n", options.fail_threshold, d.failing_pixels, d.pixels);
    return d.failing_pixels == 0 ? 0 : kExitDifferent;
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::string> args(argv + 1, argv + argc);
    install_interrupt_cleanup();
    try {
        const CliOptions options = parse_command_line(args);
        if (options.subcommand == Subcommand::help || options.help) {
            std::fputs(usage(options.subcommand == Subcommand::help ? std::nullopt
                                                                    : std::optional<Subcommand>(options.subcommand))
                           .c_str(),
                       stdout);
            return 0;
        }
        switch (options.subcommand) {
        case Subcommand::info: return run_info(options);
        case Subcommand::compare: return run_compare(options);
        case Subcommand::render: return run_render(options);
        case Subcommand::shade: return run_shade(options);
        case Subcommand::help: break;
        }
    } catch (const UsageError& e) {
        std::fprintf(stderr, "phongcl: %s\n", e.what());
        return kExitUserError;
    } catch (const InputError& e) {
        std::fprintf(stderr, "phongcl: %s\n", e.what());
        return kExitUserError;
    } catch (const DeviceError& e) {
        std::fprintf(stderr, "phongcl: %s\n", e.what());
        return kExitDevice;
    } catch (const cl::Error& e) {
        std::fprintf(stderr, "phongcl: OpenCL error %d in %s\n", e.err(), e.what());
        return kExitDevice;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "phongcl: out of memory: the input needs more memory than this machine has "
                             "(README.md, \"Robustness\", lists the limits)\n");
        return kExitUserError;
    } catch (const InternalError& e) {
        return internal_error(e.what());
    } catch (const std::exception& e) {
        return internal_error(e.what());
    }
    return 0;
}
