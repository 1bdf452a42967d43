// Tests, shading: the binning's float bounds on the device (kernels/bound_tile_lights.cl)
// against the double bound they stand for (light_bounds.h), which the culling tests check
// against the equation itself.
#include "shading/cl_light_bounder.h"
#include "shading/light_bounds.h"
#include "shading_test_support.h"
#include "support/test_runtime.h"
#include "support/worker_pool.h"

#include <catch2/catch.hpp>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>

using namespace phongcl;
using namespace phongcl::test;

namespace {

phongcl_float4 f4(double x, double y, double z, double w = 0.0) {
    return phongcl_float4{{float(x), float(y), float(z), float(w)}};
}

glm::dvec3 random_unit(Rng& rng) {
    std::normal_distribution<double> n(0.0, 1.0);
    for (;;) {
        const glm::dvec3 v(n(rng), n(rng), n(rng));
        if (glm::length(v) > 1e-3) return glm::normalize(v);
    }
}

// A tile as merge_item_bounds makes it from real pixels: points of a patch (flat, or curved
// with the normals spread up to `spread` radians) seen by the infinite viewer V = +z.
TileBounds tile_of_patch(Rng& rng, const glm::dvec3& center, double size, double spread) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const glm::dvec3 n0 = random_unit(rng);
    const glm::dvec3 t1 = glm::normalize(glm::cross(n0, std::abs(n0.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
    const glm::dvec3 t2 = glm::cross(n0, t1);
    TileBounds t;
    const glm::vec3 v(0.0f, 0.0f, 1.0f);
    for (int k = 0; k < 48; ++k) {
        const double a = u(rng), b = u(rng);
        const glm::vec3 p = glm::vec3(center + size * (a * t1 + b * t2));
        const glm::vec3 n = glm::normalize(glm::vec3(n0 + std::tan(spread) * (a * t1 + b * t2)));
        const glm::vec3 m = 2.0f * glm::dot(n, v) * n - v;
        TileBounds one;
        one.lit = true;
        one.position_min = one.position_max = glm::dvec3(p);
        one.normal_min = one.normal_max = glm::dvec3(n);
        one.plane_offset_min = one.plane_offset_max = double(glm::dot(n, p));
        one.mirror_min = one.mirror_max = glm::dvec3(m);
        one.mirror_offset_min = double(glm::dot(m, p));
        one.ambient_max = glm::dvec3(0.2, 0.1, 0.0);
        one.diffuse_max = glm::dvec3(0.8, 0.5, 0.3);
        one.diffuse_min = glm::dvec3(0.4, 0.5, 0.1);
        one.specular_max = glm::dvec3(0.5, 0.5, 0.5);
        one.shininess_min = k % 2 ? 32.0 : 96.078431;
        t.merge(one);
    }
    return t;
}

// A positional light as plan_shading_kernel packs it, at `distance` from `center`.
PhongclLight random_light(Rng& rng, const glm::dvec3& center, double distance, bool spot) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const glm::dvec3 p = center + distance * random_unit(rng);
    PhongclLight l{};
    l.position = f4(p.x, p.y, p.z, 1.0);
    l.ambient = f4(0.05 * u(rng), 0.0, 0.05 * u(rng));
    l.diffuse = f4(u(rng), u(rng), u(rng));
    l.specular = f4(u(rng), 0.0, u(rng));
    const double kc = u(rng) < 0.2 ? 0.0 : 1.0;
    l.attenuation = f4(kc, u(rng) < 0.5 ? 0.0 : u(rng), kc == 0.0 || u(rng) < 0.7 ? 10.0 * u(rng) + 0.01 : 0.0);
    l.spot = f4(0, 0, -1, -2.0);
    if (spot) {
        // Aimed near the tile, so that its cone's edge often crosses it.
        const glm::dvec3 s = glm::normalize(glm::normalize(center - p) + 0.5 * random_unit(rng));
        const double cutoff = (2.0 + 88.0 * u(rng)) * glm::pi<double>() / 180.0;
        const double exponents[] = {0.0, 1.0, 2.5, 8.0, 128.0};
        l.spot = f4(s.x, s.y, s.z, std::cos(cutoff));
        l.attenuation.s[3] = float(exponents[std::size_t(u(rng) * 5.0) % 5]);
    }
    return l;
}

struct Pair {
    glm::dvec3 device, host;              // upper bounds
    glm::dvec3 device_lower, host_lower;  // lower bounds
};

// Every light of `lights` bounded over every tile, on the device and by light_bound.
std::vector<Pair> bound_both(const std::vector<PreparedTile>& tiles, const std::vector<PhongclLight>& lights,
                             unsigned point_count, const CullingModel& model) {
    const LightArray array{&lights, 0, point_count, unsigned(lights.size()) - point_count};
    BoundingPass pass;
    pass.tiles = &tiles;
    pass.sets.resize(1);
    for (std::size_t i = 0; i < lights.size(); ++i) pass.sets[0].push_back(cl_uint(i));
    for (std::size_t t = 0; t < tiles.size(); ++t)
        for (std::size_t b = 0; b * 16 < lights.size(); ++b)
            pass.blocks.push_back(cl_uint4{{cl_uint(t), 0, cl_uint(b), 0}});
    ClLightBounder bounder(test_runtime());
    const float* out = bounder.bound(pass, array, model);
    std::vector<Pair> pairs;
    for (std::size_t k = 0; k < pass.blocks.size(); ++k) {
        const cl_uint4 block = pass.blocks[k];
        for (std::size_t j = 0; j < 16; ++j) {
            const std::size_t i = std::size_t(block.s[2]) * 16 + j;
            if (i >= lights.size()) break;
            Pair p;
            for (int c = 0; c < 3; ++c) {
                p.device[c] = out[(k * kBoundRows + std::size_t(c)) * 16 + j];
                p.device_lower[c] = out[(k * kBoundRows + 3 + std::size_t(c)) * 16 + j];
            }
            p.host = light_bound(lights[i], array.kind_of(i), tiles[block.s[0]], model);
            p.host_lower = light_lower_bound(lights[i], array.kind_of(i), tiles[block.s[0]]);
            pairs.push_back(p);
        }
    }
    return pairs;
}

// What every pair must hold: the device's bounds finite, its upper bound above the double one
// (up to the float rounding of the result itself), its lower bound below the double one and
// never above its own upper bound, and zero (no contribution) only where double says zero.
void require_device_holds(const Pair& p) {
    for (int c = 0; c < 3; ++c) {
        INFO("channel " << c << ": device " << p.device[c] << ", double " << p.host[c] << "; lower, device "
                        << p.device_lower[c] << ", double " << p.host_lower[c]);
        REQUIRE(std::isfinite(p.device[c]));
        REQUIRE(std::isfinite(p.device_lower[c]));
        REQUIRE(p.device[c] >= p.host[c] * (1.0 - 1e-6));
        REQUIRE(p.device_lower[c] >= 0.0);
        REQUIRE(p.device_lower[c] <= p.host_lower[c] * (1.0 + 1e-6));
        REQUIRE(p.device_lower[c] <= p.device[c]);
    }
    if (p.device == glm::dvec3(0.0)) REQUIRE(p.host == glm::dvec3(0.0));
}

}  // namespace

TEST_CASE("the device's float bounds never fall below the double bound, are zero only where it is, and are tight",
          "[culling][opencl]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    Rng rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<PreparedTile> tiles;
    std::vector<glm::dvec3> centers;
    for (int k = 0; k < 24; ++k) {
        const glm::dvec3 center(40.0 * u(rng) - 20.0, 40.0 * u(rng) - 20.0, -1.0 - 60.0 * u(rng));
        const double spreads[] = {0.0, 0.02, 0.3, 1.2};
        const double size = std::pow(10.0, -3.0 + 3.0 * u(rng));
        tiles.push_back(prepare_tile(tile_of_patch(rng, center, size, spreads[k % 4])));
        centers.push_back(center);
    }
    // Lights from inside the tiles' boxes to a thousand times their size away, around each tile.
    std::vector<PhongclLight> points, spots;
    for (int k = 0; k < 400; ++k) {
        const glm::dvec3& c = centers[std::size_t(k) % centers.size()];
        const double distance = std::pow(10.0, -3.5 + 5.0 * u(rng));
        (k % 2 ? spots : points).push_back(random_light(rng, c, distance, k % 2 == 1));
    }
    std::vector<PhongclLight> lights = points;
    lights.insert(lights.end(), spots.begin(), spots.end());

    for (int m = 0; m < 3; ++m) {
        CullingModel model;
        model.blinn = m == 1;
        model.point_ambient_in_loop = m != 2;
        if (m == 2) {
            model.power = PowerApproximation::table;
            model.power_error = 3e-3;
        }
        INFO("model " << m);
        const std::vector<Pair> pairs = bound_both(tiles, lights, unsigned(points.size()), model);
        REQUIRE(pairs.size() == tiles.size() * lights.size());
        std::vector<double> ratios, lower_ratios;
        std::size_t zeros = 0;
        for (const Pair& p : pairs) {
            require_device_holds(p);
            const double hl = std::max({p.host_lower.x, p.host_lower.y, p.host_lower.z});
            if (hl > 1e-20) lower_ratios.push_back(std::max({p.device_lower.x, p.device_lower.y, p.device_lower.z}) / hl);
            zeros += p.host == glm::dvec3(0.0);
            const double h = std::max({p.host.x, p.host.y, p.host.z});
            // Above the kernel's floor for an underflowed bound (a ratio there says nothing).
            if (h > 1e-20) ratios.push_back(std::max({p.device.x, p.device.y, p.device.z}) / h);
        }
        // Both kinds of zero occur (outside cones, behind surfaces), and most bounds do not.
        CHECK(zeros > pairs.size() / 20);
        CHECK(ratios.size() > pairs.size() / 3);
        std::sort(ratios.begin(), ratios.end());
        // Tight: the margins cost nothing in the common case; the rare large ratios are spot
        // exponents taken down to a whole number (x^2 for x^2.5) far off a cone's axis.
        // Measured: median 1.0002, 90th percentile 1.001, 99th 1.2 to 1.5.
        CHECK(ratios[ratios.size() / 2] < 1.001);
        CHECK(ratios[ratios.size() * 9 / 10] < 1.01);
        CHECK(ratios[ratios.size() * 99 / 100] < 2.0);
        // Point lights over flat and gently curved tiles have lower bounds, and the device's
        // come within its margins of the double ones. How many pairs have one depends on the
        // random tiles: 367 to 1,562 of the 9,600 in 120 seeds (and 356 under seed
        // 14191771700182447945, which a twentieth failed); a hundredth leaves the median its
        // meaning without flaking.
        CHECK(lower_ratios.size() > pairs.size() / 100);
        std::sort(lower_ratios.begin(), lower_ratios.end());
        CHECK(lower_ratios[lower_ratios.size() / 2] > 0.999);
    }
}

TEST_CASE("lights at the distance where the cones are worked out too get a device bound above the double one",
          "[culling][opencl]") {
    // Within kNearRadii tile radii the bound also takes the cones of directions to the light,
    // the least of two upper bounds. The kernel decides that in float, from a box rounded
    // outward and a shrunk distance: where it takes the cones and the double version does not,
    // its bound could fall below the double one. Small tiles far from the eye, whose offset
    // bounds carry the largest slack, with point lights at that distance to a few 1e-5.
    Rng rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<PreparedTile> tiles;
    std::vector<PhongclLight> lights;
    std::vector<std::size_t> tile_of_light;
    for (int t = 0; t < 12; ++t) {
        const glm::dvec3 center = (20.0 + 40.0 * u(rng)) * glm::normalize(glm::dvec3(u(rng) - 0.5, u(rng) - 0.5, -1.0));
        const PreparedTile tile =
            prepare_tile(tile_of_patch(rng, center, std::pow(10.0, -3.0 + u(rng)), t % 2 ? 0.02 : 0.0));
        tiles.push_back(tile);
        for (int k = 0; k < 160; ++k) {
            // Along a ray from the box's center, the distance to the box grows with the step:
            // bisect for the step at which it is the threshold, nudged by up to 3e-5.
            const glm::dvec3 direction = random_unit(rng);
            const double target = kNearRadii * tile.radius * (1.0 + 3e-5 * (2.0 * u(rng) - 1.0));
            auto box_distance = [&](double step) {
                const glm::dvec3 p = tile.center + step * direction;
                return glm::length(glm::clamp(p, tile.lo, tile.hi) - p);
            };
            double lo = 0.0, hi = 10.0 * target + 2.0 * tile.radius;
            for (int i = 0; i < 80; ++i) (box_distance(0.5 * (lo + hi)) < target ? lo : hi) = 0.5 * (lo + hi);
            PhongclLight light = random_light(rng, tile.center, 1.0, false);
            const glm::dvec3 p = tile.center + hi * direction;
            light.position = f4(p.x, p.y, p.z, 1.0);
            lights.push_back(light);
            tile_of_light.push_back(std::size_t(t));
        }
    }
    const std::vector<Pair> pairs = bound_both(tiles, lights, unsigned(lights.size()), CullingModel{});
    std::size_t checked = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const std::size_t tile = k / lights.size(), light = k % lights.size();
        if (tile_of_light[light] != tile) continue;
        const Pair& p = pairs[k];
        for (int c = 0; c < 3; ++c) {
            INFO("tile " << tile << ", light " << light << ", channel " << c << ": device " << p.device[c]
                         << ", double " << p.host[c]);
            CHECK(p.device[c] >= p.host[c] * (1.0 - 1e-6));
        }
        checked += p.host != glm::dvec3(0.0);
    }
    CHECK(checked > 12 * 160 / 2);
}

