// Stage 4, shading: moving the lights into eye space and gathering what else lighting needs.
#include "shading/shading_inputs.h"

#include "errors.h"
#include "kernels/phongcl_shared.h"

#include <cmath>
#include <string>

namespace phongcl {

namespace {

bool in_unit_interval(float x) { return x >= 0.0f && x <= 1.0f; }

bool color_in_unit_interval(const glm::vec3& c) {
    return in_unit_interval(c.r) && in_unit_interval(c.g) && in_unit_interval(c.b);
}

}  // namespace

ShadingInputs make_shading_inputs(const Scene& scene, const glm::mat4& view_from_world,
                                  const MaterialTable& table) {
    return make_shading_inputs(scene, glm::dmat4(view_from_world), table);
}

ShadingInputs make_shading_inputs(const Scene& scene, const glm::dmat4& view_from_world,
                                  const MaterialTable& table) {
    const std::string file = scene.source.string();
    const glm::dmat3 view_from_world_direction(view_from_world);
    ShadingInputs inputs;
    inputs.lights.reserve(scene.lights.size());
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        const std::string where = "lights[" + std::to_string(i) + "]";
        Light light = scene.lights[i];
        if (light.is_directional()) {
            const glm::dvec3 direction = view_from_world_direction * glm::dvec3(light.position);
            const double length = glm::length(direction);
            if (!(length > 0.0) || !std::isfinite(length))
                throw InputError(file, where + ".position", "a directional light needs a non-zero, finite direction");
            light.position = glm::vec4(glm::vec3(direction / length), 0.0f);
        } else {
            const glm::dvec4 p = view_from_world * glm::dvec4(light.position);
            light.position = glm::vec4(glm::vec3(glm::dvec3(p) / p.w), 1.0f);
            // The kernels square distances in float; PHONGCL_POSITION_MAX keeps them finite.
            const glm::vec3 a = glm::abs(glm::vec3(light.position));
            if (!(a.x <= PHONGCL_POSITION_MAX && a.y <= PHONGCL_POSITION_MAX && a.z <= PHONGCL_POSITION_MAX))
                throw InputError(file, where + ".position", "a positional light must lie within 2^60 of the eye");
        }
        const glm::dvec3 spot = view_from_world_direction * glm::dvec3(light.spot_direction);
        const double spot_length = glm::length(spot);
        if (light.is_spot() && (!(spot_length > 0.0) || !std::isfinite(spot_length)))
            throw InputError(file, where + ".spotDirection", "a spot light needs a non-zero, finite direction");
        light.spot_direction = glm::vec3(spot_length > 0.0 ? spot / spot_length : spot);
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
