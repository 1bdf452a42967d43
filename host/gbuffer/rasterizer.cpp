// Stage 3, rasterization: triangles in eye space → visible surface per pixel (a G-buffer or colors).
#include "gbuffer/rasterizer.h"

#include "errors.h"
#include "geometry/clipping.h"
#include "support/worker_pool.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace phongcl {
namespace {

constexpr std::int64_t kOne = std::int64_t(1) << kSubpixelBits;  // one pixel in fixed point
constexpr std::int64_t kHalf = kOne / 2;                          // pixel centers sit at +½
constexpr int kTilePixels = kTileSize * kTileSize;
constexpr std::size_t kPrefetchAhead = 4;  // triangles

// A vertex in window space: x, y in fixed point (row 0 at the top, so y grows downward),
// z the depth in [0, 1] (glDepthRange(0, 1)), inv_w = 1/w_clip for perspective correction.
struct WindowVertex {
    std::int32_t x = 0, y = 0;
    float z = 0.0f, inv_w = 0.0f;
};

// Snaps to the fixed-point grid, rounding halves away from zero (truncation is one instruction,
// where llround is a library call). False for a point that is not finite or not in front of the
// eye, which inside the guard band only a degenerate projection produces.
bool to_window(const glm::vec4& clip, int width, int height, WindowVertex& out) {
    if (!(clip.w > 0.0f)) return false;
    const double inv_w = 1.0 / double(clip.w);
    const double x = (double(clip.x) * inv_w + 1.0) * 0.5 * double(width) * double(kOne);
    const double y = (1.0 - double(clip.y) * inv_w) * 0.5 * double(height) * double(kOne);
    const double z = (double(clip.z) * inv_w + 1.0) * 0.5;
    constexpr double kLimit = 2147483000.0;  // int32, with room for the rounding
    if (!(std::abs(x) < kLimit && std::abs(y) < kLimit && std::abs(z) < 2.0)) return false;
    out.x = static_cast<std::int32_t>(x >= 0.0 ? x + 0.5 : x - 0.5);
    out.y = static_cast<std::int32_t>(y >= 0.0 ? y + 0.5 : y - 0.5);
    out.z = static_cast<float>(z);
    out.inv_w = static_cast<float>(inv_w);
    return true;
}

// floor(a / b) for b > 0.
std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    return a >= 0 ? a / b : -((-a + b - 1) / b);
}

// A triangle ready to rasterize: vertices ordered so its edge functions are positive inside.
struct Triangle {
    std::int32_t x[3], y[3];
    float z[3];
    float inv_w[3];
    float attributes[3][kMaxClipAttributes];
    std::uint32_t material;
    std::int32_t px0, py0, px1, py1;  // the pixels whose centers the bounding box holds, clipped to the frame
    bool front;
    // G-buffers: every corner's position lies within half the usable-pixel bound
    // (PHONGCL_POSITION_MAX), so every pixel's does: perspective-correct weights are in
    // [0, 1] and sum to 1 up to rounding, which a factor of 2 covers with room to spare.
    // Without a position plane only the other triangles need their positions interpolated.
    bool positions_usable;
};

// Edge k runs from vertex k+1 to vertex k+2; E_k(P) = (Xb−Xa)(Py−Ya) − (Yb−Ya)(Px−Xa) is
// twice the area of (a, b, P), so E_k / (E_0 + E_1 + E_2) is P's barycentric weight of vertex k.
struct Edge {
    std::int64_t a_x, a_y;  // dE/dPx = −(Yb−Ya), dE/dPy = Xb−Xa, in fixed-point units
    std::int64_t ax, ay;    // the edge's start
    bool top_left;
};

Edge edge(const Triangle& t, int k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    Edge e;
    e.a_x = -(std::int64_t(t.y[b]) - t.y[a]);
    e.a_y = std::int64_t(t.x[b]) - t.x[a];
    e.ax = t.x[a];
    e.ay = t.y[a];
    // Top-left rule: a pixel center exactly on an edge belongs to the triangle when the edge is
    // a left edge (the inside lies toward +x) or a top edge (horizontal, inside below, +y).
    // The two triangles sharing an edge see opposite gradients, so exactly one of them owns it.
    e.top_left = e.a_x > 0 || (e.a_x == 0 && e.a_y > 0);
    return e;
}

std::int64_t edge_value(const Edge& e, std::int64_t px, std::int64_t py) {
    return e.a_y * (py - e.ay) + e.a_x * (px - e.ax);
}

enum class Mode { gbuffer, vertex_colors, face_colors };

struct Inputs {
    Mode mode = Mode::gbuffer;
    const ViewGeometry* view = nullptr;
    const VertexShadingPoints* vertices = nullptr;
    const FaceShadingPoints* faces = nullptr;
    const PointColors* colors = nullptr;
};

