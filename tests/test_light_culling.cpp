// Tests, shading: light culling's bounds by hand, its budget rule, and the culled kernel
// against the double reference and the dense kernel on scenes made to be hard for it.
#include "shading/cl_shader.h"
#include "shading/light_culling.h"
#include "shading/reference_shader.h"
#include "shading_test_support.h"
#include "support/test_runtime.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <initializer_list>

using namespace phongcl;
using namespace phongcl::test;

namespace {

constexpr double kHalfStep = 1.0 / 510.0;

phongcl_float4 f4(double x, double y, double z, double w = 0.0) {
    return phongcl_float4{{float(x), float(y), float(z), float(w)}};
}

// A packed point light as plan_shading_kernel makes it: white diffuse, no ambient, no specular.
PhongclLight packed_point(glm::dvec3 p, double kc, double kl, double kq) {
    PhongclLight light{};
    light.position = f4(p.x, p.y, p.z, 1.0);
    light.diffuse = f4(1, 1, 1);
    light.spot = f4(0, 0, -1, -2.0);  // no cone
    light.attenuation = f4(kc, kl, kq, 0.0);
    return light;
}

// One flat tile: the points of [x0, x1] × {y} × [z0, z1], normals +y, kd = 1, nothing else.
TileBounds floor_tile(double x0, double x1, double y, double z0, double z1) {
    TileBounds t;
    t.lit = true;
    t.position_min = {x0, y, z0};
    t.position_max = {x1, y, z1};
    t.normal_min = t.normal_max = {0.0, 1.0, 0.0};
    t.plane_offset_min = y;  // N·P = y on the whole tile
    // The infinite viewer's V = +z mirrored about +y: M = -V, M·P = -z.
    t.mirror_min = t.mirror_max = {0.0, 0.0, -1.0};
    t.mirror_offset_min = -z1;
    t.diffuse_max = glm::dvec3(1.0);
    return t;
}

// The largest diffuse a point light adds to the tile's floor, by brute force over a fine grid.
double largest_diffuse_on_floor(const PhongclLight& light, const TileBounds& t) {
    const glm::dvec3 p(light.position.s[0], light.position.s[1], light.position.s[2]);
    double best = 0.0;
    for (int i = 0; i <= 200; ++i)
        for (int k = 0; k <= 200; ++k) {
            const glm::dvec3 s = glm::mix(t.position_min, t.position_max, glm::dvec3(i / 200.0, 0.0, k / 200.0));
            const glm::dvec3 l = p - s;
            const double d = glm::length(l);
            const double att = 1.0 / (light.attenuation.s[0] + light.attenuation.s[1] * d + light.attenuation.s[2] * d * d);
            best = std::max(best, att * std::max(0.0, l.y / d));
        }
    return best;
}

// An eye-space floor seen from above at 37 degrees: the plane through (0, -2, -20) with
// normal (0, 0.6, 0.8), 24 scale across the columns and 38 scale up the rows; a vertical band
// of random normals (a silhouette's wide cone) and a twentieth of the pixels background.
// Materials 0 (q = 32) and 1 (q = 0).
const glm::vec3 kFloorNormal(0.0f, 0.6f, 0.8f), kFloorAcross(1.0f, 0.0f, 0.0f), kFloorUp(0.0f, 0.8f, -0.6f);
glm::vec3 floor_point(float scale, float across, float up) {  // across, up in [-1, 1]
    return glm::vec3(0.0f, -2.0f, -20.0f * scale) + scale * (12.0f * across * kFloorAcross + 19.0f * up * kFloorUp);
}

GBuffer floor_gbuffer(int width, int height, Rng& rng, float scale = 1.0f) {
    GBuffer g(width, height);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::uniform_int_distribution<int> twenty(0, 19);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::size_t i = std::size_t(y) * width + x;
            if (twenty(rng) == 0) continue;
            const glm::vec3 p = floor_point(scale, 2.0f * (x + 0.5f) / width - 1.0f, 1.0f - 2.0f * (y + 0.5f) / height);
            glm::vec3 n = kFloorNormal;
            if (x >= width / 2 && x < width / 2 + 6) n = glm::vec3(unit(rng), unit(rng), unit(rng)) + glm::vec3(0, 0, 0.01f);
            g.set(i, p, n, std::uint32_t((x / 7 + y / 5) % 2));
        }
    return g;
}

// Small pools of light over the floor: lights 0.2 to 0.6 above it, quadratic attenuation 20,
// every third a spot pointing down at it, tilted up to 15 degrees, cutoffs 20 to 60 degrees.
ShadingInputs pools_inputs(int light_count, Rng& rng, bool local_viewer = false, float scale = 1.0f) {
    ShadingInputs inputs;
    Material shiny, dull;
    shiny.diffuse = {0.7f, 0.6f, 0.5f};
    shiny.specular = {0.5f, 0.5f, 0.5f};
    shiny.shininess = 32.0f;
    dull.diffuse = {0.3f, 0.6f, 0.8f};
    dull.ambient = {0.3f, 0.3f, 0.3f};
    inputs.materials = {shiny, dull};
    inputs.light_model.local_viewer = local_viewer;
    inputs.near = 1.0f;
    inputs.far = 60.0f * scale;
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int k = 0; k < light_count; ++k) {
        Light l;
        const glm::vec3 p = floor_point(scale, 2.0f * u(rng) - 1.0f, 2.0f * u(rng) - 1.0f) +
                            (0.2f + 0.4f * u(rng)) * kFloorNormal;
        l.position = glm::vec4(p, 1.0f);
        l.diffuse = glm::vec3(0.2f + 0.8f * u(rng), 0.2f + 0.8f * u(rng), 0.2f + 0.8f * u(rng));
        l.specular = l.diffuse;
        l.ambient = glm::vec3(0.02f * u(rng));
        l.constant_attenuation = 1.0f;
        l.quadratic_attenuation = 20.0f;
        if (k % 3 == 2) {
            l.spot_direction = glm::normalize(-kFloorNormal + glm::vec3(0.5f * (u(rng) - 0.5f), 0.0f, 0.5f * (u(rng) - 0.5f)));
            l.spot_cutoff = 20.0f + 40.0f * u(rng);
            l.spot_exponent = float(int(8.0f * u(rng)));
        }
        inputs.lights.push_back(l);
    }
    return inputs;
}

ClShaderOptions culled(double budget, LightCulling mode = LightCulling::always) {
    ClShaderOptions o;
    o.error_budget = budget;
    o.culling = mode;
    return o;
}

ClShaderOptions dense() {
    ClShaderOptions o;
    o.culling = LightCulling::off;
    return o;
}

const ShadeRequest kEverything{true, true, true};

