// Stage 5, the image: shaded pixels to files, and files back to pixels, through OpenImageIO.
#pragma once

#include "shading/shaded_image.h"

#include <filesystem>
#include <string>
#include <vector>

namespace phongcl {

// Which of a ShadedImage's outputs a file format takes.
enum class ImageEncoding {
    unorm8,     // PNG, JPEG, TIFF, ...: the 8-bit clamped result (ShadedImage::rgba8)
    float32,    // EXR, HDR, and with hdr every format that stores float: the float color or sum
};

// What a file at `path` should hold, from its extension: float for OpenEXR and Radiance HDR,
// and with `hdr` for the other formats that store float (float_format_extensions()); 8-bit
// otherwise. Throws InputError for an extension no OpenImageIO plugin writes as an image file,
// and for `hdr` with a format that stores no float, listing those that do.
ImageEncoding encoding_for(const std::filesystem::path& path, bool hdr = false);

// One extension of each format that stores 32-bit float channels, as --hdr needs: ".exr", ...
std::vector<std::string> float_format_extensions();

// The ShadeRequest that produces what writing to `path` needs (hdr: the unclamped sum).
ShadeRequest request_for(const std::filesystem::path& path, bool hdr);

// Writes the image to `path`, format chosen by the extension: 8-bit RGBA (alpha opaque), or RGB
// where the format stores no alpha; float RGB. The image goes to a temporary file in the same
// folder, renamed into place only once complete, so a failed or interrupted write never leaves
// a half-written file. `hdr` writes the unclamped sum instead of the clamped color (float
// formats only). Returns a note for the user, empty when the file holds every channel (today:
// that the alpha channel was dropped). Throws InputError naming the file on failure.
std::string write_image(const std::filesystem::path& path, const ShadedImage& image, bool hdr = false);

// An image file read as interleaved float RGB, for comparisons and tests.
struct RgbImage {
    int width = 0;
    int height = 0;
    std::vector<float> rgb;  // interleaved, row 0 at the top
};

RgbImage read_rgb_image(const std::filesystem::path& path);

}  // namespace phongcl