int attribute_count(Mode mode) {
    switch (mode) {
        case Mode::gbuffer: return 6;        // position, normal
        case Mode::vertex_colors: return 6;  // front color, back color
        default: return 0;                   // a face's color is constant: nothing to clip or interpolate
    }
}

constexpr std::size_t kVerticesPerChunk = 4096;
constexpr std::size_t kMinTrianglesPerChunk = 2048;
constexpr std::size_t kChunksPerThread = 8;

}  // namespace

struct Rasterizer::Scratch {
    std::vector<std::vector<glm::vec4>> clip;           // per object, per vertex
    std::vector<std::vector<unsigned>> outcode;
    std::vector<std::vector<WindowVertex>> window;      // valid where the outcode has no clip plane
    // Triangles are set up in chunks of consecutive triangles, each into its own list (on its
    // own cache line: two threads growing neighbouring lists would otherwise fight over the
    // line that holds both end pointers).
    struct alignas(64) Chunk {
        std::vector<Triangle> triangles;
    };
    std::vector<Chunk> chunks;
    // Then binned by a counting sort over the chunks in order, so each tile's list keeps the
    // submission order: tile i draws bin_entries[bin_start[i] .. bin_start[i + 1]).
    std::vector<std::size_t> bin_start;
    std::vector<const Triangle*> bin_entries;
    std::unique_ptr<WorkerPool> pool;  // threads − 1 helpers, kept from frame to frame
};

namespace {

struct Frame {
    const Inputs& in;
    Rasterizer::Scratch& scratch;
    int width, height;
    int tiles_x, tiles_y;  // tiles_y: the tile rows the band touches, from first_tile_row
    FragmentCounts* counts;
    RowRange rows;         // resolved: the band drawn
    int first_tile_row;
};

void load_attributes(const Inputs& in, std::size_t o, std::size_t t, int corner, float* out) {
    const ViewObject& object = in.view->objects[o];
    if (in.mode == Mode::gbuffer) {
        // Copied as bytes: through glm::vec3 temporaries the compiler went by the stack and
        // stalled on store forwarding, which cost more than the rest of triangle setup.
        const std::uint32_t v = object.mesh->triangles[t][corner];
        std::memcpy(out, &object.pos_view[v], sizeof(glm::vec3));
        std::memcpy(out + 3, &object.normal_view[v], sizeof(glm::vec3));
    } else if (in.mode == Mode::vertex_colors) {
        const PointColors& c = *in.colors;
        const std::uint32_t front = in.vertices->front_corners[o][t][corner];
        const auto& back_corners = in.vertices->back_corners[o];
        const std::uint32_t back = back_corners.empty() ? front : back_corners[t][corner];
        out[0] = c.red[front], out[1] = c.green[front], out[2] = c.blue[front];
        out[3] = c.red[back], out[4] = c.green[back], out[5] = c.blue[back];
    }
}

// What depends on the facing, once it is known.
void finish_attributes(const Inputs& in, std::size_t o, std::size_t t, Triangle& tri) {
    if (in.mode == Mode::gbuffer) {
        if (!tri.front && in.view->two_side)
            for (auto& a : tri.attributes) a[3] = -a[3], a[4] = -a[4], a[5] = -a[5];
    } else if (in.mode == Mode::vertex_colors) {
        if (!tri.front)
            for (auto& a : tri.attributes) a[0] = a[3], a[1] = a[4], a[2] = a[5];
    } else {
        const std::size_t point = in.faces->first_face[o] + t;
        tri.attributes[0][0] = in.colors->red[point];
        tri.attributes[0][1] = in.colors->green[point];
        tri.attributes[0][2] = in.colors->blue[point];
    }
}

bool culled(CullFace cull, bool front) {
    return (cull == CullFace::back && !front) || (cull == CullFace::front && front);
}

// Twice the signed area in window space; negative = counter-clockwise as seen on screen
// (y grows downward here), which is OpenGL's front face.
std::int64_t signed_area(const WindowVertex& a, const WindowVertex& b, const WindowVertex& c) {
    return (std::int64_t(b.x) - a.x) * (std::int64_t(c.y) - a.y) - (std::int64_t(b.y) - a.y) * (std::int64_t(c.x) - a.x);
}

// Sets up one triangle and bins it. `facing` is −1 to take the facing from this triangle, or the
// facing (0 back, 1 front) of the clipped polygon it was cut from. `attributes` null: the
// triangle is unclipped and its attributes are read from the mesh, after culling, so culled
// faces never touch the vertex attributes.
void emit(Frame& f, std::size_t chunk, std::size_t o, std::size_t t, const WindowVertex* v[3],
          const float* const* attributes, int facing) {
    const ViewObject& object = f.in.view->objects[o];
    const std::int64_t area = signed_area(*v[0], *v[1], *v[2]);
    if (area == 0) return;
    const bool counter_clockwise = area < 0;
    const bool front = counter_clockwise != object.mirrored;
    if (facing >= 0 && front != (facing == 1)) return;  // a sliver that snapping turned over
    if (facing < 0 && culled(object.cull, front)) return;

    const int order[3] = {0, counter_clockwise ? 2 : 1, counter_clockwise ? 1 : 2};
    std::int64_t min_x = INT64_MAX, min_y = INT64_MAX, max_x = INT64_MIN, max_y = INT64_MIN;
    for (int k = 0; k < 3; ++k) {
        min_x = std::min<std::int64_t>(min_x, v[k]->x), max_x = std::max<std::int64_t>(max_x, v[k]->x);
        min_y = std::min<std::int64_t>(min_y, v[k]->y), max_y = std::max<std::int64_t>(max_y, v[k]->y);
    }
    // The pixels whose centers x·one + ½ lie in [min, max].
    const std::int64_t px0 = std::max<std::int64_t>(0, floor_div(min_x - kHalf + kOne - 1, kOne));
    const std::int64_t py0 = std::max<std::int64_t>(f.rows.begin, floor_div(min_y - kHalf + kOne - 1, kOne));
    const std::int64_t px1 = std::min<std::int64_t>(f.width - 1, floor_div(max_x - kHalf, kOne));
    const std::int64_t py1 = std::min<std::int64_t>(f.rows.end - 1, floor_div(max_y - kHalf, kOne));
    if (px0 > px1 || py0 > py1) return;

    Triangle& tri = f.scratch.chunks[chunk].triangles.emplace_back();
    const int count = attribute_count(f.in.mode);
    for (int k = 0; k < 3; ++k) {
        const WindowVertex& w = *v[order[k]];
        tri.x[k] = w.x, tri.y[k] = w.y, tri.z[k] = w.z, tri.inv_w[k] = w.inv_w;
        if (attributes)
            for (int j = 0; j < count; ++j) tri.attributes[k][j] = attributes[order[k]][j];
        else
            load_attributes(f.in, o, t, order[k], tri.attributes[k]);
    }
    tri.material = object.face_material(t, front, f.in.view->two_side);
    tri.px0 = std::int32_t(px0), tri.py0 = std::int32_t(py0), tri.px1 = std::int32_t(px1), tri.py1 = std::int32_t(py1);
    tri.front = front;
    tri.positions_usable = true;
    if (f.in.mode == Mode::gbuffer)
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 3; ++j)
                tri.positions_usable &= std::abs(tri.attributes[k][j]) <= PHONGCL_POSITION_MAX * 0.5f;
    finish_attributes(f.in, o, t, tri);
}

