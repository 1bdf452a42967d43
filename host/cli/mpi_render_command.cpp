// phongcl render under mpirun: a frame split into bands across the ranks, or a sequence's
// frames dealt to them (or each split when ranks outnumber frames); docs/distributed.md.
#include "cli/mpi_commands.h"

#include "cl/runtime.h"
#include "cli/rank_steps.h"
#include "cli/rank_timings.h"
#include "cli/render_settings.h"
#include "cli/sequence_progress_line.h"
#include "errors.h"
#include "gbuffer/gbuffer_exr.h"
#include "image/background_image_writer.h"
#include "image/frame_pattern.h"
#include "image/image_io.h"
#include "input_file.h"
#include "render/band_split.h"
#include "render/frame_sequence.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "temp_files.h"

#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace phongcl {

namespace {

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
    require_render_memory(options, p.scene.image.width, p.scene.image.height,
                          kRenderBytesPerPixel / (split ? double(job.size()) : 1.0) +
                              (job.rank() == 0 || options.frames ? kWrittenFrameBytesPerPixel : 0.0),
                          "on rank " + std::to_string(job.rank()));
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
            // Ctrl-C reaches the ranks as mpirun's SIGTERM, and its SIGKILL a second later
            // (Open MPI's odls_base_sigkill_timeout) would cut a rank that waited out its frame
            // in the middle of a write: SIGTERM ends a rank at once, its temporary removed.
            const DeferredInterrupt interrupt(/*defer_sigterm=*/false);
            SequenceProgressLine progress;
            std::function<void(const SequenceProgress&)> on_frame;
            if (job.rank() == 0) on_frame = std::ref(progress);
            summary = render_sequence(*sequence, pattern, options.hdr, on_frame, [&interrupt] { return interrupt.signal(); });
            if (job.rank() == 0) progress.end();
        }, "some of the frames dealt to it are missing");
        if (code) return code;
        // A SIGINT sent to the ranks themselves (not through mpirun) stops each after its frame
        // in flight, as one process does.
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

}  // namespace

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
            // Both files or neither, as one process writes them (render_command.cpp).
            const std::unique_ptr<StagedFile> image_file = stage_image(options.output, image, options.hdr);
            std::vector<StagedFile*> files{image_file.get()};
            std::unique_ptr<StagedFile> gbuffer_file;
            if (!options.gbuffer_output.empty()) {
                gbuffer_file = stage_gbuffer_exr(options.gbuffer_output, gbuffer, frame.camera, frame.material_names);
                files.insert(files.begin(), gbuffer_file.get());
            }
            commit_staged(files);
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

}  // namespace phongcl