// A 16x16 patch of floor, 0.2 a side, 5 in front of the eye and 1 below it.
GBuffer floor_patch() {
    GBuffer g(16, 16);
    for (int i = 0; i < 256; ++i)
        g.set(std::size_t(i), {-0.1f + 0.2f * float(i % 16) / 15.0f, -1.0f, -5.1f + 0.2f * float(i / 16) / 15.0f},
              {0, 1, 0}, 0);
    return g;
}

// floor_patch() under `lights` on a white matte material: the reference, and the culled
// kernel at half an 8-bit step, which must have culled.
struct PatchShading {
    ShadedImage reference, image;
    CullingReport culling;
};
PatchShading shade_floor_patch(const std::vector<Light>& lights) {
    ShadingInputs inputs = white_diffuse_inputs();
    inputs.lights = lights;
    const GBuffer g = floor_patch();
    PatchShading out;
    ClShader shader(test_runtime(), culled(kHalfStep));
    ReferenceShader().shade(g, inputs, kEverything, out.reference);
    shader.shade(g, inputs, kEverything, out.image);
    out.culling = shader.last_culling();
    REQUIRE(out.culling.culled);
    return out;
}

// A weak white point light with no highlight, falling off as 1/(1 + d^2).
Light weak_light(glm::vec3 position) {
    Light l;
    l.position = glm::vec4(position, 1.0f);
    l.quadratic_attenuation = 1.0f;
    l.diffuse = glm::vec3(0.13f);
    l.specular = glm::vec3(0.0f);
    return l;
}

bool bit_identical(const ShadedImage& a, const ShadedImage& b) {
    return a.red == b.red && a.green == b.green && a.blue == b.blue && a.unclamped_red == b.unclamped_red &&
           a.unclamped_green == b.unclamped_green && a.unclamped_blue == b.unclamped_blue && a.rgba8 == b.rgba8;
}

// The largest difference of the clamped colour planes, with NaN counted as infinite.
double largest_color_difference(const ShadedImage& a, const ShadedImage& b) {
    double worst = 0.0;
    for (auto plane : {&ShadedImage::red, &ShadedImage::green, &ShadedImage::blue})
        for (std::size_t i = 0; i < (a.*plane).size(); ++i) {
            const double d = std::fabs(double((a.*plane)[i]) - double((b.*plane)[i]));
            worst = std::isnan(d) ? INFINITY : std::max(worst, d);
        }
    return worst;
}

}  // namespace

TEST_CASE("light_bound: a light straight above a point of a flat tile, by hand", "[culling]") {
    // The tile is the single point (0, 0, -5), normal +y; the light 2 above it with kc = 1,
    // kq = 1: att = 1/5, N.L = 1, kd = 1, white light: 0.2 per channel.
    const TileBounds t = floor_tile(0, 0, 0, -5, -5);
    const glm::dvec3 b = light_bound(packed_point({0, 2, -5}, 1, 0, 1), LightLoop::point, t, CullingModel{});
    CHECK(b.r == Approx(0.2).epsilon(1e-4));
    CHECK(b.r >= 0.2);
    // Linear attenuation 0.5: 1/(1 + 1 + 4) = 1/6.
    CHECK(light_bound(packed_point({0, 2, -5}, 1, 0.5, 1), LightLoop::point, t, CullingModel{}).g ==
          Approx(1.0 / 6.0).epsilon(1e-4));
}

TEST_CASE("light_bound is exactly 0 outside a spot cone and behind every surface", "[culling]") {
    const TileBounds t = floor_tile(-1, 1, 0, -6, -4);
    PhongclLight spot = packed_point({0, 2, -5}, 1, 0, 0);
    spot.spot = f4(0, 1, 0, std::cos(30.0 * M_PI / 180.0));  // pointing up, away from the floor
    CHECK(light_bound(spot, LightLoop::spot, t, CullingModel{}) == glm::dvec3(0.0));
    spot.spot = f4(0, -1, 0, std::cos(30.0 * M_PI / 180.0));  // pointing down at it
    CHECK(light_bound(spot, LightLoop::spot, t, CullingModel{}).r > 0.0);
    // A point just past the cone's edge: the floor's nearest point is 45 degrees off the axis.
    PhongclLight narrow = packed_point({3, 1, -5}, 1, 0, 0);
    narrow.spot = f4(0, -1, 0, std::cos(44.0 * M_PI / 180.0));
    CHECK(light_bound(narrow, LightLoop::spot, t, CullingModel{}) == glm::dvec3(0.0));
    narrow.spot = f4(0, -1, 0, std::cos(46.0 * M_PI / 180.0));
    CHECK(light_bound(narrow, LightLoop::spot, t, CullingModel{}).r > 0.0);

    // Below the floor: no diffuse, no highlight; its ambient still counts where the kernel sums it.
    PhongclLight below = packed_point({0, -2, -5}, 1, 0, 1);
    CHECK(light_bound(below, LightLoop::point, t, CullingModel{}) == glm::dvec3(0.0));
    below.ambient = f4(0.5, 0.5, 0.5);
    TileBounds with_ambient = t;
    with_ambient.ambient_max = glm::dvec3(0.4);
    CHECK(light_bound(below, LightLoop::point, with_ambient, CullingModel{}).r == Approx(0.5 * 0.4 / 5.0).epsilon(1e-4));
    CullingModel folded;
    folded.point_ambient_in_loop = false;  // the host folded it: dropping the light keeps it
    CHECK(light_bound(below, LightLoop::point, with_ambient, folded) == glm::dvec3(0.0));
}

TEST_CASE("light_bound over a floor falls off as 1/d^3 and stays within 15% of the true largest value", "[culling]") {
    // Doubling the distance quarters the attenuation and halves N.L: an eighth. The bound
    // adds the tile's angular spread seen from the light (r/d) to N.L (h/d), so it exceeds
    // the truth by about r/h, 10% here.
    const TileBounds t = floor_tile(-0.1, 0.1, 0, -5.1, -4.9);
    double previous = 0.0;
    for (double x : {4.0, 8.0, 16.0, 32.0}) {
        const PhongclLight light = packed_point({x, 1.0, -5}, 1, 0, 1);
        const double bound = light_bound(light, LightLoop::point, t, CullingModel{}).r;
        const double truth = largest_diffuse_on_floor(light, t);
        INFO("light " << x << " away");
        CHECK(bound >= truth);
        CHECK(bound <= 1.15 * truth);
        if (previous > 0.0) CHECK(previous / bound == Approx(8.0).epsilon(0.1));
        previous = bound;
    }
}