void clip_and_emit(Frame& f, std::size_t chunk, std::size_t o, std::size_t t, unsigned planes) {
    const ViewObject& object = f.in.view->objects[o];
    const glm::uvec3 tri = object.mesh->triangles[t];
    const int count = attribute_count(f.in.mode);
    ClipVertex corners[3];
    for (int k = 0; k < 3; ++k) {
        corners[k].clip = f.scratch.clip[o][tri[k]];
        corners[k].attributes.fill(0.0f);
        load_attributes(f.in, o, t, k, corners[k].attributes.data());
    }
    ClipPolygon polygon;
    const int n = clip_triangle(corners[0], corners[1], corners[2], planes, count, polygon);
    if (n == 0) return;
    WindowVertex window[kMaxClipVertices];
    for (int i = 0; i < n; ++i)
        if (!to_window(polygon[std::size_t(i)].clip, f.width, f.height, window[i])) return;
    // The polygon's facing, from its whole area (as OpenGL defines it for clipped polygons).
    std::int64_t area = 0;
    for (int i = 1; i + 1 < n; ++i) area += signed_area(window[0], window[i], window[i + 1]);
    if (area == 0) return;
    const bool front = (area < 0) != object.mirrored;
    if (culled(object.cull, front)) return;
    for (int i = 1; i + 1 < n; ++i) {
        const WindowVertex* v[3] = {&window[0], &window[i], &window[i + 1]};
        const float* a[3] = {polygon[0].attributes.data(), polygon[std::size_t(i)].attributes.data(),
                             polygon[std::size_t(i + 1)].attributes.data()};
        emit(f, chunk, o, t, v, a, front ? 1 : 0);
    }
}

void setup_triangles(Frame& f, std::size_t chunk, std::size_t begin, std::size_t end,
                     const std::vector<std::size_t>& first_triangle) {
    const auto& objects = f.in.view->objects;
    std::size_t o = std::size_t(std::upper_bound(first_triangle.begin(), first_triangle.end(), begin) -
                                first_triangle.begin()) - 1;
    for (std::size_t g = begin; g < end; ++g) {
        while (g >= first_triangle[o + 1]) ++o;
        const std::size_t t = g - first_triangle[o];
        const glm::uvec3 tri = objects[o].mesh->triangles[t];
        const auto& outcode = f.scratch.outcode[o];
        const unsigned c0 = outcode[tri.x], c1 = outcode[tri.y], c2 = outcode[tri.z];
        if (c0 & c1 & c2) continue;  // all three beyond one plane or one side of the viewport
        const unsigned planes = (c0 | c1 | c2) & kClipPlanes;
        if (planes) {
            clip_and_emit(f, chunk, o, t, planes);
            continue;
        }
        const auto& window = f.scratch.window[o];
        const WindowVertex* v[3] = {&window[tri.x], &window[tri.y], &window[tri.z]};
        emit(f, chunk, o, t, v, nullptr, -1);
    }
}