TEST_CASE("lights at a distance of exactly 0 from a tile get finite device bounds at or above the double ones",
          "[culling][opencl]") {
    // The kernel's min, max and clamp skip NaN's rules (bound_tile_lights.cl, CULL_MIN): the
    // only NaNs are its quotients 0/0, for a light on the tile's nearest point, at its box's
    // center, or on a tile that is a single point, and a select after each must take that
    // case's answer. Lights exactly there, points and spots aimed at the tile and away from it.
    Rng rng(9);
    std::vector<PreparedTile> tiles;
    tiles.push_back(prepare_tile(tile_of_patch(rng, {0.5, -1.0, -4.0}, 0.0, 0.0)));  // one point
    tiles.push_back(prepare_tile(tile_of_patch(rng, {-1.0, 0.5, -6.0}, 0.2, 0.0)));  // flat
    tiles.push_back(prepare_tile(tile_of_patch(rng, {2.0, 1.0, -9.0}, 0.3, 0.3)));   // curved
    std::vector<glm::dvec3> where;
    for (const PreparedTile& t : tiles) {
        where.push_back(t.center);
        where.push_back(t.lo);
        where.push_back(t.hi);
        where.push_back(glm::dvec3(t.lo.x, t.hi.y, t.lo.z));
    }
    std::vector<PhongclLight> points, spots;
    for (const glm::dvec3& p : where)
        for (int k = 0; k < 4; ++k) {
            PhongclLight l = random_light(rng, p, 1.0, k >= 2);
            l.position = f4(p.x, p.y, p.z, 1.0);
            if (k == 3) l.spot = f4(l.spot.s[0], l.spot.s[1], l.spot.s[2], -1.0);  // a cutoff of 180 degrees
            (k >= 2 ? spots : points).push_back(l);
        }
    std::vector<PhongclLight> lights = points;
    lights.insert(lights.end(), spots.begin(), spots.end());
    const std::vector<Pair> pairs = bound_both(tiles, lights, unsigned(points.size()), CullingModel{});
    std::size_t positive = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        INFO("tile " << k / lights.size() << ", light " << k % lights.size());
        require_device_holds(pairs[k]);
        positive += pairs[k].host != glm::dvec3(0.0);
    }
    // A light on a tile lights it (att = 1/kc there), but for spots aimed away.
    CHECK(positive > pairs.size() / 2);
}

