// Stage 2, geometry: the material table the G-buffer indexes, one entry per distinct material.
#include "geometry/material_table.h"

#include "errors.h"

#include <string>

namespace phongcl {

namespace {

bool same_material(const Material& a, const Material& b) {
    return a.ambient == b.ambient && a.diffuse == b.diffuse && a.specular == b.specular &&
           a.emission == b.emission && a.shininess == b.shininess;
}

// The index of `material` in `table`, appending it when no equal entry exists yet. Tables
// hold a handful of materials, so a linear search is the clearest choice.
std::uint32_t intern(std::vector<Material>& table, const Material& material) {
    for (std::size_t i = 0; i < table.size(); ++i)
        if (same_material(table[i], material)) return std::uint32_t(i);
    table.push_back(material);
    return std::uint32_t(table.size() - 1);
}

}  // namespace

Material apply_color_material(const Material& material, const glm::vec3& color, ColorMaterialMode mode) {
    Material out = material;
    switch (mode) {
        case ColorMaterialMode::ambient_and_diffuse:
            out.ambient = color;
            out.diffuse = color;
            break;
        case ColorMaterialMode::diffuse: out.diffuse = color; break;
        case ColorMaterialMode::ambient: out.ambient = color; break;
        case ColorMaterialMode::specular: out.specular = color; break;
        case ColorMaterialMode::emission: out.emission = color; break;
    }
    return out;
}

MaterialTable build_material_table(const Scene& scene, const std::vector<Mesh>& meshes) {
    if (meshes.size() != scene.objects.size())
        throw InternalError("build_material_table: one mesh per scene object is required");
    MaterialTable table;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& object = scene.objects[i];
        const Mesh& mesh = meshes[i];
        auto colored = [&object](const Material& m) {
            return object.color ? apply_color_material(m, *object.color, object.color_material) : m;
        };
        std::vector<std::uint32_t> indices;
        if (object.material || mesh.materials.empty()) {
            const Material base = object.material ? scene.materials.at(std::size_t(*object.material)) : Material{};
            // Every MTL slot of the mesh maps to the one overriding material, so a rasterizer
            // may index object_materials[i] by the triangle's own material without a special case.
            const std::uint32_t index = intern(table.materials, colored(base));
            indices.assign(mesh.materials.empty() ? 1 : mesh.materials.size(), index);
        } else {
            for (const Material& m : mesh.materials) indices.push_back(intern(table.materials, colored(m)));
        }
        table.object_materials.push_back(std::move(indices));
    }
    return table;
}

}  // namespace phongcl
