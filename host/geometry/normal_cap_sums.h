// Stage 2, geometry: sums over the face normals around a vertex that lie within a crease angle.
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace phongcl {

// A vector sum kept as integers in units of one power of two, so that adding is exact and any
// grouping of the same terms gives the same total bit for bit.
using FixedVector = std::array<std::int64_t, 3>;

// The face normals around one vertex, each with its corner's weighted normal as a FixedVector,
// in a k-d tree whose nodes hold the sums of their points. sum_within(axis, min_dot) adds the
// weights of the points p with glm::dot(axis, p) >= min_dot (the same double expression as a
// plain scan, so the same points) but takes whole nodes whose bounding box lies clearly on one
// side of the cap, so normals spread along a curve (a fan, a cone's apex) cost about log n per
// query instead of n. Because the sums are exact, the result equals the plain scan's.
class NormalCapSums {
public:
    struct Point {
        glm::dvec3 normal;
        FixedVector weight;
    };

    // Reorders the points into the tree; the sum of all weights must fit an int64 per component.
    void build(std::vector<Point> points);
    FixedVector sum_within(const glm::dvec3& axis, double min_dot) const;

private:
    struct Node {
        glm::dvec3 low, high;  // the bounding box of the node's normals
        FixedVector sum;
        std::size_t begin, end;       // its points
        std::size_t left = 0, right = 0;  // child nodes; 0 for a leaf (node 0 is the root)
    };
    std::size_t build_node(std::size_t begin, std::size_t end);

    std::vector<Point> points_;
    std::vector<Node> nodes_;
};

}  // namespace phongcl
