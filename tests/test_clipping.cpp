// Tests for stage 2, geometry: homogeneous clipping.
#include "geometry/clipping.h"

#include <catch2/catch.hpp>

using namespace phongcl;

namespace {

// An affine function of clip coordinates, carried as an attribute: clipping must reproduce it.
float affine(const glm::vec4& c) { return 2.0f * c.x - 3.0f * c.y + 0.5f * c.z + c.w + 1.0f; }

ClipVertex vertex(const glm::vec4& clip) {
    ClipVertex v;
    v.clip = clip;
    v.attributes.fill(0.0f);
    v.attributes[0] = affine(clip);
    return v;
}

}  // namespace

TEST_CASE("Outcodes name each plane a point lies beyond", "[clip]") {
    REQUIRE(clip_outcode({0, 0, 0, 1}) == 0u);
    REQUIRE(clip_outcode({0, 0, -2, 1}) == kClipNear);
    REQUIRE(clip_outcode({0, 0, 2, 1}) == kClipFar);
    REQUIRE(clip_outcode({-2, 0, 0, 1}) == kViewLeft);
    REQUIRE(clip_outcode({-9, 0, 0, 1}) == (kViewLeft | kClipLeft));
    REQUIRE(clip_outcode({0, 9, 0, 1}) == (kViewTop | kClipTop));
    // Behind the camera (w < 0) a perspective point always fails the near plane.
    REQUIRE((clip_outcode({0, 0, 0.5f, -1}) & kClipNear) != 0u);
}

TEST_CASE("A triangle inside every plane comes out unchanged", "[clip]") {
    const ClipVertex a = vertex({0, 0, 0, 1}), b = vertex({0.5f, 0, 0, 1}), c = vertex({0, 0.5f, 0, 1});
    ClipPolygon out;
    REQUIRE(clip_triangle(a, b, c, kClipPlanes, 1, out) == 3);
    REQUIRE(out[0].clip == a.clip);
    REQUIRE(out[1].clip == b.clip);
    REQUIRE(out[2].clip == c.clip);
}

TEST_CASE("A triangle crossing the near plane loses the part in front of it and keeps its attributes affine", "[clip]") {
    // w = −z_eye for a perspective camera; one vertex behind the eye.
    const ClipVertex a = vertex({0, 0, 3, 4}), b = vertex({1, 0, 1, 2}), c = vertex({0, 1, -3, -2});
    ClipPolygon out;
    const int n = clip_triangle(a, b, c, kClipNear, 1, out);
    REQUIRE(n == 4);
    for (int i = 0; i < n; ++i) {
        const ClipVertex& v = out[std::size_t(i)];
        REQUIRE(v.clip.z + v.clip.w >= -1e-6f);
        REQUIRE(v.clip.w > 0.0f);
        REQUIRE(v.attributes[0] == Approx(affine(v.clip)).margin(1e-5));
    }
    // Two vertices lie exactly on the plane.
    int on_plane = 0;
    for (int i = 0; i < n; ++i) on_plane += std::abs(out[std::size_t(i)].clip.z + out[std::size_t(i)].clip.w) < 1e-6f;
    REQUIRE(on_plane == 2);
}

TEST_CASE("A triangle wholly behind the camera clips to nothing", "[clip]") {
    const ClipVertex a = vertex({0, 0, -1.5f, -1}), b = vertex({1, 0, -1.5f, -1}), c = vertex({0, 1, -1.5f, -1});
    ClipPolygon out;
    REQUIRE(clip_triangle(a, b, c, kClipNear, 1, out) == 0);
}

TEST_CASE("Two triangles sharing an edge cut it at bit-identical points", "[clip]") {
    const ClipVertex p = vertex({0.1f, 0.2f, 0.3f, 1.0f}), q = vertex({0.7f, -0.3f, -3.1f, -1.3f});
    const ClipVertex r = vertex({-0.4f, 0.6f, 0.2f, 1.1f}), s = vertex({0.9f, 0.8f, 0.5f, 1.2f});
    ClipPolygon first, second;
    const int n1 = clip_triangle(p, q, r, kClipNear | kClipFar, 1, first);
    const int n2 = clip_triangle(q, p, s, kClipNear | kClipFar, 1, second);  // edge p–q the other way round
    REQUIRE(n1 > 0);
    REQUIRE(n2 > 0);
    int shared = 0;
    for (int i = 0; i < n1; ++i)
        for (int j = 0; j < n2; ++j) shared += first[std::size_t(i)].clip == second[std::size_t(j)].clip;
    REQUIRE(shared == 2);  // p itself and the cut point on p–q
}

TEST_CASE("The guard band clips only what lies beyond it", "[clip]") {
    const ClipVertex a = vertex({0, 0, 0, 1}), b = vertex({100, 0, 0, 1}), c = vertex({0, 100, 0, 1});
    ClipPolygon out;
    const int n = clip_triangle(a, b, c, kClipRight | kClipTop, 1, out);
    REQUIRE(n == 4);
    for (int i = 0; i < n; ++i) {
        REQUIRE(out[std::size_t(i)].clip.x <= kGuardBand * out[std::size_t(i)].clip.w * (1 + 1e-6f));
        REQUIRE(out[std::size_t(i)].clip.y <= kGuardBand * out[std::size_t(i)].clip.w * (1 + 1e-6f));
        REQUIRE(out[std::size_t(i)].attributes[0] == Approx(affine(out[std::size_t(i)].clip)).margin(1e-4));
    }
}
