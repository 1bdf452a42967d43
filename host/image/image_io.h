// Stage 5, the image: shaded pixels to files, and files back to pixels, through OpenImageIO.
#pragma once

#include "shading/shaded_image.h"
#include "temp_files.h"

#include <filesystem>
#include <memory>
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

// How hard zlib works on a PNG file: `smallest` is OpenImageIO's and libpng's default (level 6);
// `fastest` (level 1) encodes a 1080p frame about twice as fast for a file about 25% larger,
// which a sequence, bound by its encode, takes (bench/NOTES.md, "Frames").
enum class PngCompression { smallest, fastest };

// Writes RGB to `path`, format chosen by the extension: 8 bits a channel, or float (the
// engine's alpha is always opaque, so no file gets one). The image goes to a temporary file in
// the same folder, renamed into place only once complete, so a failed or interrupted write
// never leaves a half-written file. `hdr` writes the unclamped sum instead of the clamped
// color (float formats only); a sum that holds Inf or NaN is refused (InputError, where
// "--hdr"), naming how many pixels and the first, before any file is made. Throws InputError
// naming the file on failure, with the system's reason where there is one.
void write_image(const std::filesystem::path& path, const ShadedImage& image, bool hdr = false,
                 PngCompression png = PngCompression::smallest);

// write_image but the rename: the file written whole under its temporary name, for
// commit_staged() to put in place with the other outputs of the same run, or none of them.
std::unique_ptr<StagedFile> stage_image(const std::filesystem::path& path, const ShadedImage& image, bool hdr = false,
                                        PngCompression png = PngCompression::smallest);

// An image file read as interleaved float RGB, for comparisons and tests.
struct RgbImage {
    int width = 0;
    int height = 0;
    std::vector<float> rgb;  // interleaved, row 0 at the top
};

RgbImage read_rgb_image(const std::filesystem::path& path);

}  // namespace phongcl