TEST_CASE("light_bound holds at every sampled point for random lights and tiles", "[culling]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    Rng rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int lower_positive = 0;
    for (int trial = 0; trial < 400; ++trial) {
        // A tile: a patch of a tilted plane, normals spread around its own by up to 0.3 per
        // component, or (one trial in four) all the plane's own: a flat tile, where the light's
        // lower bound is above 0 more often.
        const glm::dvec3 center(3 * u(rng), 3 * u(rng), -5 + 2 * u(rng));
        const glm::dvec3 normal = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)) + glm::dvec3(0, 0, 0.1));
        std::vector<glm::dvec3> points, normals;
        TileBounds t;
        for (int k = 0; k < 40; ++k) {
            points.push_back(center + 0.2 * glm::dvec3(u(rng), u(rng), u(rng)));
            const double spread = trial % 4 == 3 ? 0.0 : 0.3;
            points.back() = trial % 4 == 3 ? points.back() - glm::dot(points.back() - center, normal) * normal
                                           : points.back();
            normals.push_back(glm::normalize(normal + spread * glm::dvec3(u(rng), u(rng), u(rng))));
            TileBounds one;
            one.lit = true;
            one.position_min = one.position_max = points.back();
            one.normal_min = one.normal_max = normals.back();
            one.plane_offset_min = one.plane_offset_max = glm::dot(normals.back(), points.back());
            const glm::dvec3 v = trial % 2 == 1 ? glm::normalize(-points.back()) : glm::dvec3(0, 0, 1);
            const glm::dvec3 mirror = 2.0 * glm::dot(normals.back(), v) * normals.back() - v;
            one.mirror_min = one.mirror_max = mirror;
            one.mirror_offset_min = glm::dot(mirror, points.back());
            one.diffuse_max = one.specular_max = one.diffuse_min = glm::dvec3(1.0);
            one.shininess_min = 8.0;
            t.merge(one);
        }
        PhongclLight light = packed_point(center + 2.0 * glm::dvec3(u(rng), u(rng), u(rng)), 1, 0.3, 0.5);
        light.specular = f4(1, 1, 1);
        const bool local = trial % 2 == 1;
        CullingModel model;
        model.local_viewer = local;
        const glm::dvec3 p(light.position.s[0], light.position.s[1], light.position.s[2]);
        const double bound = light_bound(light, LightLoop::point, t, model).r;
        const double lower = light_lower_bound(light, LightLoop::point, prepare_tile(t)).r;
        lower_positive += lower > 0.0;
        for (std::size_t k = 0; k < points.size(); ++k) {
            const glm::dvec3 l = glm::normalize(p - points[k]);
            const double d = glm::length(p - points[k]);
            const double att = 1.0 / (1.0 + 0.3 * d + 0.5 * d * d);
            const glm::dvec3 v = local ? glm::normalize(-points[k]) : glm::dvec3(0, 0, 1);
            const double n_dot_l = glm::dot(normals[k], l);
            const glm::dvec3 r = 2.0 * n_dot_l * normals[k] - l;
            const double highlight = n_dot_l > 0.0 ? std::pow(std::max(glm::dot(r, v), 0.0), 8.0) : 0.0;
            const double contribution = att * (std::max(n_dot_l, 0.0) + highlight);
            INFO("trial " << trial << " point " << k << ", lower bound " << lower);
            REQUIRE(contribution <= bound);
            REQUIRE(lower <= contribution);
        }
    }
    // The lower bound is tested where it says something: on most flat tiles with the light
    // above the plane (35 to 45 of the 400 trials).
    CHECK(lower_positive > 10);
}

TEST_CASE("cull_lights drops the smallest bounds while their sum fits the budget, and no more", "[culling]") {
    // One tile of floor; lights straight above it at rising heights: each bound is known.
    // 40 lights an octave or more apart; then 3,000 within one octave, where the selection
    // splits the power of two the budget runs out in by the bounds' leading bits; then 2,000
    // so far that all of them fit any budget here but 0, and 3 among them so near that none
    // fits: every power of two goes whole and the few kept are found among many.
    const TileGrid grid = make_tile_grid(16, 16);
    const std::vector<TileBounds> tiles = {floor_tile(0, 0, 0, -5, -5)};
    for (int count : {40, 3000, 2000}) {
        const bool far_and_near = count == 2000;
        std::vector<PhongclLight> lights;
        for (int k = 0; k < count; ++k) {
            // Within the octave the bounds rise with the index, so the lights that go come first.
            double height = count == 40 ? 1.0 + k : 20.0 + 0.002 * (count - 1 - k);
            if (far_and_near) height = k == 5 ? 0.5 : k == 1000 ? 1.0 : k == 1999 ? 2.0 : 3000.0 + k;
            lights.push_back(packed_point({0, height, -5}, 1, 0, 1));
        }
        const LightArray array{&lights, 0, cl_uint(count), 0};
        std::vector<double> bounds;
        for (const PhongclLight& l : lights) bounds.push_back(light_bound(l, LightLoop::point, tiles[0], CullingModel{}).r);

        for (double budget : {0.0, 0.001, kHalfStep, 0.01, 0.05}) {
            INFO(count << " lights, budget " << budget);
            const TileLightLists lists = cull_lights(array, tiles, grid, CullingModel{}, budget, nullptr);
            const cl_uint4 range = lists.ranges[0];
            CHECK(range.s[1] == 0);
            CHECK(range.s[3] == 0);
            std::vector<bool> kept(lights.size(), false);
            for (cl_uint k = 0; k < range.s[2]; ++k) kept[lists.indices[range.s[0] + k]] = true;
            double dropped = 0.0, smallest_kept = INFINITY, largest_dropped = 0.0;
            for (std::size_t k = 0; k < lights.size(); ++k) {
                if (kept[k]) smallest_kept = std::min(smallest_kept, bounds[k]);
                else {
                    dropped += bounds[k];
                    largest_dropped = std::max(largest_dropped, bounds[k]);
                }
            }
            CHECK(dropped <= budget);                  // never more than the budget...
            CHECK(dropped + smallest_kept > budget);   // ...and nothing more fits
            CHECK(largest_dropped <= smallest_kept);   // the smallest go first
            if (count == 3000 && budget >= 0.01) CHECK(range.s[2] < cl_uint(count) - 4);  // some go
            if (far_and_near) CHECK(range.s[2] == (budget > 0.0 ? 3u : cl_uint(count)));
            CHECK(lists.largest_dropped_bound == Approx(dropped).margin(1e-12));
            // Kept in ascending order, as the dense kernel sums them.
            for (cl_uint k = 1; k < range.s[2]; ++k) CHECK(lists.indices[range.s[0] + k - 1] < lists.indices[range.s[0] + k]);
        }
    }
}

