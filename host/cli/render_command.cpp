// phongcl render in one process: a frame, or a sequence of frames.
#include "cli/commands.h"

#include "cl/runtime.h"
#include "cli/render_settings.h"
#include "cli/sequence_progress_line.h"
#include "errors.h"
#include "gbuffer/gbuffer_exr.h"
#include "image/frame_pattern.h"
#include "image/image_io.h"
#include "input_file.h"
#include "render/frame_sequence.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "temp_files.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace phongcl {

namespace {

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

}  // namespace

int run_render(const CliOptions& options) {
    Scene scene = load_scene(options.input);
    if (options.width) scene.image.width = *options.width;
    if (options.height) scene.image.height = *options.height;
    refuse_overwriting(options.output, "-o", options.input, "the scene file");
    refuse_overwriting(options.gbuffer_output, "--gbuffer", options.input, "the scene file");
    refuse_overwriting(options.gbuffer_output, "--gbuffer", options.output, "the -o image as well");
    require_render_memory(options, scene.image.width, scene.image.height,
                          kRenderBytesPerPixel + (options.frames ? kWrittenFrameBytesPerPixel : 0.0));
    // Refuses an unwritable format before any work is done.
    const ShadeRequest request = request_for(options.frames ? FramePattern(options.output, "-o").name(0) : options.output,
                                             options.hdr);
    RenderOptions render = render_options(options);
    // Only a G-buffer that is saved needs the planes the scene's shading does not read.
    render.complete_gbuffer = !options.gbuffer_output.empty();
    if (render.complete_gbuffer && render.method != ShadingMethod::phong && render.method != ShadingMethod::reference)
        throw UsageError("--gbuffer needs a per-pixel method (phong or reference)");
    if (options.frames) return run_render_sequence(options, scene, render, request);
    ClRuntime runtime(options.device);
    const Frame frame = render_scene(runtime, scene, render, request);
    // Both files or neither: each written whole under a temporary name first.
    const std::unique_ptr<StagedFile> image = stage_image(options.output, frame.image, options.hdr);
    std::unique_ptr<StagedFile> gbuffer;
    if (!options.gbuffer_output.empty())
        gbuffer = stage_gbuffer_exr(options.gbuffer_output, frame.gbuffer, frame.camera, frame.material_names);
    commit_staged(gbuffer ? std::vector<StagedFile*>{gbuffer.get(), image.get()} : std::vector<StagedFile*>{image.get()});
    std::printf("wrote %s (%dx%d, %s, kernel %s)\n", options.output.c_str(), frame.image.width, frame.image.height,
                options.method.c_str(), options.kernel.c_str());
    return 0;
}

}  // namespace phongcl
