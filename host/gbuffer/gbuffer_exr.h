// Stage 3, the G-buffer: saved to and loaded from one multi-channel OpenEXR file.
//
// The file is a public interface (other tools may write one for `phongcl shade`):
//   channels  P.X P.Y P.Z  FLOAT  eye-space position
//             N.X N.Y N.Z  FLOAT  eye-space normal, interpolated, not unit
//             material     UINT   index into phongcl:materials; 4294967295 on background (also
//                                 read: FLOAT or HALF holding whole numbers, as oiiotool writes it)
//             mask         FLOAT  1 where a surface covers the pixel, 0 for background
//   header    phongcl:view_from_world  m44f  world → eye space, as OpenGL lays it out: an
//                                 orthonormal 3x3 part (a rotation as a look-at makes, or a
//                                 mirror) within 1e-3, and a translation
//             phongcl:clip_from_view   m44f  eye → clip space (the projection), the same way
//             phongcl:near, phongcl:far float eye-space distances of the near and far planes
//             phongcl:materials  string[]  the material each index means, by name, in index
//                                 order (one name may be a plain string); optional: without
//                                 it the indices follow the shading scene's material table
//                                 (gbuffer/gbuffer_materials.h says how names are matched)
//   Matrices are the 16 floats in GLM/OpenGL (column-major) order, which is also Imath's
//   row-vector layout of the same transform. Row 0 of the image is its top row; zip compression.
#pragma once

#include "gbuffer/gbuffer.h"
#include "geometry/transforms.h"
#include "temp_files.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace phongcl {

struct GBufferFile {
    GBuffer gbuffer;
    CameraTransforms camera;  // orthographic is read back from the projection's last row
    std::vector<std::string> material_names;  // phongcl:materials; empty when the file has none
};

// Writes `path` by way of a temporary file in the same folder, renamed into place, so a failed
// write leaves no half-written file. `material_names` (MaterialTable::names) names each material
// index; empty: the file names none. Throws InputError naming the file when it cannot write.
void save_gbuffer_exr(const std::filesystem::path& path, const GBuffer& gbuffer, const CameraTransforms& camera,
                      const std::vector<std::string>& material_names);

// save_gbuffer_exr but the rename: the file written whole under its temporary name, for
// commit_staged() to put in place with the image of the same render, or neither.
std::unique_ptr<StagedFile> stage_gbuffer_exr(const std::filesystem::path& path, const GBuffer& gbuffer,
                                              const CameraTransforms& camera,
                                              const std::vector<std::string>& material_names);

// Reads a file saved by save_gbuffer_exr or by another tool following the layout above. Throws
// InputError naming the file and the channel or attribute that is missing or of the wrong type,
// or the first pixel whose mask says covered while its material says background or is not a
// whole number.
GBufferFile load_gbuffer_exr(const std::filesystem::path& path);

}  // namespace phongcl
