// Tests for stage 2, geometry: the tree of face normals that answers a crease angle's caps.
#include "geometry/normal_cap_sums.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace phongcl;

namespace {

// The sum a plain scan of every point gives: the definition the tree must reproduce exactly.
FixedVector scan_within(const std::vector<NormalCapSums::Point>& points, const glm::dvec3& axis, double min_dot) {
    FixedVector total{0, 0, 0};
    for (const NormalCapSums::Point& p : points)
        if (glm::dot(axis, p.normal) >= min_dot)
            for (std::size_t i = 0; i < 3; ++i) total[i] += p.weight[i];
    return total;
}

glm::dvec3 random_unit(std::mt19937_64& random) {
    std::normal_distribution<double> gauss;
    for (;;) {
        const glm::dvec3 v(gauss(random), gauss(random), gauss(random));
        if (glm::length(v) > 1e-3) return glm::normalize(v);
    }
}

}  // namespace

TEST_CASE("Cap sums equal a plain scan for normals spread over the sphere, along a circle and repeated", "[normals]") {
    std::mt19937_64 random(20240611);
    std::uniform_int_distribution<std::int64_t> weight(-(std::int64_t(1) << 40), std::int64_t(1) << 40);
    for (const char* layout : {"sphere", "circle", "repeated"}) {
        for (std::size_t count : {std::size_t(1), std::size_t(7), std::size_t(9), std::size_t(3000)}) {
            std::vector<NormalCapSums::Point> points(count);
            for (std::size_t i = 0; i < count; ++i) {
                glm::dvec3 n;
                if (layout[0] == 's') {
                    n = random_unit(random);
                } else if (layout[0] == 'c') {  // a cone apex's normals: one elevation, every azimuth
                    const double azimuth = 6.283185307179586 * double(i) / double(count);
                    n = glm::normalize(glm::dvec3(std::cos(azimuth), std::sin(azimuth), 1.0));
                } else {  // few distinct normals, many times each: ties at the cap's edge
                    n = glm::normalize(glm::dvec3(double(i % 3), 1.0, double(i % 5)));
                }
                points[i] = {n, {weight(random), weight(random), weight(random)}};
            }
            NormalCapSums tree;
            tree.build(points);
            for (int query = 0; query < 200; ++query) {
                // Axes among the points themselves (the crease's use, including points exactly
                // on the cap's edge when a normal repeats) and anywhere.
                const glm::dvec3 axis = query % 2 == 0 ? points[std::size_t(query) % count].normal : random_unit(random);
                for (double min_dot : {-1.0, -0.3, 0.0, 0.5, std::cos(0.5), 0.999, 1.0}) {
                    INFO(layout << " count " << count << " query " << query << " min_dot " << min_dot);
                    REQUIRE(tree.sum_within(axis, min_dot) == scan_within(points, axis, min_dot));
                }
            }
        }
    }
}

TEST_CASE("Cap sums of an empty set of normals are zero", "[normals]") {
    NormalCapSums tree;
    tree.build({});
    REQUIRE(tree.sum_within(glm::dvec3(0, 0, 1), -1.0) == FixedVector{0, 0, 0});
}
