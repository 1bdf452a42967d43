// Stage 1, the scene: what a scene file describes, with OpenGL's fixed-function defaults.
//
// Every field carries the default that glMaterial/glLight/glLightModel give it, so a scene
// file states only what differs. Positions and directions are in world space here; the
// shading stage moves lights into eye space (see shading/shading_inputs.h).
#pragma once

#include "errors.h"

#include <glm/glm.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace phongcl {

// glMaterial defaults (OpenGL 2.1 spec, table 6.10).
struct Material {
    glm::vec3 ambient{0.2f, 0.2f, 0.2f};
    glm::vec3 diffuse{0.8f, 0.8f, 0.8f};
    glm::vec3 specular{0.0f, 0.0f, 0.0f};
    glm::vec3 emission{0.0f, 0.0f, 0.0f};
    float shininess = 0.0f;  // Phong exponent q; GL caps it at 128, we allow up to kMaxShininess
};

// The largest shininess a scene may ask for. The lecture notes that practice goes to a few
// hundred; 1000 leaves headroom while keeping max(R·V,0)^q well defined in float.
inline constexpr float kMaxShininess = 1000.0f;

// How the names of materials made for one object begin (geometry/material_table.h); a scene's
// own material names may not, so that a name in a G-buffer file means one material.
inline constexpr const char* kObjectMaterialPrefix = "objects[";

// glLight defaults for GL_LIGHT0 (diffuse and specular white), which is what a scene that
// names a light expects: a light with no colors given should light the scene.
struct Light {
    glm::vec3 ambient{0.0f, 0.0f, 0.0f};
    glm::vec3 diffuse{1.0f, 1.0f, 1.0f};
    glm::vec3 specular{1.0f, 1.0f, 1.0f};
    glm::vec4 position{0.0f, 0.0f, 1.0f, 0.0f};  // world space; w = 0 directional (toward the light), 1 positional
    glm::vec3 spot_direction{0.0f, 0.0f, -1.0f};  // world space
    float spot_exponent = 0.0f;                   // [0, 128]
    float spot_cutoff = 180.0f;                   // degrees: [0, 90] or exactly 180 (no spot)
    float constant_attenuation = 1.0f;
    float linear_attenuation = 0.0f;
    float quadratic_attenuation = 0.0f;

    bool is_directional() const { return position.w == 0.0f; }
    bool is_spot() const { return spot_cutoff != 180.0f; }
};

enum class SpecularModel { phong, blinn };

struct LightModel {
    glm::vec3 ambient{0.2f, 0.2f, 0.2f};  // the global ambient A
    // Off, as OpenGL's default: V is then (0,0,1) in eye space, which costs nothing per pixel
    // and is what fixed-function programs were tuned against.
    bool local_viewer = false;
    SpecularModel specular_model = SpecularModel::phong;
    // GL_LIGHT_MODEL_TWO_SIDE: a kept back face is lit with its flipped normal.
    bool two_side = true;
};

// The lecture's atmospheric attenuation: C' = s0·C + (1−s0)·C_atm,
// s0 = sb + (z0−zb)(sf−sb)/(zf−zb), held to [sb, sf]; z0 = 1 at the near plane, 0 at the far.
struct DepthCue {
    float zf = 1.0f;
    float zb = 0.0f;
    float sf = 1.0f;
    float sb = 0.0f;
    glm::vec3 color{0.0f, 0.0f, 0.0f};
};

struct Camera {
    glm::vec3 eye{0.0f, 0.0f, 5.0f};
    glm::vec3 target{0.0f, 0.0f, 0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovy = 45.0f;  // degrees, perspective only
    float near = 0.1f;
    float far = 100.0f;
    // Present for an orthographic camera: left, right, bottom, top in eye space.
    std::optional<glm::vec4> ortho;
};

struct ImageSettings {
    int width = 640;
    int height = 480;
    glm::vec3 background{0.0f, 0.0f, 0.0f};
};

// glColorMaterial: which material colors the per-object color replaces.
enum class ColorMaterialMode { ambient_and_diffuse, diffuse, ambient, specular, emission };

// The modeling transform, applied as M = T · Rz · Ry · Rx · S: scale first, then rotate
// about x, y, z (degrees), then translate.
struct Transform {
    glm::vec3 translate{0.0f};
    glm::vec3 rotate_degrees{0.0f};
    glm::vec3 scale{1.0f};
};

enum class CullFace { none, back, front };

struct Object {
    std::string mesh;                    // "sphere", "plane", "box", or an OBJ path as written in the file
    std::filesystem::path mesh_path;     // resolved OBJ path (empty for primitives)
    Transform transform;
    // Index into Scene::materials. Absent: the mesh's own MTL materials, else GL's defaults.
    std::optional<int> material;
    // glMaterial(GL_BACK): what a kept back face is lit with under two-sided lighting. Absent:
    // the front material (`material`, or the mesh's own) lights both faces.
    std::optional<int> back_material;
    std::optional<glm::vec3> color;      // glColorMaterial's color, when given
    ColorMaterialMode color_material = ColorMaterialMode::ambient_and_diffuse;
    CullFace cull = CullFace::back;      // closed meshes lose nothing by culling back faces
    std::optional<int> tessellation;     // forces a primitive's subdivision level
    float crease_angle_degrees = 180.0f; // normals split across edges sharper than this; 180 = smooth
};

// One key of the camera's path through a sequence: where it is at `time`, 0 the sequence's
// first frame and 1 its last. A key that leaves a value out takes the scene camera's.
struct CameraKey {
    float time = 0.0f;
    glm::vec3 eye{0.0f, 0.0f, 5.0f};
    glm::vec3 target{0.0f, 0.0f, 0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovy = 45.0f;
};

// One key of a light's path: its position (w as the light's own) at `time`.
struct LightKey {
    float time = 0.0f;
    glm::vec4 position{0.0f, 0.0f, 1.0f, 0.0f};
};

struct LightTrack {
    std::size_t light = 0;  // index into Scene::lights
    std::vector<LightKey> keys;  // times strictly increasing, in [0, 1]
};

// What changes over a sequence (`phongcl render --frames`); see scene/animation.h. Empty for
// a still scene, and a single render ignores it.
struct Animation {
    std::vector<CameraKey> camera;  // times strictly increasing, in [0, 1]
    std::vector<LightTrack> lights; // at most one track per light

    bool empty() const { return camera.empty() && lights.empty(); }
};

struct Scene {
    std::filesystem::path source;  // the file it came from, for messages
    ImageSettings image;
    Camera camera;
    LightModel light_model;
    std::optional<DepthCue> depth_cue;
    std::vector<Material> materials;        // named ones first, then inline ones, in file order
    std::vector<std::string> material_names;  // parallel to materials ("" for inline)
    std::vector<Light> lights;
    std::vector<Object> objects;
    Animation animation;
};

// Reads and validates a scene file. Throws InputError naming the file, the JSON path of the
// offending key and the reason.
Scene load_scene(const std::filesystem::path& path);

// Parses a scene from text; `source` names it in messages and anchors relative mesh paths.
Scene parse_scene(const std::string& json_text, const std::filesystem::path& source);

}  // namespace phongcl
