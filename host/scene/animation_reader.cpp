// Stage 1, the scene: the `animation` key, each key validated as the value it animates is.
#include "scene/animation_reader.h"

#include "kernels/phongcl_shared.h"
#include "scene/animation.h"
#include "scene/camera_matrices.h"

#include <glm/geometric.hpp>

#include <cmath>

namespace phongcl {

namespace {

// A key's time: in [0, 1] and later than the key before it, so that every time of the
// sequence falls in exactly one segment between two keys.
float read_time(const Json& key, const std::string& key_path, const JsonFields& fields, const float* previous) {
    const Json* time = find_member(key, "time");
    if (!time) fields.fail(member_path(key_path, "time"), "missing: every key needs a time in [0, 1]");
    const float t = fields.number_in(*time, member_path(key_path, "time"), 0.0f, 1.0f);
    if (previous && !(t > *previous))
        fields.fail(member_path(key_path, "time"), "must be later than the key before it (" +
                                                       format_number(*previous) + "), got " + format_number(t));
    return t;
}

std::vector<CameraKey> read_camera_keys(const Json& node, const std::string& path, const Scene& scene,
                                        const JsonFields& fields, const CameraCheck& check_camera) {
    fields.expect_array(node, path);
    if (node.empty()) fields.fail(path, "needs at least one key (or leave the key out)");
    std::vector<CameraKey> keys;
    for (std::size_t i = 0; i < node.size(); ++i) {
        const Json& key_node = node[i];
        const std::string key_path = element_path(path, i);
        fields.expect_object(key_node, key_path, {"time", "eye", "target", "up", "fovy"});
        CameraKey key;
        key.time = read_time(key_node, key_path, fields, keys.empty() ? nullptr : &keys.back().time);
        Camera camera = scene.camera;
        if (auto* v = find_member(key_node, "eye")) camera.eye = fields.vec3(*v, member_path(key_path, "eye"));
        if (auto* v = find_member(key_node, "target")) camera.target = fields.vec3(*v, member_path(key_path, "target"));
        if (auto* v = find_member(key_node, "up")) camera.up = fields.vec3(*v, member_path(key_path, "up"));
        if (auto* v = find_member(key_node, "fovy")) {
            if (scene.camera.ortho)
                fields.fail(member_path(key_path, "fovy"), "the camera is orthographic (camera.ortho): it has no fovy");
            camera.fovy = fields.number(*v, member_path(key_path, "fovy"));
            if (!(camera.fovy > 0.0f && camera.fovy < 180.0f))
                fields.fail(member_path(key_path, "fovy"),
                            "must be in (0, 180) degrees, got " + format_number(camera.fovy));
        }
        check_camera(camera, key_node, key_path);
        key.eye = camera.eye;
        key.target = camera.target;
        key.up = camera.up;
        key.fovy = camera.fovy;
        keys.push_back(key);
    }
    return keys;
}

LightTrack read_light_track(const Json& node, const std::string& path, const Scene& scene, const JsonFields& fields,
                            const std::vector<CameraKey>& camera_keys) {
    fields.expect_object(node, path, {"light", "keys"});
    const Json* light = find_member(node, "light");
    if (!light) fields.fail(member_path(path, "light"), "missing: the index of the light in `lights` the keys move");
    if (scene.lights.empty()) fields.fail(member_path(path, "light"), "the scene has no lights to animate");
    LightTrack track;
    track.light = std::size_t(fields.integer_in(*light, member_path(path, "light"), 0, int(scene.lights.size()) - 1));
    const Light& animated = scene.lights[track.light];
    const std::string keys_path = member_path(path, "keys");
    const Json* keys = find_member(node, "keys");
    if (!keys) fields.fail(keys_path, "missing: the light's keys, each a time and a position");
    fields.expect_array(*keys, keys_path);
    if (keys->empty()) fields.fail(keys_path, "needs at least one key");
    for (std::size_t i = 0; i < keys->size(); ++i) {
        const Json& key_node = (*keys)[i];
        const std::string key_path = element_path(keys_path, i);
        fields.expect_object(key_node, key_path, {"time", "position"});
        LightKey key;
        key.time = read_time(key_node, key_path, fields, track.keys.empty() ? nullptr : &track.keys.back().time);
        const std::string position_path = member_path(key_path, "position");
        const Json* position = find_member(key_node, "position");
        if (!position) fields.fail(position_path, "missing: the light's position [x, y, z, w] at this time");
        key.position = fields.vec4(*position, position_path);
        // Between a direction and a point there is nothing to interpolate.
        if (key.position.w != animated.position.w)
            fields.fail(element_path(position_path, 3),
                        "must be the light's own w (" + format_number(animated.position.w) + ", " +
                            (animated.is_directional() ? "directional" : "positional") + "), got " +
                            format_number(key.position.w));
        if (key.position.w == 0.0f && glm::length(glm::vec3(key.position)) == 0.0f)
            fields.fail(position_path, "a directional light (w = 0) needs a non-zero direction");
        // Shading's rule for a positional light (shading_inputs.cpp: the kernels square eye-space
        // distances in float), held here against the camera at the key's own time, where the
        // frame takes the key exactly; between keys, and under --orbit, each frame checks it.
        if (key.position.w == 1.0f) {
            const Camera camera = camera_at(scene.camera, camera_keys, key.time);
            const glm::dvec3 eye_space(view_from_world_double(camera) * glm::dvec4(key.position));
            const glm::dvec3 a = glm::abs(eye_space);
            if (!(a.x <= PHONGCL_POSITION_MAX && a.y <= PHONGCL_POSITION_MAX && a.z <= PHONGCL_POSITION_MAX))
                fields.fail(position_path, "a positional light must lie within 2^60 of the eye; at this key's time (" +
                                               format_number(key.time) + ") it lies " +
                                               format_magnitude(glm::length(eye_space)) + " from it");
        }
        track.keys.push_back(key);
    }
    return track;
}

}  // namespace

Animation read_animation(const Json& node, const std::string& path, const Scene& scene, const JsonFields& fields,
                         const CameraCheck& check_camera) {
    fields.expect_object(node, path, {"camera", "lights"});
    Animation animation;
    if (auto* v = find_member(node, "camera"))
        animation.camera = read_camera_keys(*v, member_path(path, "camera"), scene, fields, check_camera);
    if (auto* v = find_member(node, "lights")) {
        const std::string lights_path = member_path(path, "lights");
        fields.expect_array(*v, lights_path);
        for (std::size_t i = 0; i < v->size(); ++i) {
            const std::string track_path = element_path(lights_path, i);
            LightTrack track = read_light_track((*v)[i], track_path, scene, fields, animation.camera);
            for (const LightTrack& earlier : animation.lights)
                if (earlier.light == track.light)
                    fields.fail(member_path(track_path, "light"),
                                "light " + std::to_string(track.light) + " already has keys (one track per light)");
            animation.lights.push_back(std::move(track));
        }
    }
    return animation;
}

}  // namespace phongcl