TEST_CASE("the device bounds lanes past a set's end as zero and reads each block of its set", "[culling][opencl]") {
    // 21 lights: one full block and one of 5; above a flat tile, each bound is known in double.
    Rng rng(7);
    std::vector<PreparedTile> tiles = {prepare_tile(tile_of_patch(rng, glm::dvec3(0, 0, -5), 0.1, 0.0))};
    std::vector<PhongclLight> lights;
    for (int k = 0; k < 21; ++k) lights.push_back(random_light(rng, glm::dvec3(0, 0, -5), 1.0 + k, false));
    const LightArray array{&lights, 0, 21, 0};
    BoundingPass pass;
    pass.tiles = &tiles;
    pass.sets = {{}, {}};
    for (cl_uint i = 0; i < 21; ++i) pass.sets[1].push_back(i);
    pass.blocks = {cl_uint4{{0, 1, 1, 0}}, cl_uint4{{0, 1, 0, 0}}};  // the second block first
    ClLightBounder bounder(test_runtime());
    const float* out = bounder.bound(pass, array, CullingModel{});
    for (std::size_t j = 0; j < 16; ++j) {
        INFO("lane " << j);
        const glm::dvec3 first = light_bound(lights[j], LightLoop::point, tiles[0], CullingModel{});
        CHECK(double(out[(1 * kBoundRows + 0) * 16 + j]) == Approx(first.x).epsilon(1e-3));
        if (j < 5) {
            const glm::dvec3 second = light_bound(lights[16 + j], LightLoop::point, tiles[0], CullingModel{});
            CHECK(double(out[(0 * kBoundRows + 2) * 16 + j]) == Approx(second.z).epsilon(1e-3));
        } else {
            for (int c = 0; c < 6; ++c) CHECK(out[(0 * kBoundRows + std::size_t(c)) * 16 + j] == 0.0f);
        }
    }
}

