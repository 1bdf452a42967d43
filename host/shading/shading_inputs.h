// Stage 4, shading: everything the lighting equation needs besides the G-buffer, in eye space.
//
// Both the OpenCL kernels and the scalar reference shade from this one description, so a
// difference between them is a difference in arithmetic, never in setup.
#pragma once

#include "geometry/material_table.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <vector>

namespace phongcl {

struct ShadingInputs {
    // Lights in eye space: positions and spot directions multiplied by view_from_world
    // (directions by its upper 3x3, then normalized). Colors and coefficients unchanged.
    std::vector<Light> lights;
    // The material table the G-buffer's material indices point into, with each object's
    // color-material substitution already applied (one entry per material name, see MaterialTable).
    std::vector<Material> materials;
    LightModel light_model;
    std::optional<DepthCue> depth_cue;
    glm::vec3 background{0.0f};
    // Eye-space distances of the near and far planes: depth cueing's z0 = 1 at near, 0 at far.
    float near = 0.1f;
    float far = 100.0f;
};

// Moves the scene's lights into eye space and gathers the rest of what shading needs. The
// double matrix (view_from_world_double) keeps a light of a scene far from the world's origin
// where the geometry stage puts its surfaces; the float one is a saved G-buffer's camera.
ShadingInputs make_shading_inputs(const Scene& scene, const glm::dmat4& view_from_world,
                                  const MaterialTable& table);
ShadingInputs make_shading_inputs(const Scene& scene, const glm::mat4& view_from_world,
                                  const MaterialTable& table);

}  // namespace phongcl
