// Test and benchmark support: a minimal OBJ reader (v and f lines only), so the geometry stage
// is tested on the repository's meshes independently of the scene stage's loader.
#pragma once

#include "scene/mesh.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace phongcl::testing {

// Positions and triangles (polygons as fans); no normals, no materials.
inline Mesh read_obj_positions(const std::string& path) {
    std::ifstream file(path);
    if (!file) throw std::runtime_error(path + ": cannot open");
    Mesh mesh;
    std::string line;
    while (std::getline(file, line)) {
        std::istringstream in(line);
        std::string tag;
        in >> tag;
        if (tag == "v") {
            glm::vec3 p;
            in >> p.x >> p.y >> p.z;
            mesh.positions.push_back(p);
        } else if (tag == "f") {
            std::vector<std::uint32_t> polygon;
            std::string corner;
            while (in >> corner) {
                const long index = std::stol(corner.substr(0, corner.find('/')));
                polygon.push_back(static_cast<std::uint32_t>(index < 0 ? long(mesh.positions.size()) + index : index - 1));
            }
            for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
                mesh.triangles.emplace_back(polygon[0], polygon[k], polygon[k + 1]);
        }
    }
    return mesh;
}

}  // namespace phongcl::testing
