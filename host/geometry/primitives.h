// Stage 2, geometry: the procedural primitives a scene names instead of an OBJ file.
//
// All are centered at the origin, counter-clockwise seen from outside, and carry exact normals
// (the sphere's are its positions, the box's and the plane's are their faces'), so the normal
// computation and the crease angle do not apply to them.
#pragma once

#include "scene/mesh.h"

namespace phongcl {

// The least and the most segments a sphere may have around its equator.
inline constexpr int kMinSphereSegments = 3;
inline constexpr int kMaxSphereSegments = 1024;
// The most subdivisions per side of a plane or a box face.
inline constexpr int kMaxPlaneSubdivisions = 1024;

// A UV sphere of radius 1 about the y axis: `segments` around (the longitude step is
// 2π/segments), max(2, segments/2) rings from pole to pole, one vertex at each pole.
// segments is clamped to [kMinSphereSegments, kMaxSphereSegments].
Mesh make_sphere(int segments);

// The square [−1,1] × {0} × [−1,1] in the xz plane, facing +y, cut into subdivisions² squares
// of two triangles each.
Mesh make_plane(int subdivisions = 1);

// The cube [−1,1]³: six faces with their own vertices (the edges stay hard), each face cut like
// make_plane.
Mesh make_box(int subdivisions = 1);

}  // namespace phongcl
