// Stage 3, the G-buffer: the materials a saved G-buffer's indices mean, for the scene that shades it.
#include "gbuffer/gbuffer_materials.h"

#include "errors.h"
#include "scene/json_fields.h"

#include <algorithm>
#include <unordered_map>

namespace phongcl {
namespace {

std::string pixel_name(const GBuffer& gbuffer, std::size_t i) {
    return "pixel (" + std::to_string(i % std::size_t(gbuffer.width)) + ", " +
           std::to_string(i / std::size_t(gbuffer.width)) + ")";
}

// Every name a G-buffer may use for `scene`, and its material: the table's entries, then the
// scene's named materials that no object uses as they are.
std::unordered_map<std::string, const Material*> materials_by_name(const Scene& scene, const MaterialTable& table) {
    std::unordered_map<std::string, const Material*> by_name;
    for (std::size_t i = 0; i < table.names.size(); ++i) by_name.emplace(table.names[i], &table.materials[i]);
    for (std::size_t i = 0; i < scene.material_names.size(); ++i)
        if (!scene.material_names[i].empty() && i < scene.materials.size()) by_name.emplace(scene.material_names[i], &scene.materials[i]);
    return by_name;
}

}  // namespace

MaterialTable materials_for_gbuffer(const GBuffer& gbuffer, const std::vector<std::string>& material_names,
                                    const Scene& scene, const std::vector<Mesh>& meshes,
                                    const std::string& gbuffer_file) {
    const MaterialTable scene_table = build_material_table(scene, meshes);
    const std::string scene_file = scene.source.string();
    if (material_names.empty()) {
        for (std::size_t i = 0; i < gbuffer.pixel_count(); ++i)
            if (gbuffer.covered(i) && gbuffer.material[i] >= scene_table.materials.size())
                throw InputError(gbuffer_file, pixel_name(gbuffer, i),
                                 "material " + std::to_string(gbuffer.material[i]) + " is not in the material table of " +
                                     scene_file + ", which has " + std::to_string(scene_table.materials.size()) +
                                     " (the file names no materials, so its indices follow that table)");
        return scene_table;
    }

    const auto by_name = materials_by_name(scene, scene_table);
    MaterialTable table;
    std::vector<bool> found(material_names.size());
    for (std::size_t k = 0; k < material_names.size(); ++k) {
        const auto material = by_name.find(material_names[k]);
        found[k] = material != by_name.end();
        table.materials.push_back(found[k] ? *material->second : Material{});
        table.names.push_back(material_names[k]);
    }
    for (std::size_t i = 0; i < gbuffer.pixel_count(); ++i) {
        if (!gbuffer.covered(i)) continue;
        const std::uint32_t k = gbuffer.material[i];
        if (k >= material_names.size())
            throw InputError(gbuffer_file, pixel_name(gbuffer, i),
                             "material " + std::to_string(k) + " has no name: the file names " +
                                 std::to_string(material_names.size()) + " materials");
        if (found[k]) continue;
        std::string reason = "material " + std::to_string(k) + " is named \"" + material_names[k] + "\", which " +
                             scene_file + " does not define";
        std::vector<std::string> known;
        for (const auto& [name, material] : by_name) known.push_back(name);
        std::sort(known.begin(), known.end());  // the map's order is no order: keep the suggestion stable
        const std::string suggestion = closest_name(material_names[k], known);
        if (!suggestion.empty()) reason += " (did you mean " + suggestion + "?)";
        throw InputError(gbuffer_file, pixel_name(gbuffer, i), reason);
    }
    return table;
}

}  // namespace phongcl
