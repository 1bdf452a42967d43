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

#if PHONGCL_MPI
#include "distributed/mpi_job.h"
#include "image/background_image_writer.h"
#include "render/band_split.h"
#endif

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <optional>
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

std::string internal_error_text(const char* what) {
    return std::string("phongcl: internal error: ") + what +
           "\nphongcl: this is a bug in phongcl, not in your input; please report it with the command line "
           "and the files it read\n";
}

// An exception as the user hears of it: the message and the exit code of the ladder above.
struct ErrorReport {
    int exit_code = 0;
    std::string text;  // whole lines, each starting "phongcl: "
};

ErrorReport describe(const std::exception_ptr& error) {
    auto line = [](const char* what) { return std::string("phongcl: ") + what + "\n"; };
    try {
        std::rethrow_exception(error);
    } catch (const UsageError& e) {
        return {kExitUserError, line(e.what())};
    } catch (const InputError& e) {
        return {kExitUserError, line(e.what())};
    } catch (const DeviceError& e) {
        return {kExitDevice, line(e.what())};
    } catch (const cl::Error& e) {
        return {kExitDevice, "phongcl: OpenCL error " + std::to_string(e.err()) + " in " + e.what() + "\n"};
    } catch (const std::bad_alloc&) {
        return {kExitUserError, line("out of memory: the input needs more memory than this machine has "
                                     "(README.md, \"Robustness\", lists the limits)")};
    } catch (const InternalError& e) {
        return {kExitInternal, internal_error_text(e.what())};
    } catch (const std::exception& e) {
        return {kExitInternal, internal_error_text(e.what())};
    }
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


#if PHONGCL_MPI
// ---- Under mpirun: the ranks of one job (docs/distributed.md) ----
// Every rank parses the same command line and reads the same inputs, so each finds the same
// mistakes; after every step the ranks agree on how it went (MpiJob::agree), rank 0 reports,
// and every rank exits with the worst code. Only rank 0 writes the image of a split frame,
// and only once every band has arrived.

// Runs `step` on every rank; returns the worst exit code any rank had (0: every rank did it).
// A failure rank 0 shares (a bad input every rank read) is told once, by rank 0; one that
// only some ranks had (their OpenCL device) is told by those ranks, naming themselves, and
// rank 0 says so, with what it means for the output (`outcome`). A rank that failed in the
// middle of its step ends it for the others too: they leave at their next exchange
// (StepFailedElsewhere, distributed/mpi_job.h), where the job has agreed already.
int agreed_step(const MpiJob& job, const std::function<void()>& step, const char* outcome = "nothing was written") {
    ErrorReport report;
    std::optional<std::vector<int>> agreed;  // when another rank's failure ended the step
    try {
        step();
    } catch (const StepFailedElsewhere& e) {
        agreed = e.codes();
    } catch (...) {
        report = describe(std::current_exception());
    }
    const std::vector<int> codes = agreed ? *agreed : job.agree(report.exit_code);
    if (report.exit_code != 0 && (job.rank() == 0 || codes[0] == 0)) {
        std::string text = report.text;
        if (job.rank() != 0)  // "phongcl: rank R: ..." on each of its lines
            for (std::size_t at = 0; (at = text.find("phongcl: ", at)) != std::string::npos; at += 9)
                text.insert(at + 9, "rank " + std::to_string(job.rank()) + ": ");
        std::fputs(text.c_str(), stderr);
    }
    if (job.rank() == 0 && codes[0] == 0)
        for (std::size_t r = 1; r < codes.size(); ++r)
            if (codes[r] != 0)
                std::fprintf(stderr, "phongcl: rank %zu of %zu failed (exit %d): %s\n", r, codes.size(), codes[r],
                             outcome);
    return *std::max_element(codes.begin(), codes.end());
}

// A test hook, not an option: PHONGCL_TEST_ABORT_RANK=R makes rank R die by SIGKILL once its
// band is rendered, as a crashed node's process would, without a word to the other ranks
// (tests/test_mpi.cpp).
void leave_if_test_says(const MpiJob& job, const char* when) {
    const char* value = std::getenv("PHONGCL_TEST_ABORT_RANK");
    if (!value || std::to_string(job.rank()) != value) return;
    std::fprintf(stderr, "phongcl: rank %d: PHONGCL_TEST_ABORT_RANK: leaving the job %s\n", job.rank(), when);
    std::fflush(stderr);
    std::raise(SIGKILL);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// "; bands rendered in 0.41 s at the slowest rank, 0.38 s on average": how evenly the cost
// prediction split the work (the slowest rank sets the job's time).
std::string band_times(const std::vector<double>& times) {
    double slowest = 0.0, sum = 0.0;
    for (double t : times) slowest = std::max(slowest, t), sum += t;
    char text[160];
    std::snprintf(text, sizeof text, "; bands rendered in %.3f s at the slowest rank, %.3f s on average", slowest,
                  sum / double(times.size()));
    return text;
}

double mean_of(const std::vector<double>& values) {
    double sum = 0.0;
    for (double v : values) sum += v;
    return sum / double(values.size());
}

// What the bands of a frame hold: Gouraud's and flat's colors have no unclamped sums.
ShadeRequest filled_planes(const ShadeRequest& request, ShadingMethod method) {
    ShadeRequest filled = request;
    if (lighting_rate_of(method) != LightingRate::per_pixel) filled.unclamped = false;
    return filled;
}

// Splits each rasterized frame by its predicted cost; every rank computes the same split.
struct BandSplit {
    const MpiJob& job;
    std::size_t lights;
    int raster_threads;
    double error_budget;
    std::vector<RowRange> bands;  // the last frame's, every rank's

    RowRange operator()(const ViewGeometry& view) {
        bands = split_rows(predict_row_costs(view, lights, raster_threads), job.size(), band_alignment(error_budget));
        return bands[std::size_t(job.rank())];
    }
};

struct PreparedRender {
    Scene scene;
    RenderOptions render;
    ShadeRequest request;
};

PreparedRender prepare_render(const CliOptions& options, const MpiJob& job) {
    PreparedRender p;
    p.scene = load_scene(options.input);
    if (options.width) p.scene.image.width = *options.width;
    if (options.height) p.scene.image.height = *options.height;
    refuse_overwriting(options.output, "-o", options.input, "the scene file");
    refuse_overwriting(options.gbuffer_output, "--gbuffer", options.input, "the scene file");
    refuse_overwriting(options.gbuffer_output, "--gbuffer", options.output, "the -o image as well");
    if (options.frames)
        for (int k = 0; k < *options.frames; ++k)
            refuse_overwriting(FramePattern(options.output, "-o").name(k), "-o", options.input, "the scene file");
    // A rank of a split frame holds its band's share of a render, rank 0 also the whole image it
    // gathers and writes; a rank dealt whole frames holds what one process does.
    const bool split = !options.frames || *options.frames < job.size();
    require_memory(options.input, "image",
                   "a " + std::to_string(p.scene.image.width) + "x" + std::to_string(p.scene.image.height) +
                       " render's part on rank " + std::to_string(job.rank()),
                   double(p.scene.image.width) * double(p.scene.image.height) *
                       (kRenderBytesPerPixel / (split ? double(job.size()) : 1.0) +
                        (job.rank() == 0 || options.frames ? kWrittenFrameBytesPerPixel : 0.0)));
    p.request = request_for(options.frames ? FramePattern(options.output, "-o").name(0) : options.output, options.hdr);
    p.render = render_options(options);
    p.render.raster_threads = threads_per_rank(job.local_size());
    // A split frame's bands decide light culling as the whole frame (shading/band_counts.h).
    if (split) p.render.count_bands = job.band_counter();
    if (!options.gbuffer_output.empty() && lighting_rate_of(p.render.method) != LightingRate::per_pixel)
        throw UsageError("--gbuffer needs a per-pixel method (phong or reference)");
    return p;
}

// render --frames N with ranks: frames dealt round-robin, each rank writing its own, when
// there are at least as many frames as ranks; else each frame split into bands.
int run_render_sequence_mpi(const CliOptions& options, const MpiJob& job, const PreparedRender& p) {
    const FramePattern pattern(options.output, "-o");
    const int frames = *options.frames;
    std::optional<ClRuntime> runtime;
    std::optional<FrameSequence> sequence;
    SequenceSettings settings;
    settings.frames = frames;
    settings.orbit_degrees = options.orbit_degrees;
    const bool deal_frames = frames >= job.size();
    BandSplit split{job, p.scene.lights.size(), p.render.raster_threads, p.render.error_budget, {}};
    if (deal_frames) {
        settings.first_frame = job.rank();
        settings.frame_step = job.size();
    } else {
        settings.band_of = std::ref(split);
    }
    if (const int code = agreed_step(job, [&] {
            runtime.emplace(options.device);
            sequence.emplace(*runtime, p.scene, p.render, p.request, settings);
        }))
        return code;
    const auto start = std::chrono::steady_clock::now();
    if (deal_frames) {
        SequenceSummary summary;
        const int code = agreed_step(job, [&] {
            const DeferredInterrupt interrupt;
            SequenceProgressLine progress;
            std::function<void(const SequenceProgress&)> on_frame;
            if (job.rank() == 0) on_frame = std::ref(progress);
            summary = render_sequence(*sequence, pattern, options.hdr, on_frame, [&interrupt] { return interrupt.signal(); });
            if (job.rank() == 0) progress.end();
        }, "some of the frames dealt to it are missing");
        if (code) return code;
        // mpirun hands Ctrl-C to every rank: each stops after its frame in flight, as one process does.
        if (summary.interrupted_by) return 128 + summary.interrupted_by;
    } else {
        // Rank 0 encodes each gathered frame on its writer thread, as a sequence in one process does.
        std::optional<BackgroundImageWriter> writer;
        if (job.rank() == 0) writer.emplace(options.hdr, 1, PngCompression::fastest);
        const ShadeRequest filled = filled_planes(p.request, p.render.method);
        ShadedImage band;
        for (int k = 0; k < frames; ++k) {
            // Frames before k are whole on disk (or being written) when frame k fails.
            const std::string outcome = "frames " + std::to_string(k) + " on were not written";
            if (const int code = agreed_step(job, [&] {
                    sequence->render(k, band);
                    leave_if_test_says(job, "before its band was gathered");
                }, outcome.c_str()))
                return code;
            if (const int code = agreed_step(job, [&] {
                    ShadedImage whole = gather_image(job, band, split.bands, p.scene.image.width,
                                                     p.scene.image.height, filled);
                    if (writer) writer->submit(pattern.name(k), whole);
                }, outcome.c_str()))
                return code;
        }
        if (const int code = agreed_step(job, [&] { if (writer) writer->finish(); })) return code;
    }
    if (job.rank() == 0) {
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf("wrote %s to %s (%d frames, %dx%d, %s, kernel %s; %d ranks, %s, %.2f s)\n",
                    pattern.name(0).c_str(), pattern.name(frames - 1).c_str(), frames, p.scene.image.width,
                    p.scene.image.height, options.method.c_str(), options.kernel.c_str(), job.size(),
                    deal_frames ? "frames dealt to ranks" : "each frame split into bands", seconds);
    }
    return 0;
}

int run_render_mpi(const CliOptions& options, const MpiJob& job) {
    PreparedRender p;
    if (const int code = agreed_step(job, [&] { p = prepare_render(options, job); })) return code;
    if (options.frames) return run_render_sequence_mpi(options, job, p);
    BandSplit split{job, p.scene.lights.size(), p.render.raster_threads, p.render.error_budget, {}};
    Frame frame;
    // The device first, agreed apart: the bands' shading counts light culling's decisions
    // over the ranks, which a rank without a device would never reach.
    std::optional<ClRuntime> runtime;
    if (const int code = agreed_step(job, [&] { runtime.emplace(options.device); })) return code;
    // This rank's band, from the meshes to its colours (with the kernel programs' load from
    // PoCL's cache, the same on every rank).
    double render_seconds = 0.0;
    if (const int code = agreed_step(job, [&] {
            const auto start = std::chrono::steady_clock::now();
            frame = render_scene(*runtime, p.scene, p.render, p.request, std::ref(split));
            render_seconds = seconds_since(start);
            leave_if_test_says(job, "before its band was gathered");
        }))
        return code;
    const std::string times = band_times(job.share(render_seconds));
    const double geometry = mean_of(job.share(frame.seconds.geometry)), band = mean_of(job.share(frame.seconds.band)),
                 raster = mean_of(job.share(frame.seconds.raster)), shade = mean_of(job.share(frame.seconds.shade));
    const int width = p.scene.image.width, height = p.scene.image.height;
    double gather_seconds = 0.0, write_seconds = 0.0;
    if (const int code = agreed_step(job, [&] {
            const auto start = std::chrono::steady_clock::now();
            const ShadedImage image =
                gather_image(job, frame.image, split.bands, width, height, filled_planes(p.request, p.render.method));
            GBuffer gbuffer;
            if (!options.gbuffer_output.empty()) gbuffer = gather_gbuffer(job, frame.gbuffer, split.bands, height);
            gather_seconds = seconds_since(start);
            if (job.rank() != 0) return;
            const auto written = std::chrono::steady_clock::now();
            if (!options.gbuffer_output.empty())
                save_gbuffer_exr(options.gbuffer_output, gbuffer, frame.camera, frame.material_names);
            write_image(options.output, image, options.hdr);
            write_seconds = seconds_since(written);
        }))
        return code;
    if (job.rank() == 0) {
        std::printf("wrote %s (%dx%d, %s, kernel %s; %d ranks%s)\n", options.output.c_str(), width, height,
                    options.method.c_str(), options.kernel.c_str(), job.size(), times.c_str());
        std::fprintf(stderr,
                     "phongcl: per rank, on average: meshes and eye space %.3f s, band choice %.3f s, raster %.3f s, "
                     "shade %.3f s; on rank 0: gather %.3f s, write %.3f s\n",
                     geometry, band, raster, shade, gather_seconds, write_seconds);
    }
    return 0;
}

int run_shade_mpi(const CliOptions& options, const MpiJob& job) {
    std::optional<Scene> scene;
    std::optional<GBufferFile> file;
    ShadeRequest request;
    RenderOptions render;
    std::vector<RowRange> bands;
    if (const int code = agreed_step(job, [&] {
            refuse_overwriting(options.output, "-o", options.input, "the G-buffer file");
            refuse_overwriting(options.output, "-o", options.scene, "the scene file");
            scene = load_scene(options.scene);
            file = load_gbuffer_exr(options.input);
            request = request_for(options.output, options.hdr);
            render = render_options(options);
            render.count_bands = job.band_counter();
            bands = split_rows(row_costs_of_gbuffer(file->gbuffer, scene->lights.size()), job.size(),
                               band_alignment(render.error_budget));
        }))
        return code;
    std::optional<ClRuntime> runtime;
    if (const int code = agreed_step(job, [&] { runtime.emplace(options.device); })) return code;
    ShadedImage band;
    double shade_seconds = 0.0;
    if (const int code = agreed_step(job, [&] {
            const auto start = std::chrono::steady_clock::now();
            band = shade_saved_gbuffer(*runtime, file->gbuffer, file->camera, file->material_names, *scene, render,
                                       request, options.input, bands[std::size_t(job.rank())]);
            shade_seconds = seconds_since(start);
            leave_if_test_says(job, "before its band was gathered");
        }))
        return code;
    const std::string times = band_times(job.share(shade_seconds));
    const int width = file->gbuffer.width, height = file->gbuffer.height;
    if (const int code = agreed_step(job, [&] {
            const ShadedImage image = gather_image(job, band, bands, width, height, request);
            if (job.rank() == 0) write_image(options.output, image, options.hdr);
        }))
        return code;
    if (job.rank() == 0)
        std::printf("wrote %s (%dx%d; %d ranks%s)\n", options.output.c_str(), width, height, job.size(), times.c_str());
    return 0;
}

// The whole program as one rank of a job: render and shade are split across the ranks; the
// other subcommands (help, info, compare) run on rank 0 alone.
int run_rank(const std::vector<std::string>& args, const MpiJob& job) {
    // PoCL's threads, unless the user chose: each rank takes its share of this machine's cores
    // (set before the first OpenCL call, when PoCL reads it).
    if (!std::getenv("POCL_MAX_PTHREAD_COUNT"))
        ::setenv("POCL_MAX_PTHREAD_COUNT", std::to_string(threads_per_rank(job.local_size())).c_str(), 1);
    CliOptions options;
    if (const int code = agreed_step(job, [&] { options = parse_command_line(args); })) return code;
    const bool split = !options.help && (options.subcommand == Subcommand::render || options.subcommand == Subcommand::shade);
    if (!split) {
        int code = 0;
        if (job.rank() == 0) {
            try {
                if (options.subcommand == Subcommand::help || options.help)
                    std::fputs(usage(options.subcommand == Subcommand::help
                                         ? std::nullopt
                                         : std::optional<Subcommand>(options.subcommand))
                                   .c_str(),
                               stdout);
                else if (options.subcommand == Subcommand::info)
                    code = run_info(options);
                else if (options.subcommand == Subcommand::compare)
                    code = run_compare(options);
            } catch (...) {
                const ErrorReport report = describe(std::current_exception());
                std::fputs(report.text.c_str(), stderr);
                code = report.exit_code;
            }
        }
        const std::vector<int> codes = job.agree(code);
        return *std::max_element(codes.begin(), codes.end());
    }
    return options.subcommand == Subcommand::render ? run_render_mpi(options, job) : run_shade_mpi(options, job);
}
#endif

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::string> args(argv + 1, argv + argc);
    install_interrupt_cleanup();
#if PHONGCL_MPI
    if (launched_by_mpirun()) {
        const MpiJob job(argc, argv);
        return run_rank(args, job);
    }
#endif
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
    } catch (...) {
        const ErrorReport report = describe(std::current_exception());
        std::fputs(report.text.c_str(), stderr);
        return report.exit_code;
    }
    return 0;
}
