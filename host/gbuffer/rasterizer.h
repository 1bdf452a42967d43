// Stage 3, rasterization (the G-buffer stage): triangles in eye space → visible surface per pixel (a G-buffer or colors).
//
// The stages, per frame (details in README.md, "The pipeline"):
//  1. vertices: clip = clip_from_view · pos_view, outcodes, window coordinates snapped to
//     fixed point with kSubpixelBits fractional bits (one snap per vertex, so shared edges match);
//  2. triangles: dropped when all three vertices lie beyond one plane; clipped in homogeneous
//     space (geometry/clipping.h) against near, far and the guard band when they cross one;
//     culled by facing (counter-clockwise in the window, as glFrontFace(GL_CCW), after undoing a
//     mirroring transform); binned into kTileSize² tiles, split across threads in order;
//  3. tiles, spread over the threads: integer edge functions at pixel centers (x+½, y+½) with
//     the top-left fill rule, the depth test GL_LESS against a depth buffer cleared to 1 (the
//     first triangle drawn wins a tie), then each pixel's winner is interpolated perspective-
//     correctly (attribute/w and 1/w) and written out; every pixel of the frame is written, so
//     the output needs no clearing.
// Results do not depend on the thread count: triangles reach each tile in submission order.
#pragma once

#include "gbuffer/color_frame.h"
#include "gbuffer/gbuffer.h"
#include "gbuffer/shading_points.h"
#include "geometry/view_geometry.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace phongcl {

inline constexpr int kSubpixelBits = 8;
inline constexpr int kTileSize = 64;
// The largest image side: keeps window coordinates (≤ 4.5 × the side, see clipping.h) and the
// edge functions' products inside 64-bit integers with room to spare.
inline constexpr int kMaxImageSide = 32768;

// A test and debugging hook: how many fragments each pixel received, before the depth test,
// from front-facing and from back-facing triangles (culled ones generate none).
struct FragmentCounts {
    int width = 0;
    int height = 0;
    std::vector<std::uint32_t> front, back;  // row-major, row 0 at the top
};

// A benchmarking hook: where one frame's time went.
struct RasterStats {
    double vertex_seconds = 0.0;  // clip coordinates, outcodes, window coordinates
    double setup_seconds = 0.0;   // clipping, culling, triangle setup, binning
    double tile_seconds = 0.0;    // edge functions, depth test, resolve into the output
    std::size_t triangles = 0;    // set up and binned (after culling and clipping)
    std::size_t bin_entries = 0;  // triangle-tile pairs
};

// A horizontal band of the frame, rows [begin, end) (row 0 at the top): what one part of a frame
// split across processes rasterizes. The default, end < 0, is every row.
struct RowRange {
    int begin = 0;
    int end = -1;
};

// `rows` with end < 0 resolved to `height`. Throws InternalError for a band outside [0, height).
// An empty band (begin == end) is drawn as nothing: an output of no rows.
RowRange resolve_rows(const RowRange& rows, int height);

struct RasterOptions {
    int threads = 0;                            // 0: std::thread::hardware_concurrency()
    // draw_gbuffer: the planes to store (GBufferPlanes says what a G-buffer without some means).
    GBufferPlanes planes = GBufferPlanes::all();
    // Only these rows are rasterized, and the output holds only them (its row 0 is rows.begin).
    // Each pixel of a band is the pixel of the whole frame bit for bit: window coordinates are
    // those of the whole frame, the edge functions are exact integers evaluated at each pixel,
    // and every tile still takes its triangles in submission order.
    RowRange rows;
    FragmentCounts* fragment_counts = nullptr;  // filled when given
    RasterStats* stats = nullptr;               // filled when given
};

// Holds scratch memory between frames; one Rasterizer per thread of the caller.
class Rasterizer {
public:
    Rasterizer();
    ~Rasterizer();
    Rasterizer(const Rasterizer&) = delete;
    Rasterizer& operator=(const Rasterizer&) = delete;

    // Per-pixel shading: writes every pixel of `out` (resized to the view, or to its band of
    // options.rows, when it differs):
    // eye-space position, the interpolated (not unit) normal, flipped on a kept back face when
    // view.two_side, and the material of the face it sees (ViewObject::face_material: a kept
    // back face's back material when view.two_side); background pixels get PHONGCL_BACKGROUND
    // and zero position and normal.
    void draw_gbuffer(const ViewGeometry& view, GBuffer& out, const RasterOptions& options = {});

    // Gouraud: colors.red/green/blue[k] is the color of point k of `vertices` (for example the
    // `color` planes Shader::shade wrote for vertices.points). Each triangle interpolates its corners'
    // colors perspective-correctly; a kept back face uses its back_corners when the object has them.
    void draw_vertex_colors(const ViewGeometry& view, const VertexShadingPoints& vertices, const PointColors& colors,
                            const glm::vec3& background, ColorFrame& out, const RasterOptions& options = {});

    // Flat: each triangle is filled with the color of its point in `faces` (colors as above).
    void draw_face_colors(const ViewGeometry& view, const FaceShadingPoints& faces, const PointColors& colors,
                          const glm::vec3& background, ColorFrame& out, const RasterOptions& options = {});

    struct Scratch;

private:
    std::unique_ptr<Scratch> scratch_;
};

// One frame with a temporary Rasterizer.
GBuffer rasterize_gbuffer(const ViewGeometry& view, const RasterOptions& options = {});

}  // namespace phongcl