struct Tile {
    int x0, y0, x1, y1;  // inclusive pixel bounds, inside the frame
};

// A tile's depth buffer and, per pixel, the triangle that won it. Only depth is cleared: a
// pixel is covered exactly when its depth is below the cleared 1 (GL_LESS never writes 1), so
// owner is read only there and never needs clearing itself.
struct TileBuffers {
    std::vector<float> depth = std::vector<float>(kTilePixels);
    std::vector<const Triangle*> owner = std::vector<const Triangle*>(kTilePixels);
    bool empty = true;  // no triangle reached this tile: every pixel is background

    const Triangle* owner_at(std::size_t i) const { return depth[i] < 1.0f ? owner[i] : nullptr; }
};

template <bool kCount>
void rasterize_in_tile(const Triangle& t, const Tile& tile, TileBuffers& buffers, FragmentCounts* counts, int width) {
    const int x0 = std::max(t.px0, tile.x0), x1 = std::min(t.px1, tile.x1);
    const int y0 = std::max(t.py0, tile.y0), y1 = std::min(t.py1, tile.y1);
    if (x0 > x1 || y0 > y1) return;
    const std::int64_t px = x0 * kOne + kHalf, py = y0 * kOne + kHalf;
    std::int64_t row[3], step_x[3], step_y[3];
    for (int k = 0; k < 3; ++k) {
        const Edge e = edge(t, k);
        // Integer edge values: E ≥ 1 on the inside, E = 0 on the edge; subtracting 1 on edges
        // that are not top-left makes "E ≥ 0" the whole fill rule.
        row[k] = edge_value(e, px, py) - (e.top_left ? 0 : 1);
        step_x[k] = e.a_x * kOne;
        step_y[k] = e.a_y * kOne;
    }
    // Depth is affine in window space: z = z0 + λ1 (z1 − z0) + λ2 (z2 − z0), λk = E_k / area.
    const std::int64_t area = (std::int64_t(t.x[1]) - t.x[0]) * (std::int64_t(t.y[2]) - t.y[0]) -
                              (std::int64_t(t.y[1]) - t.y[0]) * (std::int64_t(t.x[2]) - t.x[0]);
    const double inv_area = 1.0 / double(area);
    const float dz1 = float((double(t.z[1]) - t.z[0]) * inv_area), dz2 = float((double(t.z[2]) - t.z[0]) * inv_area);
    for (int y = y0; y <= y1; ++y) {
        std::int64_t e0 = row[0], e1 = row[1], e2 = row[2];
        float* depth = buffers.depth.data() + (y - tile.y0) * kTileSize - tile.x0;
        const Triangle** owner = buffers.owner.data() + (y - tile.y0) * kTileSize - tile.x0;
        bool entered = false;
        for (int x = x0; x <= x1; ++x) {
            if ((e0 | e1 | e2) >= 0) {
                entered = true;
                // The fill rule's bias (at most 1 in units of 2^-16 pixel²) is left in: it moves
                // depth by a negligible, deterministic amount.
                const float z = t.z[0] + float(e1) * dz1 + float(e2) * dz2;
                if (kCount) {
                    auto& plane = t.front ? counts->front : counts->back;
                    ++plane[std::size_t(y) * std::size_t(width) + std::size_t(x)];
                }
                if (z < depth[x]) {  // GL_LESS: an equal depth keeps the triangle drawn first
                    depth[x] = z;
                    owner[x] = &t;
                }
            } else if (entered) {
                break;  // a triangle is convex: its span on a row ends once left
            }
            e0 += step_x[0], e1 += step_x[1], e2 += step_x[2];
        }
        row[0] += step_y[0], row[1] += step_y[1], row[2] += step_y[2];
    }
}

// The perspective-correct weights of the three vertices at the center of pixel (x, y):
// b_k = (λ_k / w_k) / Σ (λ_j / w_j), from exact integer edge values, so they never leave [0, 1].
// Evaluated afresh at every pixel: stepping the edge values along runs of one triangle measured
// slower (its branch and serial dependency cost more than the three products it saves).
void perspective_weights(const Triangle& t, int x, int y, float b[3]) {
    const std::int64_t px = x * kOne + kHalf, py = y * kOne + kHalf;
    float sum = 0.0f;
    for (int k = 0; k < 3; ++k) {
        b[k] = float(edge_value(edge(t, k), px, py)) * t.inv_w[k];
        sum += b[k];
    }
    const float inv_sum = 1.0f / sum;
    for (int k = 0; k < 3; ++k) b[k] *= inv_sum;
}

