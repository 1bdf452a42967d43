// Tests, shading: the look ahead of automatic culling, its count of what a tile can drop and
// its lower bound of a light's term, by hand and against the bounds and a sort.
#include "shading/culling_outlook.h"
#include "shading/light_bounds.h"
#include "shading_test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <random>

using namespace phongcl;
using namespace phongcl::test;

namespace {

phongcl_float4 f4(double x, double y, double z, double w = 0.0) {
    return phongcl_float4{{float(x), float(y), float(z), float(w)}};
}

// What dropping the smallest terms first fits in the budget, by a sort: the count the
// bucketed one must never fall below.
std::size_t sorted_droppable(std::vector<double> terms, double budget) {
    std::sort(terms.begin(), terms.end());
    double sum = 0.0;
    std::size_t k = 0;
    for (double t : terms) {
        if (sum + t > budget) break;
        sum += t;
        ++k;
    }
    return k;
}

PhongclMaterial material(double ka, double kd) {
    PhongclMaterial m{};
    m.ambient = f4(ka, ka, ka);
    m.diffuse = f4(kd, kd, kd);
    m.specular = f4(0.5, 0.5, 0.5, 32.0);
    return m;
}

}  // namespace

TEST_CASE("most_droppable by hand", "[culling]") {
    // 0 always goes, 0.1 + 0.2 fit 0.35, then 0.3 does not, and 1 is over the budget alone.
    CHECK(most_droppable({0.3, 0.0, 1.0, 0.2, 0.1}, 0.35) == 3);
    // With no budget only the zeros go.
    CHECK(most_droppable({0.3, 0.0, 1.0, 0.0, 0.1}, 0.0) == 2);
    // Eight terms of 1/8 fill a budget of 1 exactly.
    CHECK(most_droppable(std::vector<double>(8, 0.125), 1.0) == 8);
    CHECK(most_droppable(std::vector<double>(9, 0.125), 1.0) == 8);
    // In the bucket where the budget runs out, the count is capped by its lower edge: 0.3 and
    // 0.45 share [0.25, 0.5), and 0.4 left over fits at most one term of 0.25 or more.
    CHECK(most_droppable({0.3, 0.45, 0.1}, 0.5) == 2);
    CHECK(sorted_droppable({0.3, 0.45, 0.1}, 0.5) == 2);
}

TEST_CASE("most_droppable is never below the sorted count", "[culling]") {
    Rng rng(5);
    std::uniform_real_distribution<double> exponent(-30.0, 1.0), unit(0.0, 1.0);
    std::size_t equal = 0, cases = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        std::vector<double> terms(1 + trial % 300);
        for (double& t : terms) t = unit(rng) < 0.05 ? 0.0 : std::exp2(exponent(rng)) * (trial % 7 == 0 ? 1e-3 : 1.0);
        const double budget = trial % 11 == 0 ? 0.0 : std::exp2(exponent(rng));
        const std::size_t sorted = sorted_droppable(terms, budget), bucketed = most_droppable(terms, budget);
        REQUIRE(bucketed >= sorted);
        // Past the sorted count it only takes from the one bucket where the budget runs out,
        // whose terms are within a factor 2: at most as many again as fit there.
        const std::size_t within = std::size_t(std::count_if(terms.begin(), terms.end(), [&](double t) { return t <= budget; }));
        REQUIRE(bucketed <= within);
        equal += bucketed == sorted;
        ++cases;
    }
    // Mostly exact: the rounding up is one bucket's worth.
    CHECK(double(equal) / double(cases) > 0.5);
}

TEST_CASE("least_light_term by hand", "[culling]") {
    const PhongclMaterial m = material(0.2, 0.5);
    CullingModel model;
    PhongclLight point{};
    point.position = f4(0, 1, 0, 1);
    point.diffuse = f4(1, 1, 1);
    point.ambient = f4(0.5, 0.5, 0.5);
    point.spot = f4(0, 0, -1, -2);
    point.attenuation = f4(1, 0, 1);
    // One unit under the light, facing it (the normal's length does not matter):
    // att 1/2 · (ka·Ia 0.1 + kd·Id 0.5 · N·L 1) = 0.3.
    const glm::dvec3 p(0.0), up(0.0, 2.0, 0.0);
    CHECK(least_light_term(point, LightLoop::point, p, up, m, model).x == Approx(0.3).epsilon(1e-6));
    // With the ambient folded by the host, the diffuse alone.
    model.point_ambient_in_loop = false;
    CHECK(least_light_term(point, LightLoop::point, p, up, m, model).y == Approx(0.25).epsilon(1e-6));
    // Facing away: nothing.
    CHECK(least_light_term(point, LightLoop::point, p, -up, m, model).z == 0.0);
    // A spot pointing down with a 60-degree cutoff and exponent 2, seen 45 degrees off its axis
    // at distance sqrt(2): att 1/3, spot cos²45° = 1/2, N·L = cos 45°, ambient 0.1 in the loop.
    PhongclLight spot = point;
    spot.spot = f4(0, -1, 0, std::cos(glm::radians(60.0)));
    spot.attenuation = f4(1, 0, 1, 2);
    const glm::dvec3 aside(1.0, 0.0, 0.0);
    CHECK(least_light_term(spot, LightLoop::spot, aside, up, m, model).x ==
          Approx(1.0 / 3.0 * 0.5 * (0.1 + 0.5 * std::sqrt(0.5))).epsilon(1e-6));
    // Outside its cone (60 degrees off the axis at 30-degree cutoff): exactly 0.
    spot.spot.s[3] = float(std::cos(glm::radians(30.0)));
    CHECK(least_light_term(spot, LightLoop::spot, glm::dvec3(std::sqrt(3.0), 0.0, 0.0), up, m, model).x == 0.0);
    // A directional light at 60 degrees: kd · cos 60°, its ambient folded.
    PhongclLight sun{};
    sun.position = f4(std::sin(glm::radians(60.0)), std::cos(glm::radians(60.0)), 0.0, 0.0);
    sun.diffuse = f4(1, 1, 1);
    sun.ambient = f4(1, 1, 1);
    CHECK(least_light_term(sun, LightLoop::directional, p, up, m, model).x == Approx(0.25).epsilon(1e-6));
}

