// Stage 2, geometry: every object's mesh, in its own coordinates, ready to be transformed.
#include "geometry/scene_meshes.h"

#include "geometry/primitives.h"
#include "geometry/sphere_tessellation.h"
#include "geometry/vertex_normals.h"

#include <map>
#include <string>
#include <utility>

namespace phongcl {
namespace {

int checked_level(const Scene& scene, std::size_t index, int least, int most) {
    const int level = *scene.objects[index].tessellation;
    if (level < least || level > most)
        throw InputError(scene.source.string(), "objects[" + std::to_string(index) + "].tessellation",
                         "must lie in [" + std::to_string(least) + ", " + std::to_string(most) + "] for a " +
                             scene.objects[index].mesh + ", got " + std::to_string(level));
    return level;
}

}  // namespace

std::vector<Mesh> build_scene_meshes(const Scene& scene, const MeshFileLoader& load_mesh) {
    std::vector<Mesh> meshes;
    meshes.reserve(scene.objects.size());
    std::map<std::pair<std::filesystem::path, float>, Mesh> loaded;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& object = scene.objects[i];
        if (object.mesh == "sphere") {
            const int segments = object.tessellation
                                     ? checked_level(scene, i, kMinSphereSegments, kMaxSphereSegments)
                                     : sphere_segments_for_view(scene.camera, scene.image.width,
                                                                scene.image.height, object.transform);
            meshes.push_back(make_sphere(segments));
        } else if (object.mesh == "plane") {
            meshes.push_back(make_plane(object.tessellation ? checked_level(scene, i, 1, kMaxPlaneSubdivisions) : 1));
        } else if (object.mesh == "box") {
            meshes.push_back(make_box(object.tessellation ? checked_level(scene, i, 1, kMaxPlaneSubdivisions) : 1));
        } else {
            const auto key = std::make_pair(object.mesh_path, object.crease_angle_degrees);
            auto found = loaded.find(key);
            if (found == loaded.end()) {
                Mesh mesh = load_mesh(object.mesh_path);
                if (mesh.normals.size() != mesh.positions.size())
                    compute_vertex_normals(mesh, object.crease_angle_degrees);
                found = loaded.emplace(key, std::move(mesh)).first;
            }
            meshes.push_back(found->second);
        }
    }
    return meshes;
}

}  // namespace phongcl
