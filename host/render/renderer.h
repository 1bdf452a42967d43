// The pipeline end to end: scene → geometry → G-buffer → shading → image.
#pragma once

#include "cl/runtime.h"
#include "gbuffer/gbuffer.h"
#include "geometry/transforms.h"
#include "render/frame_pipeline.h"
#include "scene/scene.h"
#include "shading/kernel_plan.h"
#include "shading/shaded_image.h"
#include "shading/shading_inputs.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace phongcl {

enum class ShadingMethod {
    phong,      // per pixel, by the OpenCL kernels, from the G-buffer
    gouraud,    // per vertex by the kernels, colors interpolated across each triangle
    flat,       // once per face by the kernels, at its centroid with its geometric normal
    reference,  // per pixel, by the scalar double-precision reference
};

// "phong", "gouraud", "flat", "reference"; std::nullopt for anything else.
std::optional<ShadingMethod> shading_method_from_name(const std::string& name);

struct RenderOptions {
    ShadingMethod method = ShadingMethod::phong;
    // The kernel that lights phong's pixels and gouraud's and flat's points.
    KernelVariant kernel = KernelVariant::exact;
    // Light culling's error budget for phong's pixels (see ClShaderOptions::error_budget);
    // Gouraud's and flat's points are lit densely.
    double error_budget = 0.0;
    // Frame::gbuffer holds every plane, as a saved G-buffer must. False: the frame rasterizes
    // only the planes its shader reads (Shader::gbuffer_planes), which is faster.
    bool complete_gbuffer = true;
    // The rasterizer's threads; 0: every core. A process that shares the machine's cores with
    // other ranks of a job takes its share.
    int raster_threads = 0;
    // A frame split into bands across processes, one band each: adds the light culling
    // decisions' counts over the bands (shading/band_counts.h), so phong's bands are culled or
    // dense as the whole frame is. Empty: one process, or bands that decide alone.
    BandCounter count_bands;
};

// The shader that lights every point of a frame: the reference for --method reference, else
// the OpenCL kernel variant the options name (which lights Gouraud's and flat's points too).
std::unique_ptr<Shader> make_shader(ClRuntime& runtime, const RenderOptions& options);

// Where `method` evaluates the lighting equation (phong and reference per pixel).
LightingRate lighting_rate_of(ShadingMethod method);

// What one render produced, kept together so callers can save or inspect any stage.
struct Frame {
    CameraTransforms camera;
    GBuffer gbuffer;  // filled for the per-pixel methods (phong, reference); see complete_gbuffer
    std::vector<std::string> material_names;  // what gbuffer's material indices name (MaterialTable::names)
    ShadingInputs inputs;
    ShadedImage image;
    RowRange rows;  // the frame's rows that image and gbuffer hold (end < 0: all of them)
    // Where the frame's time went, in seconds: meshes, materials and eye space; the band's
    // choice (band_of); rasterizing (and Gouraud's and flat's colour fill); the shader's call.
    struct StageSeconds {
        double geometry = 0.0, band = 0.0, raster = 0.0, shade = 0.0;
    } seconds;
};

// Renders `scene` at its image size, running kernels on `runtime`. Throws InputError for a bad
// mesh or camera and DeviceError when the OpenCL device fails. `band_of` (optional) picks the
// rows to render from the frame's eye-space geometry (a part of a frame split across
// processes, render/band_split.h): then frame.image and frame.gbuffer hold only those rows,
// each pixel the whole frame's bit for bit, and frame.rows says which they are.
using BandChooser = std::function<RowRange(const ViewGeometry& view)>;
Frame render_scene(ClRuntime& runtime, const Scene& scene, const RenderOptions& options, const ShadeRequest& request,
                   const BandChooser& band_of = {});

// Shades a G-buffer (as saved by render --gbuffer, or written by another tool) with the
// scene's lights and materials; the camera comes from the G-buffer's file, and so do the names of
// its materials (empty: the indices follow the scene's material table; see
// gbuffer/gbuffer_materials.h). Only the per-pixel methods apply. Throws InputError when a
// pixel's material is not one the scene has. `rows` (default: all) shades only a band of the
// G-buffer's rows; the image then holds those rows, each pixel the whole image's bit for bit
// when the band starts and ends on a multiple of PHONGCL_TILE_SIZE rows (render/band_split.h).
ShadedImage shade_saved_gbuffer(ClRuntime& runtime, const GBuffer& gbuffer, const CameraTransforms& camera,
                                const std::vector<std::string>& material_names, const Scene& scene,
                                const RenderOptions& options, const ShadeRequest& request,
                                const std::string& gbuffer_file, const RowRange& rows = {});

}  // namespace phongcl
