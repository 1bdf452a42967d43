// Stage 2, geometry: every object's mesh, in its own coordinates, ready to be transformed.
#pragma once

#include "scene/mesh.h"
#include "scene/obj_loader.h"
#include "scene/scene.h"

#include <filesystem>
#include <functional>
#include <vector>

namespace phongcl {

// The segments of the sphere scene.objects[index]: its tessellation, or the view's choice
// (sphere_segments_for_view), which changes with the camera.
int sphere_segments_of(const Scene& scene, std::size_t index);

using MeshFileLoader = std::function<Mesh(const std::filesystem::path&)>;

// One Mesh per scene object, parallel to scene.objects:
// - "sphere": make_sphere with Object::tessellation segments when given (3..1024), else
//   sphere_segments_for_view for the scene's camera and image;
// - "plane", "box": make_plane / make_box with Object::tessellation subdivisions per side
//   (1..1024, default 1: more only where per-vertex lighting needs vertices to light);
// - anything else: `load_mesh(object.mesh_path)`, each file read once per crease angle, with
//   vertex normals computed (compute_vertex_normals with Object::crease_angle_degrees) where
//   the file has none.
// Throws InputError naming the scene file and `objects[i].tessellation` for a level out of range.
std::vector<Mesh> build_scene_meshes(const Scene& scene, const MeshFileLoader& load_mesh);

// The same, reading OBJ files with load_obj.
inline std::vector<Mesh> build_scene_meshes(const Scene& scene) {
    return build_scene_meshes(scene, [](const std::filesystem::path& path) { return load_obj(path); });
}

}  // namespace phongcl
