// Stage 1, scene: a camera's two matrices.
#include "scene/camera_matrices.h"

#include <glm/gtc/matrix_transform.hpp>

namespace phongcl {

glm::mat4 view_from_world(const Camera& camera) {
    return glm::lookAt(camera.eye, camera.target, camera.up);
}

glm::dmat4 view_from_world_double(const Camera& camera) {
    return glm::lookAt(glm::dvec3(camera.eye), glm::dvec3(camera.target), glm::dvec3(camera.up));
}

glm::mat4 clip_from_view(const Camera& camera, float aspect) {
    if (camera.ortho) {
        const glm::vec4& b = *camera.ortho;
        return glm::ortho(b.x, b.y, b.z, b.w, camera.near, camera.far);
    }
    return glm::perspective(glm::radians(camera.fovy), aspect, camera.near, camera.far);
}

}  // namespace phongcl