TEST_CASE("whole blocks of lights go only while every light narrower than them fits the budget", "[culling]") {
    // The coarse pass drops a block of 16 lights whole, from its summary, when every light of
    // the tile whose width is under a threshold fits the room left (light_culling.cpp,
    // drop_whole_blocks). Clusters of 16 lights at one point, on a circle around one tile of
    // floor, so each cluster is one block of the pass's space order and every light has the
    // same geometry: its width is its diffuse colour times one factor.
    //  - "hidden": 100 clusters of one bright light (always kept) and 15 of width a, and 28
    //    clusters of 16 of width 2a. Counted without the narrow lights inside the bright
    //    blocks, the wider blocks would seem to fit and go whole first.
    //  - "one rung": 16 clusters of nearly nothing and 48 of width 3.5 r, r = the coarse
    //    room over the light count: the first rung (r) lets the first go whole, the next (4r)
    //    would let the second go too, which the budget cannot hold.
    const TileGrid grid = make_tile_grid(16, 16);
    const std::vector<TileBounds> tiles = {floor_tile(0, 0, 0, -5, -5)};
    const CullingModel model;
    auto at = [](int cluster, int clusters) {
        const double angle = 2.0 * 3.14159265358979 * cluster / clusters;
        return glm::dvec3(3.0 * std::cos(angle), 1.0, -5.0 + 3.0 * std::sin(angle));
    };
    const double unit = light_bound(packed_point(at(0, 1), 1, 0, 1), LightLoop::point, tiles[0], model).r;
    struct Case {
        const char* name;
        std::vector<std::vector<double>> clusters;  // each cluster's widths, 16 each
        double budget;
    };
    std::vector<Case> cases;
    {
        const double a = 1e-6, room = 1000 * a;  // the coarse pass's room: half the budget
        Case hidden{"hidden", {}, 2.0 * room};
        for (int c = 0; c < 100; ++c) {
            std::vector<double> widths(16, a);
            widths[0] = 10.0 * hidden.budget;
            hidden.clusters.push_back(widths);
        }
        for (int c = 0; c < 28; ++c) hidden.clusters.push_back(std::vector<double>(16, 2 * a));
        cases.push_back(hidden);
        const double r = 1e-6, room_2 = 1024 * r;
        Case one_rung{"one rung", {}, 2.0 * room_2};
        for (int c = 0; c < 16; ++c) one_rung.clusters.push_back(std::vector<double>(16, 1e-6 * r));
        for (int c = 0; c < 48; ++c) one_rung.clusters.push_back(std::vector<double>(16, 3.5 * r));
        cases.push_back(one_rung);
    }
    for (const Case& test : cases) {
        INFO(test.name);
        std::vector<PhongclLight> lights;
        for (std::size_t c = 0; c < test.clusters.size(); ++c)
            for (double width : test.clusters[c]) {
                PhongclLight l = packed_point(at(int(c), int(test.clusters.size())), 1, 0, 1);
                const double colour = width / unit;
                l.diffuse = f4(colour, colour, colour);
                lights.push_back(l);
            }
        const LightArray array{&lights, 0, cl_uint(lights.size()), 0};
        std::vector<double> bounds;
        for (const PhongclLight& l : lights) bounds.push_back(light_bound(l, LightLoop::point, tiles[0], model).r);
        const TileLightLists lists = cull_lights(array, tiles, grid, model, test.budget, nullptr);
        const cl_uint4 range = lists.ranges[0];
        std::vector<bool> kept(lights.size(), false);
        for (cl_uint k = 0; k < range.s[2]; ++k) kept[lists.indices[range.s[0] + k]] = true;
        double dropped = 0.0, smallest_kept = INFINITY, largest_dropped = 0.0;
        std::size_t dropped_count = 0;
        for (std::size_t k = 0; k < lights.size(); ++k) {
            if (kept[k]) {
                smallest_kept = std::min(smallest_kept, bounds[k]);
            } else {
                dropped += bounds[k];
                largest_dropped = std::max(largest_dropped, bounds[k]);
                ++dropped_count;
            }
        }
        CHECK(dropped <= test.budget);
        CHECK(dropped + smallest_kept > test.budget);
        CHECK(largest_dropped <= smallest_kept);
        CHECK(dropped_count > 100);  // the budget drops many, and keeps many
        CHECK(dropped_count < lights.size() - 100);
        for (cl_uint k = 1; k < range.s[2]; ++k) CHECK(lists.indices[range.s[0] + k - 1] < lists.indices[range.s[0] + k]);
    }
}

TEST_CASE("cull_lights reusing a call's arrays gives what a fresh call gives", "[culling]") {
    // A shader keeps the lists and the large arrays between frames (CullingScratch). Three
    // calls on one scratch and one output: all 15 tiles lit under 300 lights, then every third
    // tile unlit under 200 (what the first call's lists held for those must not show), then
    // the first again at a budget of 0.
    const TileGrid grid = make_tile_grid(160, 96);  // 5 x 3 tiles of 32 pixels
    Rng rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto tiles_with = [&](int unlit_every) {
        std::vector<TileBounds> tiles;
        for (int k = 0; k < 15; ++k) {
            const double x = (k % 5) * 0.4 - 1.0, z = -4.0 - (k / 5) * 0.4;
            tiles.push_back(unlit_every > 0 && k % unlit_every == 0 ? TileBounds{} : floor_tile(x, x + 0.4, 0, z - 0.4, z));
        }
        return tiles;
    };
    auto lights_of = [&](int count) {
        std::vector<PhongclLight> lights;
        for (int k = 0; k < count; ++k)
            lights.push_back(packed_point({12.0 * u(rng) - 6.0, 0.05 + 0.3 * u(rng), -12.0 + 10.0 * u(rng)}, 1, 0, 2000));
        return lights;
    };
    const std::vector<PhongclLight> many = lights_of(300), fewer = lights_of(200);
    struct Call {
        std::vector<TileBounds> tiles;
        const std::vector<PhongclLight>* lights;
        double budget;
    };
    const std::vector<Call> calls = {{tiles_with(0), &many, kHalfStep}, {tiles_with(3), &fewer, kHalfStep},
                                     {tiles_with(0), &many, 0.0}};
    CullingScratch scratch;
    TileLightLists reused;
    for (std::size_t c = 0; c < calls.size(); ++c) {
        INFO("call " << c);
        const LightArray array{calls[c].lights, 0, cl_uint(calls[c].lights->size()), 0};
        cull_lights(array, calls[c].tiles, grid, CullingModel{}, calls[c].budget, nullptr, 1.0, nullptr, {}, scratch,
                    reused);
        const TileLightLists fresh = cull_lights(array, calls[c].tiles, grid, CullingModel{}, calls[c].budget, nullptr);
        CHECK(reused.indices == fresh.indices);
        REQUIRE(reused.ranges.size() == fresh.ranges.size());
        REQUIRE(reused.dropped.size() == fresh.dropped.size());
        REQUIRE(reused.dropped_midpoint.size() == fresh.dropped_midpoint.size());
        std::size_t differing = 0;
        for (std::size_t t = 0; t < fresh.ranges.size(); ++t)
            for (int k = 0; k < 4; ++k) {
                differing += reused.ranges[t].s[k] != fresh.ranges[t].s[k];
                differing += reused.dropped[t].s[k] != fresh.dropped[t].s[k];
                differing += reused.dropped_midpoint[t].s[k] != fresh.dropped_midpoint[t].s[k];
            }
        CHECK(differing == 0);
        CHECK(reused.lit_tiles == fresh.lit_tiles);
        CHECK(reused.mean_kept == fresh.mean_kept);
        CHECK(reused.largest_dropped_bound == fresh.largest_dropped_bound);
        CHECK(reused.gave_up == fresh.gave_up);
        CHECK(fresh.mean_kept > 0.0);
        if (calls[c].budget > 0.0) CHECK(fresh.mean_kept < 0.5 * double(calls[c].lights->size()));  // pools
        if (c == 1) CHECK(fresh.lit_tiles == 10);
    }
}

