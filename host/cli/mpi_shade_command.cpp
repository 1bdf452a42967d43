// phongcl shade under mpirun: a saved G-buffer's bands shaded across the ranks; docs/distributed.md.
#include "cli/mpi_commands.h"

#include "cl/runtime.h"
#include "cli/rank_steps.h"
#include "cli/rank_timings.h"
#include "cli/render_settings.h"
#include "gbuffer/gbuffer_exr.h"
#include "image/image_io.h"
#include "render/band_split.h"
#include "render/renderer.h"
#include "scene/scene.h"

#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace phongcl {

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

}  // namespace phongcl
