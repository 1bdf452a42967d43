// Stage 2, geometry: vertex normals for meshes that come without them.
#pragma once

#include "scene/mesh.h"

namespace phongcl {

// The normal used for a vertex that no face with an area touches (only degenerate faces): any
// finite unit vector keeps NaN out of the pipeline; +z object space is as good as any.
inline constexpr glm::vec3 kFallbackNormal{0.0f, 0.0f, 1.0f};

// Fills mesh.normals (replacing any): each face's normal is the cross product of two of its
// edges, counter-clockwise = outward, and each vertex averages the normals of the faces around
// it, weighted by the face's angle at that vertex. Angle weighting (Thürmer & Wüthrich) depends
// on the surface, not on how it was cut into triangles: a cube corner gets (1,1,1)/√3 whichever
// way its squares are split, where area weighting leans toward the larger triangles and a mesh's
// long thin slivers would dominate their neighbours.
//
// Degenerate faces (zero area, computed exactly in double from the float positions, or
// non-finite positions) contribute nothing; a vertex touched only by them gets kFallbackNormal.
//
// crease_angle_degrees < 180 splits vertices so hard edges stay hard: a corner of face f takes
// the weighted sum over the faces g around its vertex whose normals lie within the crease angle
// of f's, and corners that end up with different normals get their own copies of the vertex
// (positions duplicated, triangles re-indexed; triangle_material is unchanged). 180 = smooth.
void compute_vertex_normals(Mesh& mesh, float crease_angle_degrees = 180.0f);

}  // namespace phongcl