TEST_CASE("least_light_term stays below the light's bound over a tile around the point", "[culling]") {
    // The look ahead's count is right only if each term is at most what the binning's bound
    // gives the tile of its pixel: random points, normals and lights, tiles a little larger.
    Rng rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
    const PhongclMaterial m = material(0.3, 0.7);
    int nonzero = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        CullingModel model;
        model.point_ambient_in_loop = trial % 2 == 0;
        const glm::dvec3 p(u(rng), u(rng), -5.0 + u(rng));
        const glm::dvec3 n = glm::normalize(glm::dvec3(u(rng), u(rng), 1.0 + pos(rng)));
        const LightLoop kind = trial % 3 == 0 ? LightLoop::point : (trial % 3 == 1 ? LightLoop::spot : LightLoop::directional);
        PhongclLight light{};
        const glm::dvec3 where = p + 3.0 * glm::dvec3(u(rng), u(rng), u(rng));
        if (kind == LightLoop::directional) {
            const glm::dvec3 d = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)) + 0.01);
            light.position = f4(d.x, d.y, d.z, 0.0);
        } else {
            light.position = f4(where.x, where.y, where.z, 1.0);
        }
        light.diffuse = f4(pos(rng), pos(rng), pos(rng));
        light.ambient = f4(0.1 * pos(rng), 0.1, 0.1);
        light.attenuation = f4(1.0, pos(rng), 10.0 * pos(rng), kind == LightLoop::spot ? 3.0 : 0.0);
        const glm::dvec3 axis = glm::normalize(p - where + 0.5 * glm::dvec3(u(rng), u(rng), u(rng)));
        light.spot = kind == LightLoop::spot ? f4(axis.x, axis.y, axis.z, std::cos(glm::radians(40.0))) : f4(0, 0, -1, -2);
        TileBounds tile;
        tile.lit = true;
        const glm::dvec3 grow(0.01 * pos(rng));
        tile.position_min = p - grow;
        tile.position_max = p + grow;
        tile.normal_min = tile.normal_max = n;
        tile.plane_offset_min = glm::dot(n, p) - glm::length(grow) * 2.0;
        const glm::dvec3 mirror = 2.0 * glm::dot(n, glm::dvec3(0, 0, 1)) * n - glm::dvec3(0, 0, 1);
        tile.mirror_min = tile.mirror_max = mirror;
        tile.mirror_offset_min = glm::dot(mirror, p) - glm::length(grow) * 2.0;
        tile.ambient_max = glm::dvec3(0.3);
        tile.diffuse_max = glm::dvec3(0.7);
        tile.specular_max = glm::dvec3(0.5);
        tile.shininess_min = 32.0;
        const glm::dvec3 least = least_light_term(light, kind, p, n, m, model);
        const glm::dvec3 bound = light_bound(light, kind, tile, model);
        for (int c = 0; c < 3; ++c) REQUIRE(least[c] <= bound[c]);
        nonzero += least.x > 0.0;
    }
    CHECK(nonzero > 1000);  // the comparison is not between zeros
}

TEST_CASE("look_ahead on a row of pixels that all see the same lights", "[culling]") {
    // 64 directional lights along every pixel's normal, each adding kd · Id = 2^-6: halved for
    // the margin, 4 fit a budget of 2^-5, so every tile keeps at least 60 of 64. A frame one
    // row high (the vertices Gouraud shading lights) still samples at most 256 pixels.
    GBuffer g(10000, 1);
    for (std::size_t i = 0; i < g.pixel_count(); ++i) g.set(i, glm::vec3(float(i) * 0.01f, 0.0f, -5.0f), glm::vec3(0, 0, 3), 0);
    std::vector<PhongclLight> suns(64);
    for (PhongclLight& l : suns) {
        l.position = f4(0, 0, 1, 0);
        l.diffuse = f4(0x1p-6, 0x1p-6, 0x1p-6);
    }
    const LightArray lights{&suns, 64, 0, 0};
    const std::vector<PhongclMaterial> materials = {material(0.0, 1.0)};
    const CullingOutlook outlook = look_ahead(g, lights, materials, CullingModel{}, 0x1p-5);
    CHECK(outlook.sampled_pixels == 256);
    CHECK(outlook.least_kept_fraction == Approx(60.0 / 64.0).epsilon(1e-12));
    // No budget: nothing adds exactly 0, so every light stays.
    CHECK(look_ahead(g, lights, materials, CullingModel{}, 0.0).least_kept_fraction == 1.0);
    // Background everywhere: nothing sampled, nothing decided.
    const GBuffer empty(64, 64);
    CHECK(look_ahead(empty, lights, materials, CullingModel{}, 0x1p-5).sampled_pixels == 0);
}
