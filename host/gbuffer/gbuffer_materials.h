// Stage 3, the G-buffer: the materials a saved G-buffer's indices mean, for the scene that shades it.
//
// A G-buffer file names its materials in index order (gbuffer_exr.h), so that it means the same
// to `phongcl shade` whichever tool wrote it: each name is looked up in the scene (its named
// materials, or the names the scene's material table gives the materials it makes for single
// objects, see geometry/material_table.h). A file without names indexes the table that
// build_material_table makes for the scene, in its order.
#pragma once

#include "gbuffer/gbuffer.h"
#include "geometry/material_table.h"
#include "scene/mesh.h"
#include "scene/scene.h"

#include <string>
#include <vector>

namespace phongcl {

// The table `gbuffer`'s material indices point into: entry k is the scene's material named
// material_names[k] (or, with no names, entry k of the scene's own table). A name no pixel uses
// need not be in the scene; its entry is then GL's default material. Throws InputError naming
// `gbuffer_file` and the first pixel whose material has no name or whose name the scene lacks.
MaterialTable materials_for_gbuffer(const GBuffer& gbuffer, const std::vector<std::string>& material_names,
                                    const Scene& scene, const std::vector<Mesh>& meshes,
                                    const std::string& gbuffer_file);

}  // namespace phongcl
