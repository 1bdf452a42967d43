// What render and shade take from the command line, checked before any work: the rendering
// options, the outputs that would overwrite an input, the memory a frame holds.
#pragma once

#include "cli/cli.h"
#include "render/renderer.h"

#include <string>

namespace phongcl {

// Refuses an output that is one of the program's inputs (or another output): writing it
// would destroy the input, or the first output, before the user sees any result.
void refuse_overwriting(const std::string& output, const char* option, const std::string& other,
                        const std::string& other_name);

// The memory a render holds per pixel: G-buffer, depth, shaded planes, the file's copy.
constexpr double kRenderBytesPerPixel = 128.0;
// A sequence also holds the frame its writer thread encodes: its shaded planes and the file's copy.
constexpr double kWrittenFrameBytesPerPixel = 32.0;

// Refuses a render of `width`×`height` pixels that needs more than this machine's memory, holding
// `bytes_per_pixel` (`part` says whose share, e.g. a rank's; may be empty). Blamed on
// --width/--height where they set the size, else on the scene's image.
void require_render_memory(const CliOptions& options, int width, int height, double bytes_per_pixel,
                           const std::string& part = "");

// The rendering options the command line names; a UsageError for a combination that cannot be.
RenderOptions render_options(const CliOptions& options);

}  // namespace phongcl
