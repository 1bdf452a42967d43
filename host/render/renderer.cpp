// The pipeline end to end: each stage hands the next exactly what it needs.
#include "render/renderer.h"

#include "errors.h"
#include "gbuffer/gbuffer_materials.h"
#include "geometry/material_table.h"
#include "geometry/scene_meshes.h"
#include "geometry/view_geometry.h"
#include "shading/cl_shader.h"
#include "shading/reference_shader.h"

#include <algorithm>
#include <chrono>
#include <memory>

namespace phongcl {

std::unique_ptr<Shader> make_shader(ClRuntime& runtime, const RenderOptions& options) {
    if (options.method == ShadingMethod::reference) return std::make_unique<ReferenceShader>();
    ClShaderOptions shader = options_for_variant(options.kernel);
    shader.error_budget = options.error_budget;
    // Gouraud's and flat's points are every band's, not a band of rows.
    if (lighting_rate_of(options.method) == LightingRate::per_pixel) shader.count_bands = options.count_bands;
    return std::make_unique<ClShader>(runtime, shader);
}

std::optional<ShadingMethod> shading_method_from_name(const std::string& name) {
    if (name == "phong") return ShadingMethod::phong;
    if (name == "gouraud") return ShadingMethod::gouraud;
    if (name == "flat") return ShadingMethod::flat;
    if (name == "reference") return ShadingMethod::reference;
    return std::nullopt;
}

LightingRate lighting_rate_of(ShadingMethod method) {
    switch (method) {
    case ShadingMethod::gouraud: return LightingRate::per_vertex;
    case ShadingMethod::flat: return LightingRate::per_face;
    case ShadingMethod::phong:
    case ShadingMethod::reference: break;
    }
    return LightingRate::per_pixel;
}

Frame render_scene(ClRuntime& runtime, const Scene& scene, const RenderOptions& options, const ShadeRequest& request,
                   const BandChooser& band_of) {
    Frame frame;
    using Clock = std::chrono::steady_clock;
    const auto seconds_since = [](Clock::time_point start) {
        return std::chrono::duration<double>(Clock::now() - start).count();
    };
    auto start = Clock::now();
    // Geometry: every object's mesh, the material table its triangles index, eye space.
    const std::vector<Mesh> meshes = build_scene_meshes(scene);
    const MaterialTable table = build_material_table(scene, meshes);
    const ViewGeometry view = transform_to_view(scene, meshes, table.object_materials, table.object_back_materials);
    frame.camera = view.camera;
    frame.material_names = table.names;
    frame.inputs = make_shading_inputs(scene, view_from_world_double(scene.camera), table);

    frame.seconds.geometry = seconds_since(start);
    start = Clock::now();
    RasterOptions raster;
    raster.threads = options.raster_threads;
    if (band_of) raster.rows = frame.rows = band_of(view);
    frame.seconds.band = seconds_since(start);
    start = Clock::now();
    FramePipeline pipeline;
    pipeline.set_complete_gbuffer(options.complete_gbuffer);
    pipeline.render(view, lighting_rate_of(options.method), *make_shader(runtime, options), frame.inputs, request,
                    frame.image, raster);
    frame.seconds.shade = pipeline.last_shade_seconds();
    frame.seconds.raster = std::max(0.0, seconds_since(start) - frame.seconds.shade);
    frame.gbuffer = std::move(pipeline.gbuffer());  // empty unless the frame was lit per pixel
    return frame;
}

ShadedImage shade_saved_gbuffer(ClRuntime& runtime, const GBuffer& gbuffer, const CameraTransforms& camera,
                                const std::vector<std::string>& material_names, const Scene& scene,
                                const RenderOptions& options, const ShadeRequest& request,
                                const std::string& gbuffer_file, const RowRange& rows) {
    if (lighting_rate_of(options.method) != LightingRate::per_pixel)
        throw InputError(gbuffer_file, "--method", "a saved G-buffer is shaded per pixel: phong or reference");
    const MaterialTable table =
        materials_for_gbuffer(gbuffer, material_names, scene, build_scene_meshes(scene), gbuffer_file);
    // A G-buffer saved from this scene's camera holds that camera's float matrix: then its
    // double form moves the lights as render did, so shade gives render's image bit for bit.
    // Another camera (another tool's G-buffer) has only its float matrix.
    const bool scene_camera = camera.view_from_world == view_from_world(scene.camera);
    ShadingInputs inputs = scene_camera ? make_shading_inputs(scene, view_from_world_double(scene.camera), table)
                                        : make_shading_inputs(scene, camera.view_from_world, table);
    inputs.near = camera.near;
    inputs.far = camera.far;
    ShadedImage image;
    const RowRange band = resolve_rows(rows, gbuffer.height);
    if (band.begin == 0 && band.end == gbuffer.height)
        FramePipeline().shade_gbuffer(gbuffer, *make_shader(runtime, options), inputs, request, image);
    else
        FramePipeline().shade_gbuffer(gbuffer_rows(gbuffer, band.begin, band.end), *make_shader(runtime, options), inputs,
                                      request, image);
    return image;
}

}  // namespace phongcl
