// Stage 2, geometry: the material table the G-buffer indexes, one entry per material name.
#include "geometry/material_table.h"

#include "errors.h"

#include <string>
#include <unordered_map>

namespace phongcl {

namespace {

// The table being built: entries are found by name, so that a G-buffer's names and the table
// agree one to one (a scene may hold hundreds of thousands of objects, hence the map).
struct TableBuilder {
    MaterialTable& table;
    std::unordered_map<std::string, std::uint32_t> index_of_name;
    std::unordered_map<int, std::uint32_t> index_of_scene_material;  // as the scene defines it (no color)

    std::uint32_t intern(const std::string& name, const Material& material) {
        const auto [it, added] = index_of_name.emplace(name, std::uint32_t(table.names.size()));
        if (added) {
            table.materials.push_back(material);
            table.names.push_back(name);
        }
        return it->second;
    }
};

std::string object_key(std::size_t object, const std::string& key) {
    return kObjectMaterialPrefix + std::to_string(object) + "]." + key;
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
    TableBuilder builder{table, {}, {}};
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& object = scene.objects[i];
        const Mesh& mesh = meshes[i];
        // A scene material keeps its name only as the scene defines it: the object's color
        // makes another material, which is this object's own.
        auto scene_material = [&](int index, const char* key) {
            const Material& m = scene.materials.at(std::size_t(index));
            if (object.color) return builder.intern(object_key(i, key), apply_color_material(m, *object.color, object.color_material));
            // An unnamed one (inline; or a scene built in code, whose names may be missing) is
            // named after the first object that uses it, and shared by the others.
            const std::size_t at = std::size_t(index);
            const bool named = at < scene.material_names.size() && !scene.material_names[at].empty();
            const auto [it, first] = builder.index_of_scene_material.emplace(index, 0u);
            if (first) it->second = builder.intern(named ? scene.material_names[at] : object_key(i, key), m);
            return it->second;
        };
        auto colored = [&object](const Material& m) {
            return object.color ? apply_color_material(m, *object.color, object.color_material) : m;
        };
        std::vector<std::uint32_t> indices;
        // Every MTL slot of the mesh maps to the one overriding material, so a rasterizer
        // may index object_materials[i] by the triangle's own material without a special case.
        const std::size_t slots = mesh.materials.empty() ? 1 : mesh.materials.size();
        if (object.material) {
            indices.assign(slots, scene_material(*object.material, "material"));
        } else if (mesh.materials.empty()) {
            indices.assign(slots, builder.intern(object_key(i, "material"), colored(Material{})));
        } else {
            for (std::size_t j = 0; j < mesh.materials.size(); ++j)
                indices.push_back(builder.intern(object_key(i, "mtl[" + std::to_string(j) + "]"), colored(mesh.materials[j])));
        }
        // glColorMaterial's face is GL_FRONT_AND_BACK by default: the color replaces the same
        // colors of the back material.
        std::vector<std::uint32_t> back_indices =
            object.back_material ? std::vector<std::uint32_t>(slots, scene_material(*object.back_material, "backMaterial"))
                                 : indices;
        table.object_materials.push_back(std::move(indices));
        table.object_back_materials.push_back(std::move(back_indices));
    }
    return table;
}

}  // namespace phongcl