TEST_CASE("a pass whose sets share lights bounds each set's own lights, packed alone or on a pool", "[culling][opencl]") {
    // Three tiles and 45 lights, points and spots; three sets that share most lights in
    // different orders, as a coarse pass's survivors do. A lane's bound depends on its light
    // and tile alone, so every lane must equal the bound of its light bounded by itself.
    Rng rng(11);
    std::vector<PreparedTile> tiles;
    for (int t = 0; t < 3; ++t)
        tiles.push_back(prepare_tile(tile_of_patch(rng, glm::dvec3(t - 1.0, 0.5 * t, -6.0), 0.2, 0.3 * t)));
    std::vector<PhongclLight> lights;
    for (int k = 0; k < 45; ++k) lights.push_back(random_light(rng, glm::dvec3(0, 0, -6), 0.5 + 0.2 * k, k >= 30));
    const LightArray array{&lights, 0, 30, 15};
    const CullingModel model;

    BoundingPass pass;
    pass.tiles = &tiles;
    pass.sets.resize(3);
    for (cl_uint i = 0; i < 45; ++i) {
        pass.sets[0].push_back(i);
        if (i % 3 != 0) pass.sets[1].push_back(i);
        if (i >= 10) pass.sets[2].push_back(i);
    }
    std::reverse(pass.sets[2].begin(), pass.sets[2].end());
    for (cl_uint t = 0; t < 3; ++t)
        for (cl_uint s = 0; s < 3; ++s)
            for (cl_uint b = 0; b * 16 < pass.sets[s].size(); ++b) pass.blocks.push_back(cl_uint4{{t, s, b, 0}});

    // Each light alone over each tile: lane 0 of a set of one.
    BoundingPass alone;
    alone.tiles = &tiles;
    for (cl_uint i = 0; i < 45; ++i) alone.sets.push_back({i});
    for (cl_uint t = 0; t < 3; ++t)
        for (cl_uint i = 0; i < 45; ++i) alone.blocks.push_back(cl_uint4{{t, i, 0, 0}});
    ClLightBounder serial(test_runtime());
    const float* one = serial.bound(alone, array, model);
    const std::vector<float> expected(one, one + alone.blocks.size() * kBoundRows * 16);

    WorkerPool pool(2);
    ClLightBounder pooled(test_runtime(), &pool);
    for (ClLightBounder* bounder : {&serial, &pooled}) {
        const float* out = bounder->bound(pass, array, model);
        std::size_t lanes_checked = 0, nonzero = 0;
        for (std::size_t k = 0; k < pass.blocks.size(); ++k) {
            const cl_uint4 block = pass.blocks[k];
            const std::vector<cl_uint>& set = pass.sets[block.s[1]];
            for (std::size_t j = 0; j < 16; ++j) {
                const std::size_t position = std::size_t(block.s[2]) * 16 + j;
                for (std::size_t c = 0; c < 6; ++c) {
                    const float got = out[(k * kBoundRows + c) * 16 + j];
                    if (position >= set.size()) {
                        CHECK(got == 0.0f);
                        continue;
                    }
                    const std::size_t reference = std::size_t(block.s[0]) * 45 + set[position];
                    INFO("pooled " << (bounder == &pooled) << ", tile " << block.s[0] << ", light " << set[position]
                                   << ", channel " << c);
                    CHECK(got == expected[(reference * kBoundRows + c) * 16]);
                    nonzero += got > 0.0f;
                }
                lanes_checked += position < set.size();
            }
        }
        CHECK(lanes_checked == 3 * (45 + 30 + 35));
        CHECK(nonzero > lanes_checked);  // most lights add something somewhere
    }
}

