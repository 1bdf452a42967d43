// Stage 5, the image: OpenImageIO writes and reads every format; we only choose what to hand it.
#include "image/image_io.h"

#include "errors.h"
#include "input_file.h"
#include "support/checked_file_output.h"
#include "temp_files.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace phongcl {

namespace {

namespace fs = std::filesystem;

std::string lowercase_extension(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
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

// A float file holds what it is given, Inf and NaN too: an --hdr sum that overflowed float
// (bright lights summed, or an attenuation near 1/0 at a light's position, which no scene
// check can bound) is refused rather than stored.
void refuse_non_finite(const fs::path& path, const ShadedImage& image, const AlignedVector<float>& r,
                       const AlignedVector<float>& g, const AlignedVector<float>& b) {
    std::size_t bad = 0, first = 0;
    for (std::size_t i = 0; i < r.size(); ++i)
        if (!std::isfinite(r[i]) || !std::isfinite(g[i]) || !std::isfinite(b[i])) {
            if (bad++ == 0) first = i;
        }
    if (bad == 0) return;
    const std::size_t width = std::size_t(image.width);
    throw InputError(path.string(), "--hdr",
                     std::to_string(bad) + " of " + std::to_string(r.size()) +
                         " pixels hold Inf or NaN, the first at x " + std::to_string(first % width) + ", y " +
                         std::to_string(first / width) +
                         ": the sum of the lights before the clamp overflows float (without --hdr the "
                         "clamped image is finite); nothing written");
}

std::string join(const std::vector<std::string>& words) {
    std::string out;
    for (const std::string& w : words) out += (out.empty() ? "" : ", ") + w;
    return out;
}

// For the few formats that cannot write through a proxy (SGI, ICO, FITS, RLA, HEIF, zfile):
// the file read back whole, so a failed write their library did not report fails here.
void require_read_back(StagedFile& file, int width, int height) {
    auto in = OIIO::ImageInput::open(file.temporary().string());
    bool whole = in && in->spec().width == width && in->spec().height == height;
    if (whole) {
        std::vector<float> pixels(std::size_t(width) * std::size_t(height) * std::size_t(in->spec().nchannels));
        whole = in->read_image(0, 0, 0, -1, OIIO::TypeDesc::FLOAT, pixels.data());
    }
    if (in) in->close();
    OIIO::geterror();  // the reader's complaint, if any: ours says what it means here
    if (!whole) file.fail("the file written does not read back as the image (is the disk full?)");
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

std::unique_ptr<StagedFile> stage_image(const fs::path& path, const ShadedImage& image, bool hdr,
                                        PngCompression png) {
    const ImageEncoding encoding = encoding_for(path, hdr);
    const bool unclamped = encoding == ImageEncoding::float32 && hdr;
    const auto& r = unclamped ? image.unclamped_red : image.red;
    const auto& g = unclamped ? image.unclamped_green : image.green;
    const auto& b = unclamped ? image.unclamped_blue : image.blue;
    if (unclamped) refuse_non_finite(path, image, r, g, b);

    // The temporary keeps the extension: OpenImageIO's writers may look at the name they open.
    auto file = std::make_unique<StagedFile>(path, "cannot write", path.extension().string());
    std::unique_ptr<CheckedFileOutput> proxy;  // outlives `out`, which may hold it
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) file->fail("no image format writes this extension");
    // Nearly every format writes through a proxy of ours, which keeps the first failed write
    // (checked_file_output.h says why the libraries cannot be trusted with it).
    proxy = write_through_checked_file(*out, *file);
    // Each step with errno cleared first: OpenImageIO's messages rarely carry the system's
    // reason (a full disk), which errno then holds.
    auto step = [&](const char* what, auto&& call) {
        errno = 0;
        if (call()) return;
        const int error = errno;
        const std::string said = out->geterror();
        // A failed write the proxy saw is the cause, whatever the library made of it (TIFF's
        // "Maximum TIFF file size exceeded" on a full disk).
        if (proxy && proxy->failure()) file->fail(system_reason(proxy->failure()));
        // errno only where the library said nothing: a step that succeeded inside it may
        // have left one that has nothing to do with this failure.
        const std::string reason = std::string(what) + ": " + (said.empty() ? system_reason(error) : said);
        file->fail(reason);
    };
    if (encoding == ImageEncoding::unorm8) {
        if (image.rgba8.size() != image.pixel_count()) file->fail("internal: the 8-bit image was not shaded");
        // RGB from the RGBA words (a stride of 4 bytes): the alpha is 1 everywhere, a fourth
        // channel made the encode a third dearer for nothing, and PNM refuses one (JPEG would
        // take four channels for CMYK).
        OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
        if (png == PngCompression::fastest) spec.attribute("png:compressionLevel", 1);
        step("cannot open", [&] { return out->open(file->temporary().string(), spec); });
        step("cannot encode", [&] {
            return out->write_image(OIIO::TypeDesc::UINT8, image.rgba8.data(), sizeof(std::uint32_t));
        });
    } else {
        if (r.size() != image.pixel_count()) file->fail("internal: the float image was not shaded");
        const std::vector<float> rgb = interleave(r, g, b);
        OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT);
        step("cannot open", [&] { return out->open(file->temporary().string(), spec); });
        step("cannot encode", [&] { return out->write_image(OIIO::TypeDesc::FLOAT, rgb.data()); });
    }
    step("cannot finish", [&] { return out->close(); });
    if (!proxy) {
        require_read_back(*file, image.width, image.height);
    } else if (const int error = proxy->finish()) {
        file->fail(system_reason(error));
    }
    return file;
}

void write_image(const fs::path& path, const ShadedImage& image, bool hdr, PngCompression png) {
    const std::unique_ptr<StagedFile> file = stage_image(path, image, hdr, png);
    commit_staged({file.get()});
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
