// The pipeline, one frame: rasterize, light at the method's points, gather the colors into an image.
//
// render_scene and the benchmark both drive their frames through a FramePipeline, so what the
// benchmark times is what the command line renders: the same steps, in the same order, with the
// same color-to-image rule. It keeps the rasterizer's scratch memory and its own buffers between
// frames, so a caller that renders many frames (the benchmark) allocates once.
//
//     FramePipeline pipeline;
//     ClShader shader(runtime);
//     pipeline.render(view, LightingRate::per_vertex, shader, inputs, request, image);
#pragma once

#include "gbuffer/color_frame.h"
#include "gbuffer/gbuffer.h"
#include "gbuffer/rasterizer.h"
#include "geometry/view_geometry.h"
#include "shading/shaded_image.h"
#include "shading/shader.h"
#include "shading/shading_inputs.h"

namespace phongcl {

// Where a frame evaluates the lighting equation.
enum class LightingRate {
    per_pixel,   // Phong: the shader lights the rasterized G-buffer
    per_vertex,  // Gouraud: it lights the vertices, the rasterizer interpolates their colors
    per_face,    // flat: it lights each triangle once, the rasterizer fills the triangle
};

class FramePipeline {
public:
    // Rasterizes `view` and lights it with `shader` at `rate`, filling what `request` asks for
    // in `out`. Per-vertex and per-face frames have no sum before the clamp, so they leave the
    // unclamped planes empty. Uncovered pixels get inputs.background. `raster.rows` names a band:
    // then only its rows are rasterized and lit, and `out` (and gbuffer()) hold only them, each
    // pixel the whole frame's bit for bit (a per-vertex or per-face frame still lights every
    // point: its points are not split by rows).
    void render(const ViewGeometry& view, LightingRate rate, Shader& shader, const ShadingInputs& inputs,
                const ShadeRequest& request, ShadedImage& out, const RasterOptions& raster = {});

    // Per-pixel frames rasterize only the planes the shader reads (Shader::gbuffer_planes)
    // unless told to keep every plane, for a G-buffer that will be saved. Off by default.
    void set_complete_gbuffer(bool complete) { complete_gbuffer_ = complete; }

    // Lights a G-buffer the caller already has (a saved one, a synthetic one): a per-pixel frame
    // without its rasterization.
    void shade_gbuffer(const GBuffer& gbuffer, Shader& shader, const ShadingInputs& inputs,
                       const ShadeRequest& request, ShadedImage& out);

    // The G-buffer of the last per-pixel render(). Its storage is reused by the next one, so a
    // caller that keeps it moves it out.
    GBuffer& gbuffer() { return gbuffer_; }

    // The wall time of the last shader call alone (lighting the pixels or the points), without
    // rasterization or gathering colors: the part of a frame the shader is responsible for.
    double last_shade_seconds() const { return last_shade_seconds_; }

private:
    void shade_timed(const GBuffer& points, Shader& shader, const ShadingInputs& inputs,
                     const ShadeRequest& request, ShadedImage& out);

    Rasterizer rasterizer_;
    GBuffer gbuffer_;
    ShadedImage point_colors_;  // per-vertex and per-face frames: the colors lit at the points
    ColorFrame colors_;         // per-vertex and per-face frames: the rasterized colors
    double last_shade_seconds_ = 0.0;
    bool complete_gbuffer_ = false;
};

// Gouraud and flat frames end in a ColorFrame; the image takes its colors (the lighting was
// clamped and depth-cued per point already) and quantizes them as every shader does.
void color_frame_to_image(const ColorFrame& frame, const ShadeRequest& request, ShadedImage& image);

}  // namespace phongcl
