// Stage 2, geometry: vertex normals for meshes that come without them.
#include "geometry/vertex_normals.h"

#include "geometry/normal_cap_sums.h"

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <vector>

namespace phongcl {
namespace {

struct FaceNormals {
    std::vector<glm::dvec3> unit;      // zero for a degenerate face
    std::vector<glm::dvec3> angles;    // the face's angle at each of its three corners
    std::vector<bool> degenerate;
};

bool is_finite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// The angle between two edges leaving a corner; atan2 of |a×b| and a·b stays accurate near 0
// and π, where acos of the normalized dot product loses half its digits.
double corner_angle(const glm::dvec3& a, const glm::dvec3& b) {
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

FaceNormals face_normals(const Mesh& mesh) {
    const std::size_t face_count = mesh.triangles.size();
    FaceNormals faces;
    faces.unit.assign(face_count, glm::dvec3(0.0));
    faces.angles.assign(face_count, glm::dvec3(0.0));
    faces.degenerate.assign(face_count, true);
    for (std::size_t f = 0; f < face_count; ++f) {
        const glm::uvec3 t = mesh.triangles[f];
        const glm::dvec3 p0(mesh.positions[t.x]), p1(mesh.positions[t.y]), p2(mesh.positions[t.z]);
        const glm::dvec3 cross = glm::cross(p1 - p0, p2 - p0);
        const double length = glm::length(cross);
        if (!(length > 0.0) || !std::isfinite(length) || !is_finite(p0) || !is_finite(p1) || !is_finite(p2))
            continue;
        faces.degenerate[f] = false;
        faces.unit[f] = cross / length;
        faces.angles[f] = glm::dvec3(corner_angle(p1 - p0, p2 - p0), corner_angle(p2 - p1, p0 - p1),
                                     corner_angle(p0 - p2, p1 - p2));
    }
    return faces;
}

glm::vec3 unit_or_fallback(const glm::dvec3& sum) {
    const double length = glm::length(sum);
    if (!(length > 0.0) || !std::isfinite(length)) return kFallbackNormal;
    return glm::vec3(sum / length);
}

void smooth_normals(Mesh& mesh, const FaceNormals& faces) {
    std::vector<glm::dvec3> sums(mesh.positions.size(), glm::dvec3(0.0));
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        if (faces.degenerate[f]) continue;
        const glm::uvec3 t = mesh.triangles[f];
        for (int k = 0; k < 3; ++k) sums[t[k]] += faces.angles[f][k] * faces.unit[f];
    }
    mesh.normals.resize(mesh.positions.size());
    for (std::size_t v = 0; v < sums.size(); ++v) mesh.normals[v] = unit_or_fallback(sums[v]);
}

int bit_width(std::size_t n) {
    int bits = 0;
    for (; n != 0; n >>= 1) ++bits;
    return bits;
}

// The terms of a vertex's creased sums (each corner's angle times its face's unit normal) as
// FixedVectors in units of 2^exponent, chosen from the largest term so that the sum of all of
// them fits an int64: the largest keeps 62 - bit_width(count) bits, more than a double sum of
// many terms keeps of its smaller ones, and adding becomes exact, so a creased sum is the same
// whichever order or grouping adds its terms.
struct FixedTerms {
    int exponent = 0;
    std::vector<NormalCapSums::Point> points;

