// Stage 1, the scene: what a scene looks like at one frame of a sequence.
//
// A sequence of N frames runs through time 0 (its first frame) to 1 (its last): frame k is at
// k / (N − 1). Between two keys every value is interpolated linearly (eye, target, up, fovy,
// a light's position); before the first key the first holds, after the last the last. Linear
// because it stays between the keys: a spline through camera keys overshoots them, and can
// carry the eye through the target or an object that the keys keep clear of. A path that
// should curve gets more keys; a turn about the target is --orbit's.
//
// An orbit of D degrees turns the eye about the target, about the up vector, by D·k/N at
// frame k: N frames of a 360° orbit make a loop that does not repeat its first frame.
#pragma once

#include "scene/scene.h"

#include <optional>
#include <string>
#include <vector>

namespace phongcl {

// The time of frame `frame` of `frames`: k / (N − 1), 0 for a one-frame sequence.
double frame_time(int frame, int frames);

// The orbit's angle at frame `frame` of `frames`, in degrees: degrees · k / N.
double orbit_angle(int frame, int frames, double degrees);

// The scene camera with the animation's camera keys applied at `time` (the camera itself when
// there are none).
Camera camera_at(const Scene& scene, double time);
// `camera` with `keys` applied at `time`.
Camera camera_at(const Camera& camera, const std::vector<CameraKey>& keys, double time);

// The keys that make a track's value at `time`, as "keys[1] and keys[2]" between two keys or
// "keys[2]" on, before or after one: what a frame's error names.
std::string keys_at(const std::vector<LightKey>& keys, double time);

// `camera` with its eye turned about its target by `degrees` about its up vector (right-handed:
// counter-clockwise seen from the tip of up); target, up and fovy unchanged.
Camera orbit_camera(const Camera& camera, double degrees);

// Light `light`'s position at `time`: its track's keys interpolated, or its own position.
glm::vec4 light_position_at(const Scene& scene, std::size_t light, double time);

// The still scene of frame `frame` of `frames`: camera and light positions as the animation
// and the orbit put them, and no animation left. Rendering it alone gives that frame.
Scene scene_at_frame(const Scene& scene, int frame, int frames, std::optional<double> orbit_degrees);

}  // namespace phongcl