float interpolate(const Triangle& t, const float b[3], int j) {
    return b[0] * t.attributes[0][j] + b[1] * t.attributes[1][j] + b[2] * t.attributes[2][j];
}

// Copies a resolved row into a plane. The G-buffer is far larger than the caches and is not
// read again here, so where the row is 16-byte aligned it goes out with non-temporal stores:
// they skip reading each line before overwriting it, which halves the memory traffic.
template <class T>
void store_row(T* destination, const T* source, int count) {
    static_assert(sizeof(T) == 4, "rows hold 4-byte values");
#if defined(__SSE2__)
    if ((reinterpret_cast<std::uintptr_t>(destination) & 15) == 0) {
        int i = 0;
        for (; i + 4 <= count; i += 4)
            _mm_stream_si128(reinterpret_cast<__m128i*>(destination + i),
                             _mm_load_si128(reinterpret_cast<const __m128i*>(source + i)));
        for (; i < count; ++i) destination[i] = source[i];
        return;
    }
#endif
    std::memcpy(destination, source, std::size_t(count) * sizeof(T));
}

// The same for a row of bytes (the coverage plane): 16 at a time where aligned.
void store_byte_row(std::uint8_t* destination, const std::uint8_t* source, int count) {
#if defined(__SSE2__)
    if ((reinterpret_cast<std::uintptr_t>(destination) & 15) == 0) {
        int i = 0;
        for (; i + 16 <= count; i += 16)
            _mm_stream_si128(reinterpret_cast<__m128i*>(destination + i),
                             _mm_loadu_si128(reinterpret_cast<const __m128i*>(source + i)));
        for (; i < count; ++i) destination[i] = source[i];
        return;
    }
#endif
    std::memcpy(destination, source, std::size_t(count));
}

// Makes this thread's non-temporal stores visible before the frame is handed back.
void finish_stores() {
#if defined(__SSE2__)
    _mm_sfence();
#endif
}

// One tile row of every G-buffer plane, resolved in L1 before it is stored.
struct GBufferRow {
    alignas(64) float planes[6][kTileSize];
    alignas(64) std::uint32_t material[kTileSize];
    alignas(64) std::uint8_t coverage[kTileSize];
};

// One covered pixel into the row, in the planes `held` names. Without a position plane the
// position is interpolated only where the triangle could hold an unusable one; there a zero
// normal stands for it, which the shaders light as they light an unusable position
// (emission and global ambient), since nothing else reads positions in such a scene.
inline void resolve_pixel(const Triangle& t, const float b[3], GBufferPlanes held, int j, GBufferRow& row) {
    for (int k = 3; k < 6; ++k) row.planes[k][j] = interpolate(t, b, k);
    if (held.positions) {
        for (int k = 0; k < 3; ++k) row.planes[k][j] = interpolate(t, b, k);
    } else if (!t.positions_usable) {
        bool usable = true;
        for (int k = 0; k < 3; ++k) usable &= std::abs(interpolate(t, b, k)) <= PHONGCL_POSITION_MAX;
        if (!usable)
            for (int k = 3; k < 6; ++k) row.planes[k][j] = 0.0f;
    }
    row.material[j] = t.material;
    row.coverage[j] = 1;
}

// `first_row`: the frame row that is row 0 of `out` (a band's first row).
void resolve_gbuffer(const Tile& tile, const TileBuffers& buffers, int first_row, GBuffer& out) {
    alignas(64) static const float kZeroRow[kTileSize] = {};
    alignas(64) static const std::array<std::uint32_t, kTileSize> kBackgroundRow = [] {
        std::array<std::uint32_t, kTileSize> row;
        row.fill(PHONGCL_BACKGROUND);
        return row;
    }();
    GBufferRow row;
    const GBufferPlanes held = out.planes;
    float* const destinations[6] = {out.pos_x.data(), out.pos_y.data(), out.pos_z.data(),
                                    out.normal_x.data(), out.normal_y.data(), out.normal_z.data()};
    const int first_plane = held.positions ? 0 : 3;
    const auto store_coverage = [&](std::size_t start, const std::uint8_t* source, int count) {
        store_byte_row(out.coverage.data() + start, source, count);
    };
    const int count = tile.x1 - tile.x0 + 1;
    for (int y = tile.y0; y <= tile.y1; ++y) {
        const std::size_t row_start = std::size_t((y - tile.y0) * kTileSize);
        const float* depth = buffers.depth.data() + row_start;
        const std::size_t start = std::size_t(y - first_row) * std::size_t(out.width) + std::size_t(tile.x0);
        bool any = false;
        if (!buffers.empty)
            for (int j = 0; j < count; ++j) any |= depth[j] < 1.0f;
        if (!any) {  // most rows of most frames: background only, stored straight from constants
            for (int k = first_plane; k < 6; ++k) store_row(destinations[k] + start, kZeroRow, count);
            if (held.material)
                store_row(out.material.data() + start, kBackgroundRow.data(), count);
            else
                store_coverage(start, reinterpret_cast<const std::uint8_t*>(kZeroRow), count);
            continue;
        }
        for (int j = 0; j < count; ++j) {
            const Triangle* t = buffers.owner_at(row_start + std::size_t(j));
            if (!t) {
                for (auto& plane : row.planes) plane[j] = 0.0f;
                row.material[j] = PHONGCL_BACKGROUND;
                row.coverage[j] = 0;
                continue;
            }
            float b[3];
            perspective_weights(*t, tile.x0 + j, y, b);
            resolve_pixel(*t, b, held, j, row);
        }
        for (int k = first_plane; k < 6; ++k) store_row(destinations[k] + start, row.planes[k], count);
        if (held.material)
            store_row(out.material.data() + start, row.material, count);
        else
            store_coverage(start, row.coverage, count);
    }
}