namespace {

// The culled kernel at E = 0 against the dense one, with and without a local viewer, for a
// variant: only spot cones cut, and the kept lights are summed in the dense order.
void check_budget_zero_is_dense(KernelVariant variant, Rng& rng) {
    for (bool local_viewer : {false, true}) {
        INFO(kernel_variant_name(variant) << (local_viewer ? ", local viewer" : ""));
        const GBuffer g = floor_gbuffer(97, 61, rng);  // 97: work-items straddle rows
        const ShadingInputs inputs = pools_inputs(300, rng, local_viewer);
        ClShaderOptions options = culled(0.0);
        options.variant = variant;
        ClShaderOptions plain = dense();
        plain.variant = variant;
        ClShader culled_shader(test_runtime(), options), dense_shader(test_runtime(), plain);
        ShadedImage a, b;
        culled_shader.shade(g, inputs, kEverything, a);
        dense_shader.shade(g, inputs, kEverything, b);
        REQUIRE(culled_shader.last_culling().culled);
        CHECK(culled_shader.last_culling().mean_kept_fraction < 1.0);  // the spot cones cut
        CHECK(bit_identical(a, b));
    }
}

}  // namespace

TEST_CASE("with a budget of 0 the culled kernel gives the dense image bit for bit", "[culling][opencl]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    Rng rng(seed);
    check_budget_zero_is_dense(KernelVariant::exact, rng);
    // Random G-buffers: every normal direction, silhouettes everywhere, mixed light kinds.
    RandomSceneSpec spec;
    spec.light_count = 40;
    const GBuffer g = random_gbuffer(64, 48, rng, std::uint32_t(spec.shininess.size()));
    const ShadingInputs inputs = random_inputs(spec, rng);
    ClShader culled_shader(test_runtime(), culled(0.0)), dense_shader(test_runtime(), dense());
    ShadedImage a, b;
    culled_shader.shade(g, inputs, kEverything, a);
    dense_shader.shade(g, inputs, kEverything, b);
    REQUIRE(culled_shader.last_culling().culled);
    CHECK(bit_identical(a, b));
}

// The other variants build a dozen more programs: among the slow sweeps, which CI runs too.
TEST_CASE("with a budget of 0 the culled kernel gives the dense image bit for bit in the other variants",
          "[culling][opencl][slow]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    Rng rng(seed);
    for (KernelVariant variant : {KernelVariant::fast_math, KernelVariant::power_exp2_log2, KernelVariant::half_gbuffer})
        check_budget_zero_is_dense(variant, rng);
}

TEST_CASE("the culled kernel is within the budget of the double reference on pools of light", "[culling][opencl]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    Rng rng(seed);
    for (double budget : {kHalfStep, 1.0 / 255.0, 4.0 / 255.0})
        for (bool local_viewer : {false, true}) {
            INFO("budget " << budget << (local_viewer ? ", local viewer" : ""));
            const GBuffer g = floor_gbuffer(96, 64, rng);
            const ShadingInputs inputs = pools_inputs(100, rng, local_viewer);
            ClShader shader(test_runtime(), culled(budget));
            const ImageDifference diff = against_reference(shader, g, inputs, kTolerance);
            REQUIRE(shader.last_culling().culled);
            CHECK(shader.last_culling().largest_dropped_bound <= budget);
            CHECK(shader.last_culling().mean_kept_fraction < 0.6);  // pools: most lights are far from most tiles
            CHECK(diff.non_finite == 0);
            CHECK(diff.max_color <= budget + kTolerance);
        }
}

TEST_CASE("thousands of weak lights over one tile, each far under any per-light threshold, use the budget and no more",
          "[culling][opencl]") {
    // A 16x16 patch of floor and 3000 lights 30 to 40 above it, each adding about 1.1e-4:
    // together 0.33, so a per-light cut at Mesa's 1e-3 would lose every one of them. The lights
    // are far, so each one's range [lower, upper] over the tile is narrow: the tile drops them
    // all and the midpoint of their summed ranges stands in for the 0.33 they add. An upper
    // bound half as large, a lower bound twice as large, or the midpoint left out would each
    // miss by far more than the budget.
    Rng rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<Light> lights;
    for (int k = 0; k < 3000; ++k) {
        const float h = 30.0f + 10.0f * u(rng), a = 6.2831853f * u(rng);
        lights.push_back(weak_light({3.0f * std::cos(a), -1.0f + h, -5.0f + 3.0f * std::sin(a)}));
    }
    const PatchShading shaded = shade_floor_patch(lights);
    const double error = largest_color_difference(shaded.reference, shaded.image);
    INFO("error " << error << ", lights kept " << shaded.culling.mean_kept);
    CHECK(error <= kHalfStep + kTolerance10000Lights);
    CHECK(shaded.culling.mean_kept < 300.0);
    CHECK(shaded.culling.largest_dropped_bound <= kHalfStep);
    double least = 1.0;  // what the dropped lights add, at the least lit pixel
    for (float r : shaded.reference.red) least = std::min(least, double(r));
    CHECK(least > 100.0 * kHalfStep);
}

