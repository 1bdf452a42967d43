// Stage 1, the scene: keys interpolated to the frame's time, the orbit applied after them.
#include "scene/animation.h"

#include "errors.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>

namespace phongcl {

namespace {

// The segment of `keys` that holds `time`, and how far along it: (i, u) interpolates keys[i]
// toward keys[i + 1] by u; u = 0 at a key's own time, so a frame on a key takes the key exactly.
template <class Key>
std::pair<std::size_t, double> locate(const std::vector<Key>& keys, double time) {
    if (keys.empty()) throw InternalError("animation: locate needs at least one key");
    if (time <= keys.front().time) return {0, 0.0};
    for (std::size_t i = 0; i + 1 < keys.size(); ++i)
        if (time < keys[i + 1].time)
            return {i, (time - keys[i].time) / (double(keys[i + 1].time) - double(keys[i].time))};
    return {keys.size() - 1, 0.0};
}

// a + (b − a)·u in double, rounded once to float: exactly a at u = 0.
float lerp(float a, float b, double u) { return float(double(a) + (double(b) - double(a)) * u); }

glm::vec3 lerp(const glm::vec3& a, const glm::vec3& b, double u) {
    return {lerp(a.x, b.x, u), lerp(a.y, b.y, u), lerp(a.z, b.z, u)};
}

glm::vec4 lerp(const glm::vec4& a, const glm::vec4& b, double u) {
    return {lerp(a.x, b.x, u), lerp(a.y, b.y, u), lerp(a.z, b.z, u), lerp(a.w, b.w, u)};
}

template <class Key>
const Key& next_key(const std::vector<Key>& keys, std::size_t i) {
    return keys[std::min(i + 1, keys.size() - 1)];
}

}  // namespace

double frame_time(int frame, int frames) { return frames > 1 ? double(frame) / double(frames - 1) : 0.0; }

double orbit_angle(int frame, int frames, double degrees) { return degrees * double(frame) / double(frames); }

Camera camera_at(const Scene& scene, double time) { return camera_at(scene.camera, scene.animation.camera, time); }

Camera camera_at(const Camera& scene_camera, const std::vector<CameraKey>& keys, double time) {
    Camera camera = scene_camera;
    if (keys.empty()) return camera;
    const auto [i, u] = locate(keys, time);
    const CameraKey& a = keys[i];
    const CameraKey& b = next_key(keys, i);
    camera.eye = lerp(a.eye, b.eye, u);
    camera.target = lerp(a.target, b.target, u);
    camera.up = lerp(a.up, b.up, u);
    camera.fovy = lerp(a.fovy, b.fovy, u);
    return camera;
}

Camera orbit_camera(const Camera& camera, double degrees) {
    if (degrees == 0.0) return camera;
    // In double, rounded once: a float rotation matrix would add its own rounding to every frame.
    const glm::dmat4 turn = glm::rotate(glm::dmat4(1.0), glm::radians(degrees), glm::normalize(glm::dvec3(camera.up)));
    const glm::dvec3 offset = glm::dvec3(camera.eye) - glm::dvec3(camera.target);
    Camera turned = camera;
    turned.eye = glm::vec3(glm::dvec3(camera.target) + glm::dvec3(turn * glm::dvec4(offset, 0.0)));
    return turned;
}

std::string keys_at(const std::vector<LightKey>& keys, double time) {
    const auto [i, u] = locate(keys, time);
    const std::string first = "keys[" + std::to_string(i) + "]";
    return u > 0.0 ? first + " and keys[" + std::to_string(i + 1) + "]" : first;
}

glm::vec4 light_position_at(const Scene& scene, std::size_t light, double time) {
    for (const LightTrack& track : scene.animation.lights) {
        if (track.light != light) continue;
        const auto [i, u] = locate(track.keys, time);
        return lerp(track.keys[i].position, next_key(track.keys, i).position, u);
    }
    return scene.lights.at(light).position;
}

Scene scene_at_frame(const Scene& scene, int frame, int frames, std::optional<double> orbit_degrees) {
    const double time = frame_time(frame, frames);
    Scene still = scene;
    still.camera = camera_at(scene, time);
    if (orbit_degrees) still.camera = orbit_camera(still.camera, orbit_angle(frame, frames, *orbit_degrees));
    for (std::size_t i = 0; i < still.lights.size(); ++i) still.lights[i].position = light_position_at(scene, i, time);
    still.animation = Animation{};
    return still;
}

}  // namespace phongcl
