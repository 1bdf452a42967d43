// Stage 2, geometry: clipping triangles in homogeneous clip space, before the perspective divide.
#include "geometry/clipping.h"

#include <utility>

namespace phongcl {
namespace {

// The signed distance-like value of `p` for plane `bit`: ≥ 0 inside.
float plane_value(unsigned bit, const glm::vec4& p) {
    switch (bit) {
        case kClipNear: return p.z + p.w;
        case kClipFar: return p.w - p.z;
        case kClipLeft: return p.x + kGuardBand * p.w;
        case kClipRight: return kGuardBand * p.w - p.x;
        case kClipBottom: return p.y + kGuardBand * p.w;
        default: return kGuardBand * p.w - p.y;  // kClipTop
    }
}

ClipVertex lerp(const ClipVertex& inside, const ClipVertex& outside, float t, int attribute_count) {
    ClipVertex v;
    v.clip = inside.clip + t * (outside.clip - inside.clip);
    for (int k = 0; k < attribute_count; ++k)
        v.attributes[std::size_t(k)] = inside.attributes[std::size_t(k)] +
                                       t * (outside.attributes[std::size_t(k)] - inside.attributes[std::size_t(k)]);
    for (int k = attribute_count; k < kMaxClipAttributes; ++k) v.attributes[std::size_t(k)] = 0.0f;
    return v;
}

int clip_against(unsigned bit, const ClipPolygon& in, int count, int attribute_count, ClipPolygon& out) {
    int n = 0;
    for (int i = 0; i < count; ++i) {
        const ClipVertex& a = in[std::size_t(i)];
        const ClipVertex& b = in[std::size_t((i + 1) % count)];
        const float da = plane_value(bit, a.clip), db = plane_value(bit, b.clip);
        const bool a_in = da >= 0.0f, b_in = db >= 0.0f;
        if (a_in) out[std::size_t(n++)] = a;
        if (a_in != b_in) {
            const ClipVertex& inside = a_in ? a : b;
            const ClipVertex& outside = a_in ? b : a;
            const float d_in = a_in ? da : db, d_out = a_in ? db : da;
            out[std::size_t(n++)] = lerp(inside, outside, d_in / (d_in - d_out), attribute_count);
        }
    }
    return n;
}

}  // namespace

unsigned clip_outcode(const glm::vec4& p) {
    unsigned code = 0;
    if (p.z < -p.w) code |= kClipNear;
    if (p.z > p.w) code |= kClipFar;
    if (p.x < -kGuardBand * p.w) code |= kClipLeft;
    if (p.x > kGuardBand * p.w) code |= kClipRight;
    if (p.y < -kGuardBand * p.w) code |= kClipBottom;
    if (p.y > kGuardBand * p.w) code |= kClipTop;
    if (p.x < -p.w) code |= kViewLeft;
    if (p.x > p.w) code |= kViewRight;
    if (p.y < -p.w) code |= kViewBottom;
    if (p.y > p.w) code |= kViewTop;
    return code;
}

int clip_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c, unsigned planes,
                  int attribute_count, ClipPolygon& out) {
    ClipPolygon scratch;
    ClipPolygon* current = &out;
    ClipPolygon* next = &scratch;
    out[0] = a;
    out[1] = b;
    out[2] = c;
    int count = 3;
    for (unsigned bit = 1; bit <= kClipTop && count > 0; bit <<= 1) {
        if (!(planes & bit)) continue;
        count = clip_against(bit, *current, count, attribute_count, *next);
        std::swap(current, next);
    }
    if (current != &out)
        for (int i = 0; i < count; ++i) out[std::size_t(i)] = (*current)[std::size_t(i)];
    return count < 3 ? 0 : count;
}

}  // namespace phongcl
