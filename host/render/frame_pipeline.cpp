// The pipeline, one frame: each step hands the next exactly what it needs.
#include "render/frame_pipeline.h"

#include "gbuffer/shading_points.h"

#include <algorithm>
#include <chrono>

namespace phongcl {

namespace {

// The points of a Gouraud or flat frame are lit into float colors only: the rasterizer wants
// each point's clamped color, whatever the image needs.
constexpr ShadeRequest kPointColors{true, false, false};

}  // namespace

void FramePipeline::shade_timed(const GBuffer& points, Shader& shader, const ShadingInputs& inputs,
                                const ShadeRequest& request, ShadedImage& out) {
    const auto start = std::chrono::steady_clock::now();
    shader.shade(points, inputs, request, out);
    last_shade_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void FramePipeline::shade_gbuffer(const GBuffer& gbuffer, Shader& shader, const ShadingInputs& inputs,
                                  const ShadeRequest& request, ShadedImage& out) {
    shade_timed(gbuffer, shader, inputs, request, out);
}

void FramePipeline::render(const ViewGeometry& view, LightingRate rate, Shader& shader, const ShadingInputs& inputs,
                           const ShadeRequest& request, ShadedImage& out, const RasterOptions& raster) {
    switch (rate) {
    case LightingRate::per_pixel: {
        RasterOptions planes_only = raster;
        planes_only.planes = complete_gbuffer_ ? GBufferPlanes::all() : shader.gbuffer_planes(inputs);
        rasterizer_.draw_gbuffer(view, gbuffer_, planes_only);
        shade_timed(gbuffer_, shader, inputs, request, out);
        return;
    }
    case LightingRate::per_vertex: {
        const VertexShadingPoints vertices = pack_vertex_points(view);
        shade_timed(vertices.points, shader, inputs, kPointColors, point_colors_);
        rasterizer_.draw_vertex_colors(view, vertices, point_colors_of(point_colors_), inputs.background, colors_,
                                        raster);
        break;
    }
    case LightingRate::per_face: {
        const FaceShadingPoints faces = pack_face_points(view);
        shade_timed(faces.points, shader, inputs, kPointColors, point_colors_);
        rasterizer_.draw_face_colors(view, faces, point_colors_of(point_colors_), inputs.background, colors_, raster);
        break;
    }
    }
    color_frame_to_image(colors_, request, out);
}

void color_frame_to_image(const ColorFrame& frame, const ShadeRequest& request, ShadedImage& image) {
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

}  // namespace phongcl
