// Stage 2, geometry: a triangle mesh in its object's own coordinates.
#pragma once

#include "scene/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace phongcl {

struct Mesh {
    std::vector<glm::vec3> positions;   // object space
    std::vector<glm::vec3> normals;     // per vertex, parallel to positions; empty until computed
    std::vector<glm::uvec3> triangles;  // indices into positions; counter-clockwise seen from outside
    // Per triangle: index into `materials`. Empty when the mesh has no materials of its own.
    std::vector<std::uint32_t> triangle_material;
    // The MTL file's materials (Ka, Kd, Ks, Ns, Ke mapped onto GL's), in the file's order.
    // Empty: the object's scene material applies to every triangle.
    std::vector<Material> materials;
    std::vector<std::string> material_names;  // parallel to materials
};

}  // namespace phongcl