void resolve_colors(const Tile& tile, const TileBuffers& buffers, bool per_face, const glm::vec3& background,
                    int first_row, ColorFrame& out) {
    for (int y = tile.y0; y <= tile.y1; ++y)
        for (int x = tile.x0; x <= tile.x1; ++x) {
            const Triangle* t =
                buffers.empty ? nullptr : buffers.owner_at(std::size_t((y - tile.y0) * kTileSize + (x - tile.x0)));
            const std::size_t i = std::size_t(y - first_row) * std::size_t(out.width) + std::size_t(x);
            glm::vec3 color = background;
            if (t && per_face) {
                color = glm::vec3(t->attributes[0][0], t->attributes[0][1], t->attributes[0][2]);
            } else if (t) {
                float b[3];
                perspective_weights(*t, x, y, b);
                color = glm::vec3(interpolate(*t, b, 0), interpolate(*t, b, 1), interpolate(*t, b, 2));
            }
            out.red[i] = color.r;
            out.green[i] = color.g;
            out.blue[i] = color.b;
            out.covered[i] = t ? 1 : 0;
        }
}

int thread_count(const RasterOptions& options) {
    if (options.threads > 0) return std::min(options.threads, 256);
    return std::max(1, std::min(int(std::thread::hardware_concurrency()), 256));
}

void check_frame(const ViewGeometry& view) {
    if (view.width <= 0 || view.height <= 0 || view.width > kMaxImageSide || view.height > kMaxImageSide)
        throw InternalError("rasterizer: image size " + std::to_string(view.width) + "x" +
                            std::to_string(view.height) + " outside [1, " + std::to_string(kMaxImageSide) + "]");
}

// Runs work(chunk, worker) for chunks 0..count−1 on `threads` workers (the caller is worker 0),
// each chunk handed to whichever worker is free, so a core another process holds never stalls
// a stage: the caller then simply does more of the chunks itself.
void for_each_chunk(Rasterizer::Scratch& scratch, int threads, std::size_t count, const WorkerPool::Work& work) {
    if (threads <= 1 || count <= 1) {
        for (std::size_t chunk = 0; chunk < count; ++chunk) work(chunk, 0);
        return;
    }
    if (!scratch.pool || scratch.pool->helpers() != threads - 1) scratch.pool = std::make_unique<WorkerPool>(threads - 1);
    scratch.pool->run(count, work);
}

