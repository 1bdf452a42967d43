// Stage 2, geometry: every object's mesh, in its own coordinates, ready to be transformed.
#include "geometry/scene_meshes.h"

#include "geometry/primitives.h"
#include "geometry/sphere_tessellation.h"
#include "geometry/vertex_normals.h"
#include "input_file.h"
#include "scene/json_fields.h"

#include <algorithm>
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

// The most triangles a scene's meshes may have together, and what each holds on its way
// through the pipeline (measured: a box at tessellation 512, 3.1 million triangles, peaks at
// 294 MB).
constexpr double kMaxSceneTriangles = double(1u << 25);
constexpr double kBytesPerTriangle = 96.0;

// Adds one object's triangles to the scene's total, refusing it (before its mesh is built)
// when the total would pass the limit or the machine's memory.
void count_triangles(const Scene& scene, std::size_t index, double triangles, double& total) {
    total += triangles;
    const Object& object = scene.objects[index];
    const std::string where =
        "objects[" + std::to_string(index) + "]." + (object.tessellation ? "tessellation" : "mesh");
    const std::string what = "the scene's objects up to this one, " + format_number(total) + " triangles,";
    if (total > kMaxSceneTriangles)
        throw InputError(scene.source.string(), where,
                         what + " pass the limit of " + format_number(kMaxSceneTriangles) + " triangles (about " +
                             format_bytes(kMaxSceneTriangles * kBytesPerTriangle) + "); they would need about " +
                             format_bytes(total * kBytesPerTriangle));
    require_memory(scene.source.string(), where, what, total * kBytesPerTriangle);
}

double grid_triangles(int subdivisions) { return 2.0 * double(subdivisions) * double(subdivisions); }

}  // namespace

int sphere_segments_of(const Scene& scene, std::size_t index) {
    const Object& object = scene.objects[index];
    return std::clamp(object.tessellation ? checked_level(scene, index, kMinSphereSegments, kMaxSphereSegments)
                                          : sphere_segments_for_view(scene.camera, scene.image.width,
                                                                     scene.image.height, object.transform),
                      kMinSphereSegments, kMaxSphereSegments);
}

std::vector<Mesh> build_scene_meshes(const Scene& scene, const MeshFileLoader& load_mesh) {
    std::vector<Mesh> meshes;
    meshes.reserve(scene.objects.size());
    std::map<std::pair<std::filesystem::path, float>, Mesh> loaded;
    double triangles = 0.0;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& object = scene.objects[i];
        if (object.mesh == "sphere") {
            const int segments = sphere_segments_of(scene, i);
            count_triangles(scene, i, 2.0 * segments * std::max(2, segments / 2), triangles);
            meshes.push_back(make_sphere(segments));
        } else if (object.mesh == "plane") {
            const int level = object.tessellation ? checked_level(scene, i, 1, kMaxPlaneSubdivisions) : 1;
            count_triangles(scene, i, grid_triangles(level), triangles);
            meshes.push_back(make_plane(level));
        } else if (object.mesh == "box") {
            const int level = object.tessellation ? checked_level(scene, i, 1, kMaxPlaneSubdivisions) : 1;
            count_triangles(scene, i, 6.0 * grid_triangles(level), triangles);
            meshes.push_back(make_box(level));
        } else {
            const auto key = std::make_pair(object.mesh_path, object.crease_angle_degrees);
            auto found = loaded.find(key);
            if (found == loaded.end()) {
                Mesh mesh = load_mesh(object.mesh_path);
                if (mesh.normals.size() != mesh.positions.size())
                    compute_vertex_normals(mesh, object.crease_angle_degrees);
                found = loaded.emplace(key, std::move(mesh)).first;
            }
            count_triangles(scene, i, double(found->second.triangles.size()), triangles);
            meshes.push_back(found->second);
        }
    }
    return meshes;
}

}  // namespace phongcl
