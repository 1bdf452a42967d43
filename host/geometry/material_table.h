// Stage 2, geometry: the material table the G-buffer's material indices point into.
//
// A geometry step because the rasterizer writes these indices; shading only reads the table.
#pragma once

#include "scene/mesh.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace phongcl {

// The material table the G-buffer indexes. object_materials[i][j] is the table index of
// material j of object i's mesh (Mesh::materials), or object_materials[i][0] for a mesh with
// no materials of its own, where the object's scene material applies.
struct MaterialTable {
    std::vector<Material> materials;
    std::vector<std::vector<std::uint32_t>> object_materials;  // parallel to Scene::objects
};

// Applies glColorMaterial: the object's color replaces the colors its mode names.
Material apply_color_material(const Material& material, const glm::vec3& color, ColorMaterialMode mode);

// One entry per distinct material the objects use after color material is applied. An
// object's "material" key, when given, overrides its mesh's MTL materials. `meshes` is
// parallel to scene.objects.
MaterialTable build_material_table(const Scene& scene, const std::vector<Mesh>& meshes);

}  // namespace phongcl