TEST_CASE("a tile adds the middle of its dropped lights' range, which pixels at both of its ends hold to the budget",
          "[culling][opencl]") {
    // 6000 lights high above and beyond one corner of a 16x16 patch of floor: at that corner
    // each adds nearly its upper bound over the tile, at the opposite one nearly its lower
    // bound, and their ranges' widths add up to more than the budget allows, so the tile keeps
    // some. Adding the range's middle leaves at most half its width at either corner; adding
    // either end of it would miss by the whole width, near twice the budget, at one of them.
    Rng rng(11);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<Light> lights;
    for (int k = 0; k < 6000; ++k)
        lights.push_back(weak_light({-0.1f - 3.0f - 2.0f * u(rng), 29.0f + 2.0f * u(rng), -5.1f - 3.0f - 2.0f * u(rng)}));
    const PatchShading shaded = shade_floor_patch(lights);
    const ShadedImage &reference = shaded.reference, &image = shaded.image;
    INFO("lights kept " << shaded.culling.mean_kept << ", half the dropped range " << shaded.culling.largest_dropped_bound);
    CHECK(shaded.culling.mean_kept > 0.0);  // the budget ran out
    CHECK(shaded.culling.mean_kept < 5900.0);
    CHECK(shaded.culling.largest_dropped_bound > 0.9 * kHalfStep);
    const std::size_t near_corner = 0, far_corner = 255;
    for (std::size_t i : {near_corner, far_corner}) {
        INFO("pixel " << i << ": reference " << reference.red[i] << ", culled " << image.red[i]);
        CHECK(std::fabs(double(reference.red[i]) - double(image.red[i])) <= kHalfStep + kTolerance10000Lights);
    }
    // Either end of the range: the near corner sees the upper end, the far one the lower end.
    CHECK(double(reference.red[near_corner]) - double(image.red[near_corner]) > 0.3 * kHalfStep);
    CHECK(double(image.red[far_corner]) - double(reference.red[far_corner]) > 0.3 * kHalfStep);
}

TEST_CASE("lights exactly on a tile's box, and a tile half background, stay within the budget", "[culling][opencl]") {
    Rng rng(11);
    GBuffer g = floor_gbuffer(64, 32, rng);
    for (std::size_t i = 0; i < g.pixel_count(); i += 3) g.material[i] = PHONGCL_BACKGROUND;
    ShadingInputs inputs = pools_inputs(60, rng);
    // Every fourth light sits on a lit pixel's position, where d = 0 and att = 1/kc.
    for (std::size_t k = 0; k < inputs.lights.size(); k += 4) {
        const std::size_t i = 1 + 3 * (k * 37 % (g.pixel_count() / 3 - 1));
        inputs.lights[k].position = {g.pos_x[i], g.pos_y[i], g.pos_z[i], 1.0f};
    }
    for (double budget : {0.0, kHalfStep}) {
        ClShader shader(test_runtime(), culled(budget));
        const ImageDifference diff = against_reference(shader, g, inputs, kTolerance);
        REQUIRE(shader.last_culling().culled);
        CHECK(diff.non_finite == 0);
        CHECK(diff.max_color <= budget + kTolerance);
    }
}

TEST_CASE("65,536 lights: culled within the budget of the dense kernel, keeping a few percent", "[culling][opencl][slow]") {
    // 5.0% measured when this was written: 1/128 of the lights stand over a tile, and the
    // ambient of far lights (1/d^2, no N.L to tame it) keeps a margin around it.
    // A floor 32 times as wide and deep, 128 tiles: each holds about 1/128 of the lights above
    // it. (On the small floor the 65,536 far lights add up: their 1/d^3 tails sum to 0.1/R
    // beyond a radius R there, so half a step of budget keeps nearly all.)
    Rng rng(13);
    const GBuffer g = floor_gbuffer(256, 128, rng, 32.0f);
    const ShadingInputs inputs = pools_inputs(65536, rng, false, 32.0f);
    ClShaderOptions options = culled(kHalfStep);
    options.tile_size = 16;  // 128 tiles of 16 pixels, as the share above was counted
    ClShader culled_shader(test_runtime(), options), dense_shader(test_runtime(), dense());
    ShadedImage a, b;
    culled_shader.shade(g, inputs, kEverything, a);
    dense_shader.shade(g, inputs, kEverything, b);
    REQUIRE(culled_shader.last_culling().culled);
    INFO("kept " << culled_shader.last_culling().mean_kept << " lights a tile");
    CHECK(culled_shader.last_culling().mean_kept_fraction < 0.07);
    CHECK(largest_color_difference(a, b) <= kHalfStep + kTolerance10000Lights);
}

TEST_CASE("automatic culling stays dense where it cannot pay, and culls where it does", "[culling][opencl]") {
    Rng rng(17);
    const GBuffer g = floor_gbuffer(64, 32, rng);
    // Directional lights only: nothing to bound, not even tried.
    ShadingInputs suns = pools_inputs(0, rng);
    for (int k = 0; k < 64; ++k) {
        Light l;
        l.position = {0.1f * float(k % 8), 1.0f, 0.1f * float(k / 8), 0.0f};
        suns.lights.push_back(l);
    }
    ClShader automatic(test_runtime(), culled(kHalfStep, LightCulling::automatic));
    ShadedImage image;
    automatic.shade(g, suns, kEverything, image);
    CHECK_FALSE(automatic.last_culling().tried);
    // Point lights that reach everywhere (weak attenuation): tried, and back to dense.
    ShadingInputs everywhere = pools_inputs(64, rng);
    for (Light& l : everywhere.lights) {
        l.quadratic_attenuation = 0.001f;
        l.spot_cutoff = 180.0f;
    }
    automatic.shade(g, everywhere, kEverything, image);
    CHECK(automatic.last_culling().tried);
    CHECK_FALSE(automatic.last_culling().culled);
    // Pools of light over a floor four times as wide, 128 tiles: culled.
    automatic.shade(floor_gbuffer(256, 128, rng, 4.0f), pools_inputs(256, rng, false, 4.0f), kEverything, image);
    CHECK(automatic.last_culling().culled);
    CHECK(automatic.last_culling().mean_kept_fraction < 0.5);
    // No budget and no spot lights: a point light goes only behind every surface, so not tried.
    ShadingInputs points = pools_inputs(64, rng);
    for (Light& l : points.lights) l.spot_cutoff = 180.0f;
    ClShader exact(test_runtime(), culled(0.0, LightCulling::automatic));
    exact.shade(g, points, kEverything, image);
    CHECK_FALSE(exact.last_culling().tried);
}

