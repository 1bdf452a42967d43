// Stage 1, the scene: reading OBJ meshes (and their MTL materials) from disk.
#pragma once

#include "scene/mesh.h"

#include <filesystem>

namespace phongcl {

// Loads an OBJ file, triangulating polygons (fans, keeping their winding). Vertex normals
// in the file (vn) are kept, splitting vertices where one position has several normals; a
// file without them leaves Mesh::normals empty for the geometry stage to compute. Its MTL
// library, when it names one, fills Mesh::materials. Throws InputError naming the file and
// the line of the first problem (missing file, malformed line, index out of range).
Mesh load_obj(const std::filesystem::path& path);

}  // namespace phongcl