    void quantize(const std::vector<glm::dvec3>& normals, const std::vector<glm::dvec3>& terms) {
        double largest = 0.0;
        for (const glm::dvec3& t : terms) largest = std::max({largest, std::abs(t.x), std::abs(t.y), std::abs(t.z)});
        int largest_exponent = 0;
        std::frexp(largest, &largest_exponent);  // largest < 2^largest_exponent
        exponent = largest_exponent - (62 - bit_width(terms.size()));
        points.resize(terms.size());
        for (std::size_t i = 0; i < terms.size(); ++i) {
            points[i].normal = normals[i];
            for (int k = 0; k < 3; ++k)
                points[i].weight[std::size_t(k)] = std::llround(std::ldexp(terms[i][k], -exponent));
        }
    }
    glm::dvec3 to_double(const FixedVector& sum) const {
        return {std::ldexp(double(sum[0]), exponent), std::ldexp(double(sum[1]), exponent),
                std::ldexp(double(sum[2]), exponent)};
    }
};

void creased_normals(Mesh& mesh, const FaceNormals& faces, double cos_crease) {
    const std::size_t vertex_count = mesh.positions.size();
    // The corners around each vertex, as (face, k) pairs in face order.
    std::vector<std::size_t> first(vertex_count + 1, 0);
    for (const glm::uvec3& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) ++first[t[k] + 1];
    for (std::size_t v = 0; v < vertex_count; ++v) first[v + 1] += first[v];
    std::vector<std::size_t> corners(first[vertex_count]);
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
        for (int k = 0; k < 3; ++k) corners[fill[mesh.triangles[f][k]]++] = f * 3 + std::size_t(k);

    std::vector<glm::vec3> normals(vertex_count, kFallbackNormal);
    std::vector<std::size_t> corner_vertex;  // the vertex each distinct normal of this vertex became
    // Ordered maps, so a vertex shared by many faces costs n log n, not n², in these lookups:
    // the distinct normals found so far (to their index), and each distinct face normal's
    // creased sum, which every corner of a face with that same normal shares.
    std::map<std::array<float, 3>, std::size_t> distinct;
    std::map<std::array<double, 3>, glm::vec3> creased_of_face_normal;
    std::vector<glm::dvec3> corner_normals, corner_terms;
    FixedTerms fixed;
    // A creased sum runs over the corners whose face normal lies within the crease angle of
    // the corner's own: a cap on the sphere of normals. The tree answers each cap from whole
    // groups of normals, so a vertex with n faces of distinct normals (a fine fan or cone
    // apex) costs about n log n instead of n² (normals spread over the sphere, which a
    // vertex of a real surface does not have, cost up to n^1.5).
    NormalCapSums cap_sums;
    for (std::size_t v = 0; v < vertex_count; ++v) {
        const std::size_t begin = first[v], end = first[v + 1];
        glm::dvec3 smooth_sum(0.0);
        corner_normals.clear();
        corner_terms.clear();
        for (std::size_t c = begin; c < end; ++c) {
            const std::size_t g = corners[c] / 3;
            if (faces.degenerate[g]) continue;
            const glm::dvec3 term = faces.angles[g][corners[c] % 3] * faces.unit[g];
            smooth_sum += term;
            corner_normals.push_back(faces.unit[g]);
            corner_terms.push_back(term);
        }
        const glm::vec3 smooth = unit_or_fallback(smooth_sum);
        fixed.quantize(corner_normals, corner_terms);
        cap_sums.build(std::move(fixed.points));

        distinct.clear();
        creased_of_face_normal.clear();
        corner_vertex.clear();
        for (std::size_t c = begin; c < end; ++c) {
            const std::size_t f = corners[c] / 3;
            glm::vec3 n = smooth;  // a degenerate face's corner has no normal of its own
            if (!faces.degenerate[f]) {
                const glm::dvec3& unit = faces.unit[f];
                auto [known, inserted] = creased_of_face_normal.try_emplace({unit.x, unit.y, unit.z});
                if (inserted) known->second = unit_or_fallback(fixed.to_double(cap_sums.sum_within(unit, cos_crease)));
                n = known->second;
            }
            const auto [found, is_new] = distinct.try_emplace({n.x, n.y, n.z}, distinct.size());
            const std::size_t which = found->second;
            if (is_new) {
                if (which == 0) {
                    corner_vertex.push_back(v);
                    normals[v] = n;
                } else {
                    const glm::vec3 position = mesh.positions[v];
                    corner_vertex.push_back(mesh.positions.size());
                    mesh.positions.push_back(position);
                    normals.push_back(n);
                }
            }
            mesh.triangles[f][int(corners[c] % 3)] = static_cast<std::uint32_t>(corner_vertex[which]);
        }
    }
    mesh.normals = std::move(normals);
}

}  // namespace

void compute_vertex_normals(Mesh& mesh, float crease_angle_degrees) {
    const FaceNormals faces = face_normals(mesh);
    if (crease_angle_degrees >= 180.0f)
        smooth_normals(mesh, faces);
    else
        creased_normals(mesh, faces, std::cos(double(crease_angle_degrees) * glm::pi<double>() / 180.0));
}

}  // namespace phongcl
