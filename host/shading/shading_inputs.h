// Stage 4, shading: everything the lighting equation needs besides the G-buffer, in eye space.
//
// Both the OpenCL kernels and the scalar reference shade from this one description, so a
// difference between them is a difference in arithmetic, never in setup.
#pragma once

#include "geometry/mesh.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <vector>

namespace phongcl {

struct ShadingInputs {
    // Lights in eye space: positions and spot directions multiplied by view_from_world
    // (directions by its upper 3x3, then normalized). Colors and coefficients unchanged.
    std::vector<Light> lights;
    // The material table the G-buffer's material indices point into, with each object's
    // color-material substitution already applied (one entry per distinct material/color).
    std::vector<Material> materials;
    LightModel light_model;
    std::optional<DepthCue> depth_cue;
    glm::vec3 background{0.0f};
    // Eye-space distances of the near and far planes: depth cueing's z0 = 1 at near, 0 at far.
    float near = 0.1f;
    float far = 100.0f;
};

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

// Moves the scene's lights into eye space and gathers the rest of what shading needs.
ShadingInputs make_shading_inputs(const Scene& scene, const glm::mat4& view_from_world,
                                  const MaterialTable& table);

}  // namespace phongcl