// The whole frame; `resolve(tile, buffers)` writes a finished tile's pixels.
template <class Resolve>
void draw(const Inputs& in, Rasterizer::Scratch& scratch, const RasterOptions& options, const Resolve& resolve) {
    const ViewGeometry& view = *in.view;
    check_frame(view);
    const int threads = thread_count(options);
    const RowRange rows = resolve_rows(options.rows, view.height);
    if (rows.begin == rows.end) return;  // an empty band: a part of a split frame with no rows
    const int first_tile_row = rows.begin / kTileSize;
    Frame f{in, scratch, view.width, view.height, (view.width + kTileSize - 1) / kTileSize,
            (rows.end - 1) / kTileSize - first_tile_row + 1, options.fragment_counts, rows, first_tile_row};
    if (f.counts) {
        f.counts->width = view.width;
        f.counts->height = view.height;
        f.counts->front.assign(std::size_t(view.width) * std::size_t(view.height), 0);
        f.counts->back.assign(std::size_t(view.width) * std::size_t(view.height), 0);
    }

    const std::size_t object_count = view.objects.size();
    std::vector<std::size_t> first_vertex(object_count + 1, 0), first_triangle(object_count + 1, 0);
    for (std::size_t o = 0; o < object_count; ++o) {
        first_vertex[o + 1] = first_vertex[o] + view.objects[o].pos_view.size();
        first_triangle[o + 1] = first_triangle[o] + view.objects[o].mesh->triangles.size();
    }
    scratch.clip.resize(object_count);
    scratch.outcode.resize(object_count);
    scratch.window.resize(object_count);
    for (std::size_t o = 0; o < object_count; ++o) {
        const std::size_t n = view.objects[o].pos_view.size();
        scratch.clip[o].resize(n);
        scratch.outcode[o].resize(n);
        scratch.window[o].resize(n);
    }
    using Clock = std::chrono::steady_clock;
    const auto seconds_since = [](Clock::time_point start) {
        return std::chrono::duration<double>(Clock::now() - start).count();
    };
    auto start = Clock::now();
    const glm::mat4 clip_from_view = view.camera.clip_from_view;
    const std::size_t vertex_total = first_vertex[object_count];
    for_each_chunk(scratch, threads, (vertex_total + kVerticesPerChunk - 1) / kVerticesPerChunk, [&](std::size_t chunk, int) {
        const std::size_t begin = chunk * kVerticesPerChunk;
        const std::size_t end = std::min(vertex_total, begin + kVerticesPerChunk);
        for (std::size_t o = 0; o < object_count; ++o) {
            const std::size_t lo = std::max(begin, first_vertex[o]), hi = std::min(end, first_vertex[o + 1]);
            for (std::size_t g = lo; g < hi; ++g) {
                const std::size_t v = g - first_vertex[o];
                const glm::vec4 clip = clip_from_view * glm::vec4(view.objects[o].pos_view[v], 1.0f);
                unsigned code = clip_outcode(clip);
                // A vertex that cannot be placed in the window (not finite, or w ≤ 0 inside every
                // plane, which only a degenerate projection gives) goes through clipping, which
                // drops what it cannot place.
                if (!(code & kClipPlanes) && !to_window(clip, f.width, f.height, scratch.window[o][v]))
                    code |= kClipNear;
                scratch.clip[o][v] = clip;
                scratch.outcode[o][v] = code;
            }
        }
    });
    if (options.stats) options.stats->vertex_seconds = seconds_since(start);

    start = Clock::now();
    const std::size_t tile_count = std::size_t(f.tiles_x) * std::size_t(f.tiles_y);
    const std::size_t triangle_total = first_triangle[object_count];
    const std::size_t chunks = std::max<std::size_t>(
        1, std::min(std::size_t(threads) * kChunksPerThread, triangle_total / kMinTrianglesPerChunk));
    scratch.chunks.resize(chunks);
    for (auto& chunk : scratch.chunks) chunk.triangles.clear();
    for_each_chunk(scratch, threads, chunks, [&](std::size_t chunk, int) {
        setup_triangles(f, chunk, triangle_total * chunk / chunks, triangle_total * (chunk + 1) / chunks, first_triangle);
    });
    auto for_each_binning = [&](auto&& add) {
        for (std::size_t c = 0; c < chunks; ++c)
            for (const Triangle& t : scratch.chunks[c].triangles)
                for (int ty = t.py0 / kTileSize; ty <= t.py1 / kTileSize; ++ty)
                    for (int tx = t.px0 / kTileSize; tx <= t.px1 / kTileSize; ++tx)
                        add(std::size_t(ty - f.first_tile_row) * std::size_t(f.tiles_x) + std::size_t(tx), t);
    };
    scratch.bin_start.assign(tile_count + 1, 0);
    for_each_binning([&](std::size_t tile, const Triangle&) { ++scratch.bin_start[tile + 1]; });
    for (std::size_t i = 0; i < tile_count; ++i) scratch.bin_start[i + 1] += scratch.bin_start[i];
    scratch.bin_entries.resize(scratch.bin_start[tile_count]);
    {
        std::vector<std::size_t> fill(scratch.bin_start.begin(), scratch.bin_start.end() - 1);
        for_each_binning([&](std::size_t tile, const Triangle& t) { scratch.bin_entries[fill[tile]++] = &t; });
    }

    if (options.stats) {
        options.stats->setup_seconds = seconds_since(start);
        options.stats->triangles = 0;
        for (const auto& chunk : scratch.chunks) options.stats->triangles += chunk.triangles.size();
        options.stats->bin_entries = scratch.bin_entries.size();
    }

    start = Clock::now();
    std::vector<TileBuffers> worker_buffers(static_cast<std::size_t>(threads));
    for_each_chunk(scratch, threads, tile_count, [&](std::size_t i, int worker) {
        TileBuffers& buffers = worker_buffers[std::size_t(worker)];
        {
            const int tx = int(i % std::size_t(f.tiles_x)), ty = f.first_tile_row + int(i / std::size_t(f.tiles_x));
            const Tile tile{tx * kTileSize, std::max(f.rows.begin, ty * kTileSize),
                            std::min(f.width, (tx + 1) * kTileSize) - 1, std::min(f.rows.end, (ty + 1) * kTileSize) - 1};
            const std::size_t begin = scratch.bin_start[i], end = scratch.bin_start[i + 1];
            buffers.empty = begin == end;
            if (!buffers.empty) std::fill(buffers.depth.begin(), buffers.depth.end(), 1.0f);
            for (std::size_t b = begin; b < end; ++b) {
                // Tiles visit triangles out of setup order, so each record would be a cache
                // miss; fetching a few ahead overlaps the misses.
                if (b + kPrefetchAhead < end) {
                    const char* ahead = reinterpret_cast<const char*>(scratch.bin_entries[b + kPrefetchAhead]);
                    for (std::size_t line = 0; line < sizeof(Triangle); line += 64) __builtin_prefetch(ahead + line);
                }
                const Triangle& t = *scratch.bin_entries[b];
                if (f.counts)
                    rasterize_in_tile<true>(t, tile, buffers, f.counts, f.width);
                else
                    rasterize_in_tile<false>(t, tile, buffers, nullptr, f.width);
            }
            resolve(tile, buffers);
            finish_stores();
        }
    });
    if (options.stats) options.stats->tile_seconds = seconds_since(start);
}

