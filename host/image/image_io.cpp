// Stage 5, the image: OpenImageIO writes and reads every format; we only choose what to hand it.
#include "image/image_io.h"

#include "errors.h"
#include "input_file.h"
#include "temp_files.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdint>
#include <map>
#include <memory>
#include <sstream>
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

// The formats that store 32-bit float channels (OpenImageIO's format names): where --hdr can
// write the sum before the clamp. EXR and Radiance HDR hold float always; the others hold the
// 8-bit result unless --hdr asks for float. PFM would be one, but OpenImageIO 2.4 only reads it.
struct FloatFormat {
    const char* name;
    const char* extension;
    bool always_float;
};
const FloatFormat kFloatFormats[] = {{"openexr", ".exr", true}, {"hdr", ".hdr", true}, {"tiff", ".tif", false},
                                     {"dpx", ".dpx", false},    {"fits", ".fits", false}, {"rla", ".rla", false}};

// OpenImageIO plugins that write no image file a reader could open again.
const std::map<std::string, std::string> kNotImageFiles = {
    {"null", "writes nothing"},
    {"term", "draws the image on the terminal"},
    {"zfile", "stores one depth channel"}};

// The OpenImageIO format that reads files with extension `ext` (".pfm"), from its own list
// ("openexr:exr,sxr,mxr;tiff:tif,..."); empty when none does.
std::string format_reading(const std::string& ext) {
    std::stringstream list(OIIO::get_string_attribute("extension_list"));
    for (std::string entry; std::getline(list, entry, ';');) {
        const auto colon = entry.find(':');
        if (colon == std::string::npos) continue;
        std::stringstream extensions(entry.substr(colon + 1));
        for (std::string e; std::getline(extensions, e, ',');)
            if ("." + e == ext) return entry.substr(0, colon);
    }
    return "";
}

std::string join(const std::vector<std::string>& words) {
    std::string out;
    for (const std::string& w : words) out += (out.empty() ? "" : ", ") + w;
    return out;
}

}  // namespace

ImageEncoding encoding_for(const fs::path& path, bool hdr) {
    const std::string ext = lowercase_extension(path);
    if (ext.empty())
        throw InputError(path.string(), "", "no file extension: it chooses the format (.png, .exr, ...)");
    auto probe = OIIO::ImageOutput::create(path.string());
    if (!probe) {
        OIIO::geterror();  // create() leaves its complaint; ours says more
        const std::string reader = format_reading(ext);
        throw InputError(path.string(), "",
                         reader.empty() ? "no image format writes '" + ext + "' files"
                                        : "OpenImageIO's " + reader + " plugin reads '" + ext +
                                              "' files but has no writer for them");
    }
    const std::string format = probe->format_name();
    if (const auto found = kNotImageFiles.find(format); found != kNotImageFiles.end())
        throw InputError(path.string(), "", "OpenImageIO's " + format + " format " + found->second +
                                                ", not an image file");
    const auto stores_float = std::find_if(std::begin(kFloatFormats), std::end(kFloatFormats),
                                           [&](const FloatFormat& f) { return format == f.name; });
    if (stores_float == std::end(kFloatFormats)) {
        if (hdr)
            throw InputError(path.string(), "", "--hdr needs a format that stores float (" +
                                                    join(float_format_extensions()) + "); the " + format +
                                                    " format stores 8-bit");
        return ImageEncoding::unorm8;
    }
    return stores_float->always_float || hdr ? ImageEncoding::float32 : ImageEncoding::unorm8;
}

std::vector<std::string> float_format_extensions() {
    std::vector<std::string> extensions;
    for (const FloatFormat& f : kFloatFormats) extensions.push_back(f.extension);
    return extensions;
}

ShadeRequest request_for(const fs::path& path, bool hdr) {
    ShadeRequest request;
    const bool is_float = encoding_for(path, hdr) == ImageEncoding::float32;
    request.rgba8 = !is_float;
    request.color = is_float && !hdr;
    request.unclamped = is_float && hdr;
    return request;
}

void write_image(const fs::path& path, const ShadedImage& image, bool hdr, PngCompression png) {
    const ImageEncoding encoding = encoding_for(path, hdr);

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
        // RGB from the RGBA words (a stride of 4 bytes): the alpha is 1 everywhere, a fourth
        // channel made the encode a third dearer for nothing, and PNM refuses one (JPEG would
        // take four channels for CMYK).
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
