// Stage 1, scene: a camera's two matrices, as OpenGL defines them.
//
// They live with the Camera type rather than with the geometry stage's other transforms
// because the scene loader refuses a camera whose float matrices would not be finite, and
// the scene stage may not reach forward into geometry (tests/test_stage_layering.cpp).
#pragma once

#include "scene/scene.h"

#include <glm/glm.hpp>

namespace phongcl {

// gluLookAt: the eye at the origin, the target on −z, `up` projected to +y.
glm::mat4 view_from_world(const Camera& camera);

// The same in double. A scene far from the world's origin (1e6 units, say) has eye-space
// coordinates far smaller than its world ones; the float matrix's translation, -R·eye, is off
// by a rounding of the world's size (0.03 units at 1e6), and so is everything moved by it.
// Computed in double and composed with the modeling transform there, the eye-space result is
// as exact as float can hold it (geometry/view_geometry.cpp, shading/shading_inputs.cpp).
glm::dmat4 view_from_world_double(const Camera& camera);

// gluPerspective(fovy, aspect, near, far), or glOrtho(left, right, bottom, top, near, far) when
// the camera has ortho bounds. aspect = width / height of the image.
glm::mat4 clip_from_view(const Camera& camera, float aspect);

}  // namespace phongcl