TEST_CASE("automatic culling's look ahead sends a frame to the dense kernel only where its tiles keep most lights",
          "[culling][opencl]") {
    Rng rng(23);
    ShadedImage image, dense_image;
    ClShader dense_shader(test_runtime(), dense());
    {
        // Weak lights reach every pixel: the look ahead gives up before any bound, and the
        // image is the dense kernel's, bit for bit; binning every tile agrees it could not pay.
        const GBuffer g = floor_gbuffer(64, 32, rng);
        ShadingInputs everywhere = pools_inputs(64, rng);
        for (Light& l : everywhere.lights) {
            l.quadratic_attenuation = 0.001f;
            l.spot_cutoff = 180.0f;
        }
        ClShader automatic(test_runtime(), culled(kHalfStep, LightCulling::automatic));
        automatic.shade(g, everywhere, kEverything, image);
        const CullingReport& report = automatic.last_culling();
        CHECK(report.tried);
        CHECK(report.looked_ahead_only);
        CHECK_FALSE(report.culled);
        CHECK(report.sampled_pixels >= 16);
        CHECK(report.least_kept_fraction > 0.5);
        dense_shader.shade(g, everywhere, kEverything, dense_image);
        CHECK(bit_identical(image, dense_image));
        ClShader always(test_runtime(), culled(kHalfStep));
        always.shade(g, everywhere, kEverything, image);
        CHECK(always.last_culling().mean_kept_fraction > 0.5);
    }
    {
        // Pools of light over a wide floor: the look ahead lets the binning run, and it culls.
        ClShader automatic(test_runtime(), culled(kHalfStep, LightCulling::automatic));
        automatic.shade(floor_gbuffer(256, 128, rng, 4.0f), pools_inputs(256, rng, false, 4.0f), kEverything, image);
        CHECK_FALSE(automatic.last_culling().looked_ahead_only);
        CHECK(automatic.last_culling().least_kept_fraction < 0.5);
        CHECK(automatic.last_culling().culled);
    }
    {
        // With no budget, narrow spot cones: most lights add exactly 0 at a pixel, the look
        // ahead lets it cull, and the culled image is the dense one bit for bit.
        const GBuffer g = floor_gbuffer(256, 128, rng, 4.0f);
        ShadingInputs spots = pools_inputs(120, rng, false, 4.0f);
        for (Light& l : spots.lights) {
            l.spot_direction = -kFloorNormal;
            l.spot_cutoff = 15.0f;
        }
        ClShader automatic(test_runtime(), culled(0.0, LightCulling::automatic));
        automatic.shade(g, spots, kEverything, image);
        CHECK_FALSE(automatic.last_culling().looked_ahead_only);
        CHECK(automatic.last_culling().culled);
        dense_shader.shade(g, spots, kEverything, dense_image);
        CHECK(bit_identical(image, dense_image));
    }
}

TEST_CASE("the look ahead's least kept share is below what binning keeps on a one-tile frame", "[culling][opencl]") {
    // One tile (a 16×16 frame) holds every sampled pixel, and each says how many lights the
    // tile keeps at least: the binning's count must not be below any of them, so not below
    // their mean.
    Rng rng(29);
    const GBuffer g = floor_gbuffer(16, 16, rng, 0.3f);
    const ShadingInputs inputs = pools_inputs(200, rng, false, 0.3f);
    ShadedImage image;
    int between = 0;
    for (double budget : {0.0, kHalfStep, 4.0 / 255.0, 0.05, 0.2}) {
        INFO("E = " << budget);
        ClShader automatic(test_runtime(), culled(budget, LightCulling::automatic));
        automatic.shade(g, inputs, kEverything, image);
        const double least = automatic.last_culling().least_kept_fraction;
        REQUIRE(automatic.last_culling().sampled_pixels > 0);
        ClShader always(test_runtime(), culled(budget));
        always.shade(g, inputs, kEverything, image);
        REQUIRE(always.last_culling().lit_tiles == 1);
        CHECK(always.last_culling().mean_kept >= least * 200.0);
        between += least > 0.05 && least < 0.95;
    }
    CHECK(between >= 2);  // the comparison is not all or nothing
}

namespace {

bool same_tile_bounds(const TileBounds& a, const TileBounds& b) {
    return a.lit == b.lit &&
           (!a.lit || (a.position_min == b.position_min && a.position_max == b.position_max &&
                       a.normal_min == b.normal_min && a.normal_max == b.normal_max &&
                       a.plane_offset_min == b.plane_offset_min && a.mirror_min == b.mirror_min &&
                       a.mirror_max == b.mirror_max && a.mirror_offset_min == b.mirror_offset_min &&
                       a.ambient_max == b.ambient_max && a.diffuse_max == b.diffuse_max &&
                       a.specular_max == b.specular_max && a.shininess_min == b.shininess_min));
}

// bound_tiles's records against bound_work_items's merged, and against the tiles' own pixels,
// for `variants`, both viewers and both tile sides, on a random G-buffer with
// `material_count` materials.
void check_tile_records(std::size_t material_count, std::initializer_list<KernelVariant> variants, Rng& rng) {
    RandomSceneSpec spec;
    spec.light_count = 40;
    spec.shininess.resize(material_count);
    for (std::size_t m = 5; m < material_count; ++m) spec.shininess[m] = float(m);
    INFO(material_count << " materials");
    // 96 × 72: six tiles across and a last row of tiles half as tall; 32-pixel tiles too.
    GBuffer g = random_gbuffer(96, 72, rng, std::uint32_t(material_count));
    for (int y = 16; y < 32; ++y)  // one tile with no surface at all
        for (int x = 32; x < 48; ++x) g.material[std::size_t(y) * 96 + x] = PHONGCL_BACKGROUND;
    for (bool local_viewer : {false, true})
        for (KernelVariant variant : variants)
            for (unsigned tile_size : {16u, 32u}) {
                INFO(kernel_variant_name(variant) << (local_viewer ? ", local viewer" : "") << ", tiles of "
                                                  << tile_size);
                ShadingInputs inputs = random_inputs(spec, rng);
                inputs.light_model.local_viewer = local_viewer;
                ClShaderOptions whole = culled(kHalfStep);
                whole.variant = variant;
                whole.tile_size = tile_size;
                ClShaderOptions items = whole;
                items.tile_records = TileRecords::work_items;
                ClShader whole_shader(test_runtime(), whole), items_shader(test_runtime(), items);
                ShadedImage a, b;
                whole_shader.shade(g, inputs, kEverything, a);
                items_shader.shade(g, inputs, kEverything, b);
                const std::vector<TileBounds>& from_tiles = whole_shader.last_tile_bounds();
                const std::vector<TileBounds>& from_items = items_shader.last_tile_bounds();
                const std::size_t tiles = std::size_t((96 + tile_size - 1) / tile_size) * ((72 + tile_size - 1) / tile_size);
                REQUIRE(from_tiles.size() == tiles);
                REQUIRE(from_items.size() == tiles);
                std::size_t lit = 0, differing = 0;
                for (std::size_t t = 0; t < tiles; ++t) {
                    lit += from_tiles[t].lit;
                    differing += !same_tile_bounds(from_tiles[t], from_items[t]);
                }
                CHECK(differing == 0);
                CHECK(lit == (tile_size == 16 ? tiles - 1 : tiles));  // only the emptied tile is unlit
                CHECK(bit_identical(a, b));
                // The coefficients are those of the materials the tile's lit pixels use (every
                // surface pixel of random_gbuffer is lit): maxima, minima, least shininess.
                const unsigned tiles_x = (96 + tile_size - 1) / tile_size;
                std::size_t wrong_coefficients = 0, wrong_boxes = 0;
                for (std::size_t t = 0; t < tiles; ++t) {
                    if (!from_tiles[t].lit) continue;
                    glm::dvec3 ka(0.0), kd(0.0), ks(0.0), kd_min(INFINITY), p_min(INFINITY), p_max(-INFINITY);
                    double q_min = INFINITY;
                    const int x0 = int(t % tiles_x * tile_size), y0 = int(t / tiles_x * tile_size);
                    for (int y = y0; y < std::min(72, y0 + int(tile_size)); ++y)
                        for (int x = x0; x < std::min(96, x0 + int(tile_size)); ++x) {
                            const std::uint32_t m = g.material[std::size_t(y) * 96 + std::size_t(x)];
                            if (m == PHONGCL_BACKGROUND) continue;
                            const std::size_t i = std::size_t(y) * 96 + std::size_t(x);
                            const glm::dvec3 p(g.pos_x[i], g.pos_y[i], g.pos_z[i]);
                            p_min = glm::min(p_min, p);
                            p_max = glm::max(p_max, p);
                            const Material& material = inputs.materials[m];
                            ka = glm::max(ka, glm::dvec3(material.ambient));
                            kd = glm::max(kd, glm::dvec3(material.diffuse));
                            kd_min = glm::min(kd_min, glm::dvec3(material.diffuse));
                            ks = glm::max(ks, glm::dvec3(material.specular));
                            if (material.specular != glm::vec3(0.0f)) q_min = std::min(q_min, double(material.shininess));
                        }
                    const TileBounds& bounds = from_tiles[t];
                    wrong_coefficients += bounds.ambient_max != ka || bounds.diffuse_max != kd ||
                                          bounds.diffuse_min != kd_min || bounds.specular_max != ks ||
                                          bounds.shininess_min != q_min;
                    // The box of the positions, as read (the half planes round them).
                    if (variant != KernelVariant::half_gbuffer)
                        wrong_boxes += bounds.position_min != p_min || bounds.position_max != p_max;
                }
                CHECK(wrong_coefficients == 0);
                CHECK(wrong_boxes == 0);
            }
}

}  // namespace