TEST_CASE("a frame's later pass with the same lights packs only the lights no pass before it named, and a new frame "
          "packs them all again",
          "[culling][opencl]") {
    // The fine pass names the coarse pass's survivors, so the bounder keeps what it made of
    // each light. Here the later pass also names lights the first one did not (20 to 44), and
    // a third pass, with the same count of lights moved elsewhere, says they are not the same.
    Rng rng(12);
    std::vector<PreparedTile> tiles;
    for (int t = 0; t < 2; ++t)
        tiles.push_back(prepare_tile(tile_of_patch(rng, glm::dvec3(t - 0.5, 0.0, -6.0), 0.2, 0.2)));
    auto make_lights = [&](double from) {
        std::vector<PhongclLight> lights;
        for (int k = 0; k < 45; ++k) lights.push_back(random_light(rng, glm::dvec3(0, 0, -6), from + 0.2 * k, k >= 30));
        return lights;
    };
    const std::vector<PhongclLight> first_lights = make_lights(0.5), moved_lights = make_lights(0.7);
    const CullingModel model;
    auto pass_of = [&](std::vector<std::vector<cl_uint>> sets, bool same_lights) {
        BoundingPass pass;
        pass.tiles = &tiles;
        pass.sets = std::move(sets);
        pass.same_lights = same_lights;
        for (cl_uint t = 0; t < 2; ++t)
            for (cl_uint s = 0; s < pass.sets.size(); ++s)
                for (cl_uint b = 0; b * 16 < pass.sets[s].size(); ++b) pass.blocks.push_back(cl_uint4{{t, s, b, 0}});
        return pass;
    };
    // What each lane must hold: its light's bound over its tile, from a bounder that packed
    // nothing before.
    auto expect_fresh = [&](const BoundingPass& pass, const std::vector<PhongclLight>& lights, const float* got) {
        const LightArray array{&lights, 0, 30, 15};
        ClLightBounder fresh(test_runtime());
        const float* want = fresh.bound(pass, array, model);
        std::size_t differing = 0, nonzero = 0;
        for (std::size_t f = 0; f < pass.blocks.size() * kBoundRows * 16; ++f) {
            differing += got[f] != want[f];
            nonzero += want[f] > 0.0f;
        }
        CHECK(differing == 0);
        CHECK(nonzero > pass.blocks.size() * 16);
    };
    std::vector<cl_uint> early, later;
    for (cl_uint i = 0; i < 20; ++i) early.push_back(i);
    for (cl_uint i = 44; i >= 10; --i) later.push_back(i);

    WorkerPool pool(2);
    ClLightBounder bounder(test_runtime(), &pool);
    const LightArray first{&first_lights, 0, 30, 15}, moved{&moved_lights, 0, 30, 15};
    const BoundingPass coarse = pass_of({early}, false), fine = pass_of({later, early}, true),
                       next_frame = pass_of({later}, false);
    bounder.bound(coarse, first, model);
    {
        INFO("the later pass");
        const float* out = bounder.bound(fine, first, model);
        const std::vector<float> got(out, out + fine.blocks.size() * kBoundRows * 16);
        expect_fresh(fine, first_lights, got.data());
    }
    {
        INFO("the next frame's first pass, the lights moved");
        const float* out = bounder.bound(next_frame, moved, model);
        const std::vector<float> got(out, out + next_frame.blocks.size() * kBoundRows * 16);
        expect_fresh(next_frame, moved_lights, got.data());
    }
}

