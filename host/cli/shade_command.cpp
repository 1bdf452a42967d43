// phongcl shade in one process: a saved G-buffer shaded under a scene's lights.
#include "cli/commands.h"

#include "cl/runtime.h"
#include "cli/render_settings.h"
#include "gbuffer/gbuffer_exr.h"
#include "image/image_io.h"
#include "render/renderer.h"
#include "scene/scene.h"

#include <cstdio>

namespace phongcl {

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

}  // namespace phongcl
