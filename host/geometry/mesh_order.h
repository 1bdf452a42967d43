// Stage 2, geometry: reordering a mesh's triangles and vertices for memory locality.
#pragma once

#include "geometry/mesh.h"

namespace phongcl {

// Sorts the triangles along a Morton (Z-order) curve through their centroids, then renumbers
// the vertices in the order the triangles first use them. Neighbouring triangles then sit
// close together in memory and so do their vertices, so every per-frame stage that walks the
// triangles and gathers their vertices hits the caches instead of memory (scanned meshes such
// as the bunny come in an order that jumps thousands of vertices from one face to the next).
// The surface is unchanged: same triangles with the same winding, normals and materials
// carried along. Only the order in which coincident triangles tie in the depth test changes.
void order_for_locality(Mesh& mesh);

}  // namespace phongcl
