// Stage 2, geometry: the scene's meshes moved into eye space for one camera, ready to rasterize.
#include "geometry/view_geometry.h"

#include "errors.h"

#include <cmath>
#include <string>

namespace phongcl {
namespace {

void check_object(const Mesh& mesh, const std::vector<std::uint32_t>& materials, std::size_t index) {
    const std::string which = "object " + std::to_string(index);
    if (mesh.normals.size() != mesh.positions.size())
        throw InternalError(which + ": mesh has no normals (compute_vertex_normals first)");
    if (materials.empty()) throw InternalError(which + ": empty row in the material table");
    if (!mesh.triangle_material.empty() && !mesh.materials.empty()) {
        if (mesh.triangle_material.size() != mesh.triangles.size())
            throw InternalError(which + ": triangle_material is not parallel to triangles");
        for (std::uint32_t m : mesh.triangle_material)
            if (m >= materials.size())
                throw InternalError(which + ": triangle material " + std::to_string(m) +
                                    " has no entry in the material table");
    }
    for (const glm::uvec3& t : mesh.triangles)
        if (t.x >= mesh.positions.size() || t.y >= mesh.positions.size() || t.z >= mesh.positions.size())
            throw InternalError(which + ": triangle index out of range");
}

glm::vec3 unit_normal(const glm::vec3& n) {
    const float length = glm::length(n);
    // A zero or non-finite normal from a file would become NaN in the shader; facing the
    // viewer is the least surprising stand-in.
    if (!(length > 0.0f) || !std::isfinite(length)) return glm::vec3(0.0f, 0.0f, 1.0f);
    return n / length;
}

}  // namespace

ViewGeometry transform_to_view(const Scene& scene, const std::vector<Mesh>& meshes,
                               const std::vector<std::vector<std::uint32_t>>& object_materials,
                               const std::vector<std::vector<std::uint32_t>>& object_back_materials) {
    if (meshes.size() != scene.objects.size() || object_materials.size() != scene.objects.size())
        throw InternalError("transform_to_view: meshes and object_materials must be parallel to scene.objects");
    if (!object_back_materials.empty() && object_back_materials.size() != scene.objects.size())
        throw InternalError("transform_to_view: object_back_materials must be empty or parallel to scene.objects");
    ViewGeometry view;
    view.width = scene.image.width;
    view.height = scene.image.height;
    view.camera = camera_transforms(scene);
    view.two_side = scene.light_model.two_side;
    view.objects.resize(scene.objects.size());
    // In double, then rounded once: the camera's and the object's translations cancel here,
    // which in float would leave a rounding of their size (camera_matrices.h).
    const glm::dmat4 view_from_world = view_from_world_double(scene.camera);
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Mesh& mesh = meshes[i];
        check_object(mesh, object_materials[i], i);
        if (!object_back_materials.empty()) {
            if (object_back_materials[i].size() != object_materials[i].size())
                throw InternalError("scene object " + std::to_string(i) +
                                    ": its back materials' row is not parallel to its front materials'");
            check_object(mesh, object_back_materials[i], i);
        }
        const glm::mat4 view_from_object(view_from_world * glm::dmat4(world_from_object(scene.objects[i].transform)));
        const glm::mat3 normal_from_object = normal_view_from_object(view_from_object);
        ViewObject& out = view.objects[i];
        out.mesh = &mesh;
        out.cull = scene.objects[i].cull;
        out.mirrored = is_mirroring(view_from_object);
        out.gbuffer_materials = object_materials[i];
        if (!object_back_materials.empty()) out.gbuffer_back_materials = object_back_materials[i];
        out.pos_view.resize(mesh.positions.size());
        out.normal_view.resize(mesh.positions.size());
        for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
            out.pos_view[v] = glm::vec3(view_from_object * glm::vec4(mesh.positions[v], 1.0f));
            out.normal_view[v] = unit_normal(normal_from_object * mesh.normals[v]);
        }
    }
    return view;
}

}  // namespace phongcl