void check_colors(const PointColors& colors, std::size_t points, const char* what) {
    if (colors.count != points || (points > 0 && (!colors.red || !colors.green || !colors.blue)))
        throw InternalError(std::string("rasterizer: ") + what + " colors must have one entry per point (" +
                            std::to_string(points) + ")");
}

}  // namespace

RowRange resolve_rows(const RowRange& rows, int height) {
    const RowRange resolved{rows.begin, rows.end < 0 ? height : rows.end};
    if (resolved.begin < 0 || resolved.begin > resolved.end || resolved.end > height)
        throw InternalError("rasterizer: rows [" + std::to_string(rows.begin) + ", " + std::to_string(rows.end) +
                            ") are not a band of a frame " + std::to_string(height) + " rows high");
    return resolved;
}

Rasterizer::Rasterizer() : scratch_(std::make_unique<Scratch>()) {}
Rasterizer::~Rasterizer() = default;

void Rasterizer::draw_gbuffer(const ViewGeometry& view, GBuffer& out, const RasterOptions& options) {
    check_frame(view);
    const RowRange rows = resolve_rows(options.rows, view.height);
    const int band_height = rows.end - rows.begin;
    // Every pixel of every held plane is written below, so an unchanged layout needs no clearing.
    if (out.width != view.width || out.height != band_height || out.planes != options.planes || !out.sized())
        out.resize(view.width, band_height, options.planes);
    out.first_row = rows.begin;
    out.frame_height = view.height;
    Inputs in;
    in.mode = Mode::gbuffer;
    in.view = &view;
    draw(in, *scratch_, options,
         [&](const Tile& tile, const TileBuffers& buffers) { resolve_gbuffer(tile, buffers, rows.begin, out); });
}

void Rasterizer::draw_vertex_colors(const ViewGeometry& view, const VertexShadingPoints& vertices,
                                    const PointColors& colors, const glm::vec3& background, ColorFrame& out,
                                    const RasterOptions& options) {
    check_frame(view);
    check_colors(colors, vertices.points.pixel_count(), "vertex");
    if (vertices.front_corners.size() != view.objects.size() || vertices.back_corners.size() != view.objects.size())
        throw InternalError("rasterizer: vertex points were packed for another view");
    const RowRange rows = resolve_rows(options.rows, view.height);
    if (out.width != view.width || out.height != rows.end - rows.begin || out.covered.size() != out.pixel_count())
        out.resize(view.width, rows.end - rows.begin);
    Inputs in;
    in.mode = Mode::vertex_colors;
    in.view = &view;
    in.vertices = &vertices;
    in.colors = &colors;
    draw(in, *scratch_, options,
         [&](const Tile& tile, const TileBuffers& buffers) { resolve_colors(tile, buffers, false, background, rows.begin, out); });
}

void Rasterizer::draw_face_colors(const ViewGeometry& view, const FaceShadingPoints& faces, const PointColors& colors,
                                  const glm::vec3& background, ColorFrame& out, const RasterOptions& options) {
    check_frame(view);
    check_colors(colors, faces.points.pixel_count(), "face");
    if (faces.first_face.size() != view.objects.size())
        throw InternalError("rasterizer: face points were packed for another view");
    const RowRange rows = resolve_rows(options.rows, view.height);
    if (out.width != view.width || out.height != rows.end - rows.begin || out.covered.size() != out.pixel_count())
        out.resize(view.width, rows.end - rows.begin);
    Inputs in;
    in.mode = Mode::face_colors;
    in.view = &view;
    in.faces = &faces;
    in.colors = &colors;
    draw(in, *scratch_, options,
         [&](const Tile& tile, const TileBuffers& buffers) { resolve_colors(tile, buffers, true, background, rows.begin, out); });
}

GBuffer rasterize_gbuffer(const ViewGeometry& view, const RasterOptions& options) {
    GBuffer out;
    Rasterizer rasterizer;
    rasterizer.draw_gbuffer(view, out, options);
    return out;
}

}  // namespace phongcl
