// Stage 4, shading: gathering the material table and moving the lights into eye space.
#include "shading/shading_inputs.h"

#include "errors.h"
#include "kernels/phongcl_shared.h"

#include <cmath>
#include <stdexcept>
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

bool in_unit_interval(float x) { return x >= 0.0f && x <= 1.0f; }

bool color_in_unit_interval(const glm::vec3& c) {
    return in_unit_interval(c.r) && in_unit_interval(c.g) && in_unit_interval(c.b);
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
        throw std::invalid_argument("build_material_table: one mesh per scene object is required");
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

ShadingInputs make_shading_inputs(const Scene& scene, const glm::mat4& view_from_world,
                                  const MaterialTable& table) {
    const std::string file = scene.source.string();
    const glm::mat3 view_from_world_direction(view_from_world);
    ShadingInputs inputs;
    inputs.lights.reserve(scene.lights.size());
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        const std::string where = "lights[" + std::to_string(i) + "]";
        Light light = scene.lights[i];
        if (light.is_directional()) {
            const glm::vec3 direction = view_from_world_direction * glm::vec3(light.position);
            const float length = glm::length(direction);
            if (!(length > 0.0f) || !std::isfinite(length))
                throw InputError(file, where + ".position", "a directional light needs a non-zero, finite direction");
            light.position = glm::vec4(direction / length, 0.0f);
        } else {
            const glm::vec4 p = view_from_world * light.position;
            light.position = glm::vec4(glm::vec3(p) / p.w, 1.0f);
            // The kernels square distances in float; PHONGCL_POSITION_MAX keeps them finite.
            const glm::vec3 a = glm::abs(glm::vec3(light.position));
            if (!(a.x <= PHONGCL_POSITION_MAX && a.y <= PHONGCL_POSITION_MAX && a.z <= PHONGCL_POSITION_MAX))
                throw InputError(file, where + ".position", "a positional light must lie within 2^60 of the eye");
        }
        const glm::vec3 spot = view_from_world_direction * light.spot_direction;
        const float spot_length = glm::length(spot);
        if (light.is_spot() && (!(spot_length > 0.0f) || !std::isfinite(spot_length)))
            throw InputError(file, where + ".spotDirection", "a spot light needs a non-zero, finite direction");
        light.spot_direction = spot_length > 0.0f ? spot / spot_length : spot;
        inputs.lights.push_back(light);
    }
    inputs.materials = table.materials;
    inputs.light_model = scene.light_model;
    inputs.depth_cue = scene.depth_cue;
    inputs.background = scene.image.background;
    inputs.near = scene.camera.near;
    inputs.far = scene.camera.far;

    // What the shaders divide by or quantize must be well defined; the scene loader checks
    // ranges too, but shading states its own preconditions rather than trusting the caller.
    if (!(inputs.far > inputs.near))
        throw InputError(file, "camera.far", "must be greater than camera.near");
    if (!color_in_unit_interval(inputs.background))
        throw InputError(file, "image.background", "each channel must lie in [0, 1]");
    if (const auto& cue = inputs.depth_cue) {
        if (cue->zf == cue->zb) throw InputError(file, "depthCue.zf", "must differ from depthCue.zb");
        if (!in_unit_interval(cue->sf)) throw InputError(file, "depthCue.sf", "must lie in [0, 1]");
        if (!in_unit_interval(cue->sb)) throw InputError(file, "depthCue.sb", "must lie in [0, 1]");
        if (!color_in_unit_interval(cue->color))
            throw InputError(file, "depthCue.color", "each channel must lie in [0, 1]");
    }
    return inputs;
}

}  // namespace phongcl
