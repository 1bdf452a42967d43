// Stage 2, geometry: the scene's meshes moved into eye space for one camera, ready to rasterize.
#pragma once

#include "scene/mesh.h"
#include "geometry/transforms.h"
#include "scene/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace phongcl {

struct ViewObject {
    const Mesh* mesh = nullptr;            // its triangles and materials; must outlive this object
    std::vector<glm::vec3> pos_view;       // parallel to mesh->positions
    // Parallel to mesh->positions: the mesh's normals carried by the inverse transpose of
    // view_from_object and made unit (as GL_NORMALIZE does), so a scaled object is lit right.
    std::vector<glm::vec3> normal_view;
    // The G-buffer material index of each of the mesh's materials (object_materials[i] of the
    // material table); [0] serves every triangle of a mesh without materials of its own.
    std::vector<std::uint32_t> gbuffer_materials;
    // The same for the object's kept back faces under two-sided lighting (object_back_materials[i]
    // of the table); empty: the front materials light the back faces too.
    std::vector<std::uint32_t> gbuffer_back_materials;
    CullFace cull = CullFace::back;
    bool mirrored = false;                 // the transform mirrors: outward faces turn clockwise

    std::uint32_t triangle_material(std::size_t triangle) const {
        return mesh->triangle_material.empty() || mesh->materials.empty()
                   ? gbuffer_materials[0]
                   : gbuffer_materials[mesh->triangle_material[triangle]];
    }

    // What a face of `triangle` is lit with: under two-sided lighting a back face takes the back
    // material, as OpenGL does; one-sided lighting lights both faces with the front material.
    std::uint32_t face_material(std::size_t triangle, bool front_face, bool two_side) const {
        if (front_face || !two_side || gbuffer_back_materials.empty()) return triangle_material(triangle);
        return mesh->triangle_material.empty() || mesh->materials.empty()
                   ? gbuffer_back_materials[0]
                   : gbuffer_back_materials[mesh->triangle_material[triangle]];
    }
};

struct ViewGeometry {
    int width = 0;
    int height = 0;
    CameraTransforms camera;
    bool two_side = true;  // LightModel::two_side: kept back faces are lit with flipped normals
    std::vector<ViewObject> objects;
};

// Moves every object into eye space: pos_view = view_from_world · world_from_object · p, normals
// by normal_view_from_object. `meshes`, `object_materials` and `object_back_materials` (empty:
// no back materials) are parallel to scene.objects (see MaterialTable in
// geometry/material_table.h); the result points into `meshes`. Throws InputError for a
// degenerate camera (camera_transforms) and InternalError when the inputs do not match
// (sizes, a material index out of the table's row).
ViewGeometry transform_to_view(const Scene& scene, const std::vector<Mesh>& meshes,
                               const std::vector<std::vector<std::uint32_t>>& object_materials,
                               const std::vector<std::vector<std::uint32_t>>& object_back_materials = {});

}  // namespace phongcl
