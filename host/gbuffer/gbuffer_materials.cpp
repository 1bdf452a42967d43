// Stage 3, the G-buffer: the materials a saved G-buffer's indices mean, for the scene that shades it.
#include "gbuffer/gbuffer_materials.h"

#include "errors.h"
#include "scene/json_fields.h"

#include <algorithm>

namespace phongcl {
namespace {

std::string pixel_name(const GBuffer& gbuffer, std::size_t i) {
    return "pixel (" + std::to_string(i % std::size_t(gbuffer.width)) + ", " +
           std::to_string(i / std::size_t(gbuffer.width)) + ")";
}

// Every name `name` could have meant: the scene's named materials and its table's names.
std::vector<std::string> known_names(const Scene& scene, const MaterialTable& table) {
    std::vector<std::string> names = table.names;
    for (const std::string& n : scene.material_names)
        if (!n.empty() && std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    return names;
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

    MaterialTable table;
    std::vector<bool> found(material_names.size());
    for (std::size_t k = 0; k < material_names.size(); ++k) {
        const Material* material = material_for_name(scene, scene_table, material_names[k]);
        found[k] = material != nullptr;
        table.materials.push_back(material ? *material : Material{});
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
        const std::string suggestion = closest_name(material_names[k], known_names(scene, scene_table));
        if (!suggestion.empty()) reason += " (did you mean " + suggestion + "?)";
        throw InputError(gbuffer_file, pixel_name(gbuffer, i), reason);
    }
    return table;
}

}  // namespace phongcl
