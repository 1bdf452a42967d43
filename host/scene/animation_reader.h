// Stage 1, the scene: the `animation` key of a scene file, its camera and light keys.
#pragma once

#include "scene/json_fields.h"
#include "scene/scene.h"

#include <functional>
#include <string>

namespace phongcl {

// Checks a camera's look-at and projection, blaming the keys of `node` at `path`: the scene
// reader's own camera check, so a key is held to what the `camera` key is.
using CameraCheck = std::function<void(const Camera& camera, const Json& node, const std::string& path)>;

// Reads `animation` (at `path`) for a scene whose camera, lights and image are read already:
// camera keys take what they leave out from scene.camera; light keys must keep their light's
// kind (w). Throws InputError through `fields` naming the key and the reason.
Animation read_animation(const Json& node, const std::string& path, const Scene& scene, const JsonFields& fields,
                         const CameraCheck& check_camera);

}  // namespace phongcl
