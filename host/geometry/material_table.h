// Stage 2, geometry: the material table the G-buffer's material indices point into.
//
// A geometry step because the rasterizer writes these indices; shading only reads the table.
#pragma once

#include "scene/mesh.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace phongcl {

// The material table the G-buffer indexes. object_materials[i][j] is the table index of
// material j of object i's mesh (Mesh::materials), or object_materials[i][0] for a mesh with
// no materials of its own, where the object's scene material applies; object_back_materials
// is the same for the object's kept back faces under two-sided lighting.
//
// Every entry has a name, which a G-buffer file stores so that its indices mean the same
// materials to whoever shades it (gbuffer/gbuffer_materials.h): a scene material used as it is keeps
// its own name; one made for a single object is named after it: "objects[2].material" (an
// inline material, a named one the object's color changes, or GL's default),
// "objects[2].backMaterial", "objects[2].mtl[1]" (material 1 of the object's OBJ file).
// Entries with the same name are one entry, and no others are merged: two scene materials
// with the same coefficients stay two names.
struct MaterialTable {
    std::vector<Material> materials;
    std::vector<std::string> names;                                 // parallel to materials
    std::vector<std::vector<std::uint32_t>> object_materials;       // parallel to Scene::objects
    std::vector<std::vector<std::uint32_t>> object_back_materials;  // parallel to object_materials
};

// Applies glColorMaterial: the object's color replaces the colors its mode names.
Material apply_color_material(const Material& material, const glm::vec3& color, ColorMaterialMode mode);

// One entry per distinct name of a material the objects use after color material is applied,
// in object order (each object's front materials, then its back material). An object's
// "material" key, when given, overrides its mesh's MTL materials; its "backMaterial", when
// given, lights all its back faces. `meshes` is parallel to scene.objects.
MaterialTable build_material_table(const Scene& scene, const std::vector<Mesh>& meshes);

}  // namespace phongcl
