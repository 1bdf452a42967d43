// The pipeline end to end: each stage hands the next exactly what it needs.
#include "render/renderer.h"

#include "errors.h"
#include "geometry/color_frame.h"
#include "geometry/rasterizer.h"
#include "geometry/scene_meshes.h"
#include "geometry/view_geometry.h"
#include "gbuffer/shading_points.h"
#include "shading/cl_shader.h"
#include "shading/reference_shader.h"

#include <algorithm>
#include <memory>

namespace phongcl {

namespace {

ClRuntime& runtime_of(const RenderOptions& options) {
    return options.runtime ? *options.runtime : default_runtime();
}

std::unique_ptr<Shader> per_pixel_shader(const RenderOptions& options) {
    if (options.method == ShadingMethod::reference) return std::make_unique<ReferenceShader>();
    ClShaderOptions shader = options_for_variant(options.kernel);
    shader.error_budget = options.error_budget;
    return std::make_unique<ClShader>(runtime_of(options), shader);
}

// Gouraud and flat shading end in a ColorFrame; the image takes its colors (the lighting was
// clamped and depth-cued per point already) and quantizes them as every shader does.
void colors_to_image(const ColorFrame& frame, const ShadeRequest& request, ShadedImage& image) {
    ShadeRequest wanted = request;
    wanted.unclamped = false;  // a color interpolated after the clamp has no unclamped sum
    image.allocate(frame.width, frame.height, wanted);
    // Interpolating colors in [0,1] can round a hair past 1; the image promises [0,1].
    auto unit = [](float c) { return std::clamp(c, 0.0f, 1.0f); };
    for (std::size_t i = 0; i < frame.pixel_count(); ++i) {
        const float r = unit(frame.red[i]), g = unit(frame.green[i]), b = unit(frame.blue[i]);
        if (wanted.color) {
            image.red[i] = r;
            image.green[i] = g;
            image.blue[i] = b;
        }
        if (wanted.rgba8) image.rgba8[i] = pack_rgba8(r, g, b);
    }
}

// Gouraud's vertices and flat shading's faces are lit by the kernels as a one-row G-buffer;
// the rasterizer wants each point's clamped float color, whatever the image needs.
ShadedImage light_points(const GBuffer& points, const ShadingInputs& inputs, const RenderOptions& options) {
    ShadedImage colors;
    // The points of a one-row G-buffer lie anywhere in the scene: a tile's bounds would hold
    // nearly everything, so they are lit densely.
    ClShaderOptions shader = options_for_variant(options.kernel);
    shader.culling = LightCulling::off;
    ClShader(runtime_of(options), shader)
        .shade(points, inputs, ShadeRequest{true, false, false}, colors);
    return colors;
}

}  // namespace

std::optional<ShadingMethod> shading_method_from_name(const std::string& name) {
    if (name == "phong") return ShadingMethod::phong;
    if (name == "gouraud") return ShadingMethod::gouraud;
    if (name == "flat") return ShadingMethod::flat;
    if (name == "reference") return ShadingMethod::reference;
    return std::nullopt;
}

Frame render_scene(const Scene& scene, const RenderOptions& options, const ShadeRequest& request) {
    Frame frame;
    // Geometry: every object's mesh, the material table its triangles index, eye space.
    const std::vector<Mesh> meshes = build_scene_meshes(scene);
    const MaterialTable table = build_material_table(scene, meshes);
    const ViewGeometry view = transform_to_view(scene, meshes, table.object_materials);
    frame.camera = view.camera;
    frame.inputs = make_shading_inputs(scene, view.camera.view_from_world, table);

    Rasterizer rasterizer;
    switch (options.method) {
    case ShadingMethod::phong:
    case ShadingMethod::reference: {
        rasterizer.draw_gbuffer(view, frame.gbuffer);
        per_pixel_shader(options)->shade(frame.gbuffer, frame.inputs, request, frame.image);
        break;
    }
    case ShadingMethod::gouraud: {
        const VertexShadingPoints vertices = pack_vertex_points(view);
        const ShadedImage vertex_colors = light_points(vertices.points, frame.inputs, options);
        ColorFrame colors;
        rasterizer.draw_vertex_colors(view, vertices, vertex_colors, scene.image.background, colors);
        colors_to_image(colors, request, frame.image);
        break;
    }
    case ShadingMethod::flat: {
        const FaceShadingPoints faces = pack_face_points(view);
        const ShadedImage face_colors = light_points(faces.points, frame.inputs, options);
        ColorFrame colors;
        rasterizer.draw_face_colors(view, faces, face_colors, scene.image.background, colors);
        colors_to_image(colors, request, frame.image);
        break;
    }
    }
    return frame;
}

ShadedImage shade_saved_gbuffer(const GBuffer& gbuffer, const CameraTransforms& camera, const Scene& scene,
                                const RenderOptions& options, const ShadeRequest& request,
                                const std::string& gbuffer_file) {
    if (options.method != ShadingMethod::phong && options.method != ShadingMethod::reference)
        throw InputError(gbuffer_file, "--method", "a saved G-buffer is shaded per pixel: phong or reference");
    const std::vector<Mesh> meshes = build_scene_meshes(scene);
    const MaterialTable table = build_material_table(scene, meshes);
    for (std::size_t i = 0; i < gbuffer.pixel_count(); ++i)
        if (gbuffer.covered(i) && gbuffer.material[i] >= table.materials.size())
            throw InputError(gbuffer_file, "material",
                             "pixel " + std::to_string(i % std::size_t(gbuffer.width)) + ", " +
                                 std::to_string(i / std::size_t(gbuffer.width)) + " has material " +
                                 std::to_string(gbuffer.material[i]) + " but the scene's table has " +
                                 std::to_string(table.materials.size()));
    ShadingInputs inputs = make_shading_inputs(scene, camera.view_from_world, table);
    inputs.near = camera.near;
    inputs.far = camera.far;
    ShadedImage image;
    per_pixel_shader(options)->shade(gbuffer, inputs, request, image);
    return image;
}

}  // namespace phongcl
