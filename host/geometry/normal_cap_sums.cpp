// Stage 2, geometry: sums over the face normals around a vertex that lie within a crease angle.
#include "geometry/normal_cap_sums.h"

#include <algorithm>
#include <utility>

namespace phongcl {
namespace {

constexpr std::size_t kLeafSize = 8;
// Far more than the rounding of a dot product of two unit vectors (a few 1e-16), so a box
// judged wholly inside or outside the cap holds no point that the plain comparison would
// judge the other way; boxes nearer the cap's edge are opened and their points compared one
// by one.
constexpr double kMargin = 1e-9;

void add(FixedVector& total, const FixedVector& term) {
    for (int i = 0; i < 3; ++i) total[std::size_t(i)] += term[std::size_t(i)];
}

}  // namespace

void NormalCapSums::build(std::vector<Point> points) {
    points_ = std::move(points);
    nodes_.clear();
    if (!points_.empty()) build_node(0, points_.size());
}

std::size_t NormalCapSums::build_node(std::size_t begin, std::size_t end) {
    const std::size_t index = nodes_.size();
    nodes_.push_back({});
    Node node;
    node.begin = begin;
    node.end = end;
    node.low = node.high = points_[begin].normal;
    node.sum = {0, 0, 0};
    for (std::size_t i = begin; i < end; ++i) {
        node.low = glm::min(node.low, points_[i].normal);
        node.high = glm::max(node.high, points_[i].normal);
        add(node.sum, points_[i].weight);
    }
    if (end - begin > kLeafSize) {
        const glm::dvec3 extent = node.high - node.low;
        const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
        const std::size_t middle = begin + (end - begin) / 2;
        std::nth_element(points_.begin() + std::ptrdiff_t(begin), points_.begin() + std::ptrdiff_t(middle),
                         points_.begin() + std::ptrdiff_t(end),
                         [axis](const Point& a, const Point& b) { return a.normal[axis] < b.normal[axis]; });
        node.left = build_node(begin, middle);
        node.right = build_node(middle, end);
    }
    nodes_[index] = node;
    return index;
}

FixedVector NormalCapSums::sum_within(const glm::dvec3& axis, double min_dot) const {
    FixedVector total{0, 0, 0};
    if (nodes_.empty()) return total;
    if (nodes_[0].left == 0) {  // one leaf (most vertices of a mesh): the plain scan, no stack
        for (const Point& point : points_)
            if (glm::dot(axis, point.normal) >= min_dot) add(total, point.weight);
        return total;
    }
    std::vector<std::size_t> pending{0};
    while (!pending.empty()) {
        const Node& node = nodes_[pending.back()];
        pending.pop_back();
        // The least and greatest dot product of the axis with any point of the box.
        double least = 0.0, greatest = 0.0;
        for (int i = 0; i < 3; ++i) {
            const double a = axis[i] * node.low[i], b = axis[i] * node.high[i];
            least += std::min(a, b);
            greatest += std::max(a, b);
        }
        if (least - kMargin >= min_dot) {
            add(total, node.sum);
        } else if (greatest + kMargin < min_dot) {
            continue;
        } else if (node.left == 0) {
            for (std::size_t i = node.begin; i < node.end; ++i)
                if (glm::dot(axis, points_[i].normal) >= min_dot) add(total, points_[i].weight);
        } else {
            pending.push_back(node.left);
            pending.push_back(node.right);
        }
    }
    return total;
}

}  // namespace phongcl
