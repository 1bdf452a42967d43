// Stage 2, geometry: the modeling, viewing and projection transforms, as OpenGL defines them.
#include "geometry/transforms.h"

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <string>

namespace phongcl {

glm::mat4 world_from_object(const Transform& transform) {
    const glm::mat4 identity(1.0f);
    const glm::vec3 r = glm::radians(transform.rotate_degrees);
    const glm::mat4 translate = glm::translate(identity, transform.translate);
    const glm::mat4 rotate_x = glm::rotate(identity, r.x, glm::vec3(1.0f, 0.0f, 0.0f));
    const glm::mat4 rotate_y = glm::rotate(identity, r.y, glm::vec3(0.0f, 1.0f, 0.0f));
    const glm::mat4 rotate_z = glm::rotate(identity, r.z, glm::vec3(0.0f, 0.0f, 1.0f));
    const glm::mat4 scale = glm::scale(identity, transform.scale);
    return translate * rotate_z * rotate_y * rotate_x * scale;
}

glm::mat3 normal_view_from_object(const glm::mat4& view_from_object) {
    return glm::inverseTranspose(glm::mat3(view_from_object));
}

bool is_mirroring(const glm::mat4& transform) {
    return glm::determinant(glm::mat3(transform)) < 0.0f;
}

CameraTransforms camera_transforms(const Scene& scene) {
    const Camera& camera = scene.camera;
    const std::string file = scene.source.string();
    auto reject = [&](const std::string& key, const std::string& reason) {
        throw InputError(file, "camera." + key, reason);
    };
    const glm::vec3 forward = camera.target - camera.eye;
    if (glm::length(forward) == 0.0f) reject("target", "equals the eye: no view direction");
    if (glm::length(glm::cross(forward, camera.up)) <= 1e-6f * glm::length(forward) * glm::length(camera.up))
        reject("up", "is zero or parallel to the view direction");
    if (camera.ortho) {
        const glm::vec4& b = *camera.ortho;
        if (!(b.y != b.x) || !(b.w != b.z)) reject("ortho", "left equals right or bottom equals top");
        if (!(camera.far != camera.near)) reject("far", "equals near");
    } else {
        if (!(camera.near > 0.0f)) reject("near", "must be > 0 for a perspective camera");
        if (!(camera.far > camera.near)) reject("far", "must be greater than near");
        if (!(camera.fovy > 0.0f && camera.fovy < 180.0f)) reject("fovy", "must lie in (0, 180) degrees");
    }
    if (scene.image.width <= 0 || scene.image.height <= 0)
        throw InputError(file, "image", "width and height must be positive");

    CameraTransforms out;
    out.view_from_world = view_from_world(camera);
    out.clip_from_view = clip_from_view(camera, float(scene.image.width) / float(scene.image.height));
    out.near = camera.near;
    out.far = camera.far;
    out.orthographic = camera.ortho.has_value();
    return out;
}

}  // namespace phongcl