TEST_CASE("a block's summary holds its lanes' largest width above, their upper bounds' sums above and their lower "
          "bounds' sums below",
          "[culling][opencl]") {
    // What the selection reads of a block it drops whole (light_culling.cpp,
    // drop_whole_blocks), against the same lanes' floats summed in double. The float sums
    // round to nearest, so without their margins about half the blocks would fail a side.
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    Rng rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<PreparedTile> tiles;
    for (int k = 0; k < 12; ++k) {
        const glm::dvec3 center(20.0 * u(rng) - 10.0, 20.0 * u(rng) - 10.0, -1.0 - 30.0 * u(rng));
        tiles.push_back(prepare_tile(tile_of_patch(rng, center, std::pow(10.0, -2.0 + 2.0 * u(rng)), 0.3 * (k % 3))));
    }
    std::vector<PhongclLight> lights;
    for (int k = 0; k < 200; ++k)
        lights.push_back(random_light(rng, glm::dvec3(0, 0, -15), std::pow(10.0, -1.0 + 3.0 * u(rng)), k >= 150));
    const LightArray array{&lights, 0, 150, 50};
    for (bool pooled : {false, true}) {
        INFO((pooled ? "on a pool" : "alone"));
        BoundingPass pass;
        pass.tiles = &tiles;
        pass.summaries = true;
        pass.sets.resize(1);
        for (cl_uint i = 0; i < lights.size(); ++i) pass.sets[0].push_back(i);
        for (cl_uint t = 0; t < tiles.size(); ++t)
            for (cl_uint b = 0; b * 16 < lights.size(); ++b) pass.blocks.push_back(cl_uint4{{t, 0, b, 0}});
        WorkerPool pool(2);
        HostLightBounder host(pooled ? &pool : nullptr);
        ClLightBounder device(test_runtime(), pooled ? &pool : nullptr);
        for (LightBounder* bounder : {static_cast<LightBounder*>(&host), static_cast<LightBounder*>(&device)}) {
            INFO((bounder == &host ? "host" : "device"));
            const float* out = bounder->bound(pass, array, CullingModel{});
            std::size_t wrong = 0, positive = 0;
            for (std::size_t k = 0; k < pass.blocks.size(); ++k) {
                const float* rows = out + k * kBoundRows * 16;
                double largest = 0.0;
                glm::dvec3 upper(0.0), lower(0.0);
                for (std::size_t j = 0; j < 16; ++j)
                    for (int c = 0; c < 3; ++c) {
                        const double up = rows[std::size_t(c) * 16 + j], down = rows[std::size_t(3 + c) * 16 + j];
                        largest = std::max(largest, up - down);
                        upper[c] += up;
                        lower[c] += down;
                    }
                const float* summary = rows + 6 * 16;
                wrong += !(double(summary[0]) >= largest);
                for (int c = 0; c < 3; ++c) {
                    wrong += !(double(summary[1 + c]) >= upper[c]);
                    wrong += !(double(summary[4 + c]) <= lower[c]);
                    // Tight: within a thousandth (the margins are 2^-20 and 1e-38).
                    wrong += !(double(summary[1 + c]) <= upper[c] * 1.001 + 1e-30);
                    wrong += !(double(summary[4 + c]) >= lower[c] * 0.999);
                }
                positive += lower.x > 0.0;
            }
            CHECK(wrong == 0);
            CHECK(positive > pass.blocks.size() / 10);  // the lower sums are tested where they say something
        }
    }
}
