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

// gluPerspective(fovy, aspect, near, far), or glOrtho(left, right, bottom, top, near, far) when
// the camera has ortho bounds. aspect = width / height of the image.
glm::mat4 clip_from_view(const Camera& camera, float aspect);

}  // namespace phongcl