TEST_CASE("bound_tiles gives each tile the bounds of its work-items' records merged", "[culling][opencl]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    Rng rng(seed);
    // The kernels keep up to 32 materials as bits and fold more as they come: both ways.
    check_tile_records(GENERATE(5u, 40u), {KernelVariant::exact}, rng);
}

// The fast-math variant (built finite-math-only, its extremes starting at infinity) and the
// half-precision planes: among the slow sweeps, which CI runs too.
TEST_CASE("bound_tiles gives each tile the bounds of its work-items' records merged in the other variants",
          "[culling][opencl][slow]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    Rng rng(seed);
    check_tile_records(GENERATE(5u, 40u), {KernelVariant::fast_math, KernelVariant::half_gbuffer}, rng);
}

TEST_CASE("a frame told its G-buffer is the last one's keeps the tiles' bounds, and only then", "[culling][opencl]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    Rng rng(seed);
    GBuffer g = floor_gbuffer(96, 64, rng);
    const ShadingInputs first = pools_inputs(60, rng, true);
    ShadingInputs moved = pools_inputs(60, rng, true);  // the next frame's lights, elsewhere
    moved.materials = first.materials;
    ShadeRequest again = kEverything;
    again.same_gbuffer = true;
    ClShader shader(test_runtime(), culled(kHalfStep));
    ShadedImage image, fresh_image;
    // What a shader that never saw the earlier frames makes of `inputs` on `gbuffer`.
    auto fresh = [&](const GBuffer& gbuffer, const ShadingInputs& inputs) {
        ClShader other(test_runtime(), culled(kHalfStep));
        other.shade(gbuffer, inputs, kEverything, fresh_image);
        REQUIRE(other.last_culling().culled);
        REQUIRE_FALSE(other.last_culling().tile_bounds_kept);
        return other.last_tile_bounds();
    };
    auto same_bounds = [](const std::vector<TileBounds>& a, const std::vector<TileBounds>& b) {
        if (a.size() != b.size()) return false;
        for (std::size_t t = 0; t < a.size(); ++t)
            if (!same_tile_bounds(a[t], b[t])) return false;
        return true;
    };

    shader.shade(g, first, again, image);  // nothing kept yet: bounded as usual
    CHECK_FALSE(shader.last_culling().tile_bounds_kept);
    CHECK(shader.last_culling().tile_bounds_seconds > 0.0);

    // Only the lights moved: the bounds are kept and the image is the fresh one bit for bit.
    shader.shade(g, moved, again, image);
    CHECK(shader.last_culling().tile_bounds_kept);
    CHECK(shader.last_culling().tile_bounds_seconds == 0.0);
    std::vector<TileBounds> expected = fresh(g, moved);
    CHECK(same_bounds(shader.last_tile_bounds(), expected));
    CHECK(bit_identical(image, fresh_image));

    // New materials: the bounds hold their coefficients, so they are made again.
    ShadingInputs dimmer = moved;
    dimmer.materials[0].diffuse *= 0.5f;
    shader.shade(g, dimmer, again, image);
    CHECK_FALSE(shader.last_culling().tile_bounds_kept);
    expected = fresh(g, dimmer);
    CHECK(same_bounds(shader.last_tile_bounds(), expected));
    CHECK(bit_identical(image, fresh_image));

    // Another G-buffer object, told the same: not kept.
    const GBuffer copy = g;
    shader.shade(copy, dimmer, again, image);
    CHECK_FALSE(shader.last_culling().tile_bounds_kept);

    // A G-buffer changed in place, then shaded by a call that bounds nothing (automatic
    // culling, directional lights only) without saying so: the next call that says so must
    // not find the old bounds. Pools over a floor four times as wide, which automatic culls.
    GBuffer wide = floor_gbuffer(256, 128, rng, 4.0f);
    const ShadingInputs pools = pools_inputs(256, rng, false, 4.0f);
    ShadingInputs suns = pools_inputs(0, rng);
    for (int k = 0; k < 4; ++k) {
        Light l;
        l.position = {0.1f * float(k), 1.0f, 0.0f, 0.0f};
        suns.lights.push_back(l);
    }
    ClShader automatic(test_runtime(), culled(kHalfStep, LightCulling::automatic));
    automatic.shade(wide, pools, kEverything, image);
    REQUIRE(automatic.last_culling().culled);
    for (std::size_t i = 0; i < wide.pixel_count(); ++i) wide.pos_y[i] += 0.25f;  // the floor, higher
    automatic.shade(wide, suns, kEverything, image);
    CHECK_FALSE(automatic.last_culling().tried);
    automatic.shade(wide, pools, again, image);
    REQUIRE(automatic.last_culling().culled);
    CHECK_FALSE(automatic.last_culling().tile_bounds_kept);
    expected = fresh(wide, pools);
    CHECK(same_bounds(automatic.last_tile_bounds(), expected));
    CHECK(bit_identical(image, fresh_image));
}
