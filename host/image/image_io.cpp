// Stage 5, the image: OpenImageIO writes and reads every format; we only choose what to hand it.
#include "image/image_io.h"

#include "errors.h"
#include "input_file.h"
#include "temp_files.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <memory>
#include <string>
#include <system_error>

#include <unistd.h>

namespace phongcl {

namespace {

namespace fs = std::filesystem;

std::string lowercase_extension(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// A sibling of `target` that keeps its extension (OpenImageIO picks the format from it) and
// cannot collide with another writer in this or another process.
fs::path temporary_sibling(const fs::path& target) {
    static std::atomic<unsigned> counter{0};
    const std::string stem = "." + target.stem().string() + ".tmp" + std::to_string(::getpid()) + "_" +
                             std::to_string(counter++);
    return target.parent_path() / (stem + target.extension().string());
}

// Interleaves planar float channels into the RGB layout OpenImageIO writes.
std::vector<float> interleave(const AlignedVector<float>& r, const AlignedVector<float>& g,
                              const AlignedVector<float>& b) {
    std::vector<float> rgb(r.size() * 3);
    for (std::size_t i = 0; i < r.size(); ++i) {
        rgb[3 * i + 0] = r[i];
        rgb[3 * i + 1] = g[i];
        rgb[3 * i + 2] = b[i];
    }
    return rgb;
}

}  // namespace

ImageEncoding encoding_for(const fs::path& path) {
    const std::string ext = lowercase_extension(path);
    if (ext.empty())
        throw InputError(path.string(), "", "no file extension: it chooses the format (.png, .exr, ...)");
    if (ext == ".exr" || ext == ".hdr" || ext == ".pfm") return ImageEncoding::float32;
    auto probe = OIIO::ImageOutput::create(path.string());
    if (!probe) throw InputError(path.string(), "", "no image format writes '" + ext + "' files");
    return ImageEncoding::unorm8;
}

ShadeRequest request_for(const fs::path& path, bool hdr) {
    ShadeRequest request;
    const bool is_float = encoding_for(path) == ImageEncoding::float32;
    request.rgba8 = !is_float;
    request.color = is_float && !hdr;
    request.unclamped = is_float && hdr;
    return request;
}

void write_image(const fs::path& path, const ShadedImage& image, bool hdr, PngCompression png) {
    const ImageEncoding encoding = encoding_for(path);
    if (hdr && encoding != ImageEncoding::float32)
        throw InputError(path.string(), "", "--hdr needs a float format such as .exr");

    const fs::path temporary = temporary_sibling(path);
    const InFlightTemporary in_flight(temporary);
    auto fail = [&](std::string reason) {
        std::error_code ignored;
        fs::remove(temporary, ignored);
        // OpenImageIO's messages name the file it opened: the user asked for the target.
        for (std::size_t at; (at = reason.find(temporary.string())) != std::string::npos;)
            reason.replace(at, temporary.string().size(), path.string());
        throw InputError(path.string(), "", reason);
    };

    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) fail("no image format writes this extension");
    if (encoding == ImageEncoding::unorm8) {
        if (image.rgba8.size() != image.pixel_count()) fail("internal: the 8-bit image was not shaded");
        // RGB from the RGBA words (a stride of 4 bytes): the alpha is 1 everywhere, and a fourth
        // channel made the encode a third dearer for nothing.
        OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
        if (png == PngCompression::fastest) spec.attribute("png:compressionLevel", 1);
        if (!out->open(temporary.string(), spec)) fail("cannot write: " + out->geterror());
        if (!out->write_image(OIIO::TypeDesc::UINT8, image.rgba8.data(), sizeof(std::uint32_t)))
            fail("cannot write: " + out->geterror());
    } else {
        const auto& r = hdr ? image.unclamped_red : image.red;
        const auto& g = hdr ? image.unclamped_green : image.green;
        const auto& b = hdr ? image.unclamped_blue : image.blue;
        if (r.size() != image.pixel_count()) fail("internal: the float image was not shaded");
        const std::vector<float> rgb = interleave(r, g, b);
        OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT);
        if (!out->open(temporary.string(), spec)) fail("cannot write: " + out->geterror());
        if (!out->write_image(OIIO::TypeDesc::FLOAT, rgb.data())) fail("cannot write: " + out->geterror());
    }
    if (!out->close()) fail("cannot write: " + out->geterror());

    std::error_code error;
    fs::rename(temporary, path, error);
    if (error) fail("cannot rename the finished image into place: " + error.message());
}

RgbImage read_rgb_image(const fs::path& path) {
    require_regular_file(path, "image");
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) throw InputError(path.string(), "", "cannot read image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.nchannels < 3) throw InputError(path.string(), "", "has fewer than 3 channels");
    RgbImage image;
    image.width = spec.width;
    image.height = spec.height;
    image.rgb.resize(std::size_t(spec.width) * std::size_t(spec.height) * 3);
    if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, image.rgb.data()))
        throw InputError(path.string(), "", "cannot read image: " + in->geterror());
    return image;
}

}  // namespace phongcl
