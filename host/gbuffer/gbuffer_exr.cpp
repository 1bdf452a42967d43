// Stage 3, the G-buffer: saved to and loaded from one multi-channel OpenEXR file.
#include "gbuffer/gbuffer_exr.h"

#include "errors.h"
#include "input_file.h"
#include "scene/json_fields.h"
#include "support/checked_file_output.h"
#include "temp_files.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace phongcl {
namespace {

namespace oiio = OIIO;

const char* const kChannels[] = {"P.X", "P.Y", "P.Z", "N.X", "N.Y", "N.Z", "material", "mask"};
constexpr int kMaterialChannel = 6;
constexpr int kMaskChannel = 7;
// What loading and shading a G-buffer holds per pixel: its planes, the mask, the shaded planes.
constexpr double kGBufferBytesPerPixel = 32.0 + 4.0 + 28.0;

const char* const kViewFromWorld = "phongcl:view_from_world";
const char* const kClipFromView = "phongcl:clip_from_view";
const char* const kNear = "phongcl:near";
const char* const kFar = "phongcl:far";
const char* const kMaterials = "phongcl:materials";

// One pixel as the file stores it, in channel order: the native layout write_image takes.
struct FilePixel {
    float p[3];
    float n[3];
    std::uint32_t material;
    float mask;
};
static_assert(sizeof(FilePixel) == 32, "FilePixel must match the file's native pixel layout");


// OpenEXR allocates each header attribute at the size the file claims before reading it: a
// damaged 7 KB file claiming a 1.9 GB string made the reader take 2 GB of memory (found by
// fuzz/fuzz_gbuffer). Walks the headers' attributes first and refuses one whose size passes the
// end of the file. Anything else it cannot follow (not the OpenEXR magic, a name without its
// NUL, a file that ends early) is left to OpenEXR to report.
void require_attribute_sizes_within_file(const std::filesystem::path& path, const std::string& file) {
    std::error_code error;
    const std::uintmax_t file_bytes = std::filesystem::file_size(path, error);
    if (error) return;
    std::ifstream in(path, std::ios::binary);
    unsigned char start[8];
    if (!in.read(reinterpret_cast<char*>(start), 8)) return;
    if (start[0] != 0x76 || start[1] != 0x2f || start[2] != 0x31 || start[3] != 0x01) return;
    const bool multipart = (start[5] & 0x10) != 0;  // version field bit 12
    // A name or a type: at most 255 characters and its NUL; false when it cannot be read.
    const auto read_word = [&in](std::string& word) {
        word.clear();
        for (char c; in.get(c);) {
            if (c == '\0') return true;
            if (word.size() == 255) return false;
            word += c;
        }
        return false;
    };
    std::string name, type;
    while (true) {
        if (!read_word(name)) return;
        if (name.empty()) {  // the end of one header
            if (!multipart || in.peek() == 0 || !in) return;  // an empty header ends the list
            continue;
        }
        if (!read_word(type)) return;
        unsigned char size_bytes[4];
        if (!in.read(reinterpret_cast<char*>(size_bytes), 4)) return;
        const std::int32_t size = std::int32_t(std::uint32_t(size_bytes[0]) | std::uint32_t(size_bytes[1]) << 8 |
                                               std::uint32_t(size_bytes[2]) << 16 | std::uint32_t(size_bytes[3]) << 24);
        const std::streamoff position = in.tellg();
        if (position < 0) return;
        const std::uintmax_t left = file_bytes - std::uintmax_t(position);
        if (size < 0 || std::uintmax_t(size) > left)
            throw InputError(file, "attribute " + name,
                             "its header claims " + std::to_string(size) + " bytes of " + type + ", more than the " +
                                 std::to_string(left) + " bytes left in the file (a damaged or truncated OpenEXR file)");
        in.seekg(size, std::ios::cur);
    }
}

// The material index a float channel's value stands for, if any: a whole number below the
// background value, or with `normalized` a fraction k / 4294967295 (float keeps k to a few
// hundredths up to k = 10^5: far more materials than a frame has).
std::optional<std::uint32_t> float_material_index(float value, bool normalized) {
    if (!normalized) {
        if (value >= 0.0f && value < float(PHONGCL_BACKGROUND) && value == std::floor(value)) return std::uint32_t(value);
        return std::nullopt;
    }
    const double k = double(value) * double(PHONGCL_BACKGROUND);
    if (!(value >= 0.0f && value < 1.0f) || std::abs(k - std::round(k)) > 0.01) return std::nullopt;
    return std::uint32_t(std::round(k));
}

// The phongcl:materials attribute: a string array, or one string for a single material.
std::vector<std::string> material_names(const oiio::ImageSpec& spec, const std::string& file) {
    const std::string where = std::string("attribute ") + kMaterials;
    const oiio::ParamValue* found = spec.find_attribute(kMaterials);
    if (!found) return {};
    const oiio::TypeDesc type = found->type();
    if (type.basetype != oiio::TypeDesc::STRING || type.aggregate != oiio::TypeDesc::SCALAR || type.arraylen < 0)
        throw InputError(file, where, std::string("must be an array of strings, is ") + type.c_str());
    std::vector<std::string> names;
    for (int k = 0; k < std::max(1, type.arraylen); ++k) {
        names.emplace_back(found->get_ustring_indexed(k).string());
        if (names.back().empty()) throw InputError(file, where, "name " + std::to_string(k) + " is empty");
    }
    return names;
}

// phongcl:view_from_world must be what a look-at makes: a rotation (or a mirror) and a
// translation. Shading moves the scene's lights into eye space with it and normalizes their
// directions, and the attenuation's distances and the spot cones' angles are measured there:
// a singular matrix maps a direction to zero, and a scale or shear (3e38 entries) changes
// distances and angles, so either was blamed on a light the scene gives correctly. The tolerance takes any rounding
// of a rotation down to half precision (2^-11 per entry); a float look-at is within 1e-6.
void require_view_transform(const glm::mat4& view_from_world, const std::string& file) {
    const std::string where = std::string("attribute ") + kViewFromWorld;
    constexpr double kTolerance = 1e-3;
    const glm::dmat3 r{glm::dmat4(view_from_world)};
    const double determinant = glm::determinant(r);
    if (determinant == 0.0)
        throw InputError(file, where,
                         "must be a view transform (an orthonormal 3x3 part and a translation), but its 3x3 part is singular "
                         "(determinant 0): lights cannot be moved into eye space with it");
    const glm::dmat3 gram = glm::transpose(r) * r;
    double deviation = 0.0;
    for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k) deviation = std::max(deviation, std::abs(gram[c][k] - (c == k ? 1.0 : 0.0)));
    // Three digits: the float entries' rounding, shown in double, would only be noise.
    const auto shown = [](double x) {
        char text[32];
        std::snprintf(text, sizeof text, "%.3g", x);
        return std::string(text);
    };
    if (!(deviation <= kTolerance))
        throw InputError(file, where,
                         "must be a view transform (an orthonormal 3x3 part and a translation), but its 3x3 part is not a "
                         "rotation or a mirror: its columns have lengths " + shown(glm::length(r[0])) + ", " +
                             shown(glm::length(r[1])) + ", " + shown(glm::length(r[2])) +
                             " and R^T R differs from the identity by " + shown(deviation) + " (at most " +
                             shown(kTolerance) +
                             "): a scale or shear would change the distances and angles lighting measures");
    const glm::vec4 last_row(view_from_world[0][3], view_from_world[1][3], view_from_world[2][3],
                             view_from_world[3][3]);
    if (!(glm::length(glm::dvec4(last_row) - glm::dvec4(0.0, 0.0, 0.0, 1.0)) <= kTolerance))
        throw InputError(file, where,
                         "must be a view transform (an orthonormal 3x3 part and a translation), but its last row is " +
                             format_number(last_row.x) + " " + format_number(last_row.y) + " " +
                             format_number(last_row.z) + " " + format_number(last_row.w) + ", not 0 0 0 1");
    // The translation is not checked here: its entries are finite (every attribute's are), and
    // how far the eye is from the world's origin is no fault of the file, since a scene may put
    // its camera anywhere. Shading checks each positional light's distance from the eye.
}

}  // namespace

std::unique_ptr<StagedFile> stage_gbuffer_exr(const std::filesystem::path& path, const GBuffer& g,
                                              const CameraTransforms& camera,
                                              const std::vector<std::string>& material_names) {
    const std::string file = path.string();
    if (g.width <= 0 || g.height <= 0 || g.material.size() != g.pixel_count())
        throw InternalError(file + ": cannot save an empty or unsized G-buffer");
    // The file is for interchange: every plane, whatever a shading kernel would have needed.
    if (!g.planes.complete()) throw InternalError(file + ": cannot save a G-buffer rasterized without every plane");

    oiio::ImageSpec spec(g.width, g.height, 8, oiio::TypeDesc::FLOAT);
    spec.channelnames.assign(std::begin(kChannels), std::end(kChannels));
    spec.channelformats.assign(8, oiio::TypeDesc::FLOAT);
    spec.channelformats[kMaterialChannel] = oiio::TypeDesc::UINT;
    spec.alpha_channel = -1;
    spec.attribute("compression", "zip");
    spec.attribute(kViewFromWorld, oiio::TypeMatrix44, &camera.view_from_world[0][0]);
    spec.attribute(kClipFromView, oiio::TypeMatrix44, &camera.clip_from_view[0][0]);
    spec.attribute(kNear, camera.near);
    spec.attribute(kFar, camera.far);
    if (!material_names.empty()) {
        std::vector<oiio::ustring> names(material_names.begin(), material_names.end());
        spec.attribute(kMaterials, oiio::TypeDesc(oiio::TypeDesc::STRING, int(names.size())), names.data());
    }

    std::vector<FilePixel> pixels(g.pixel_count());
    for (std::size_t i = 0; i < pixels.size(); ++i) {
        pixels[i] = {{g.pos_x[i], g.pos_y[i], g.pos_z[i]},
                     {g.normal_x[i], g.normal_y[i], g.normal_z[i]},
                     g.material[i],
                     g.covered(i) ? 1.0f : 0.0f};
    }

    // A target that cannot be written is the user's to fix, like the image's (image_io.cpp).
    auto staged = std::make_unique<StagedFile>(path, "cannot write the G-buffer");
    std::unique_ptr<CheckedFileOutput> proxy;  // outlives `out`, which holds it
    auto out = oiio::ImageOutput::create("openexr");
    if (!out) staged->fail(oiio::geterror());
    // Through a proxy that keeps the first failed write, as the image's writer does.
    proxy = write_through_checked_file(*out, *staged);
    // errno cleared before each step: OpenImageIO's messages rarely carry the system's reason.
    auto step = [&](auto&& call, bool close_after_failure) {
        errno = 0;
        if (call()) return;
        const int error = errno;
        std::string why = out->geterror();
        // Release the half-written temporary before it is removed.
        if (close_after_failure) out->close();
        // A failed write the proxy saw is the cause; else errno only where the library said
        // nothing (image_io.cpp's writer says why).
        if (proxy && proxy->failure()) why = system_reason(proxy->failure());
        if (why.empty()) why = system_reason(error);
        staged->fail(why);
    };
    step([&] { return out->open(staged->temporary().string(), spec); }, false);
    step([&] { return out->write_image(oiio::TypeDesc::UNKNOWN, pixels.data()); }, true);
    step([&] { return out->close(); }, false);
    if (proxy)
        if (const int error = proxy->finish()) staged->fail(system_reason(error));
    return staged;
}

void save_gbuffer_exr(const std::filesystem::path& path, const GBuffer& g, const CameraTransforms& camera,
                      const std::vector<std::string>& material_names) {
    const std::unique_ptr<StagedFile> staged = stage_gbuffer_exr(path, g, camera, material_names);
    commit_staged({staged.get()});
}

GBufferFile load_gbuffer_exr(const std::filesystem::path& path) {
    const std::string file = path.string();
    require_regular_file(path, "G-buffer");
    require_attribute_sizes_within_file(path, file);
    auto in = oiio::ImageInput::open(file);
    if (!in) throw InputError(file, "", "cannot read as an image: " + oiio::geterror());
    const oiio::ImageSpec& spec = in->spec();
    if (std::strcmp(in->format_name(), "openexr") != 0)
        throw InputError(file, "", std::string("is a ") + in->format_name() + " file, not OpenEXR");
    if (spec.depth > 1) throw InputError(file, "", "is a volume image; a G-buffer is 2D");
    // The header's size is checked before any plane is allocated: a small compressed file can
    // claim 30000x30000 pixels (25 GiB of planes).
    require_image_size(file, "a G-buffer", "loading and shading", spec.width, spec.height, kGBufferBytesPerPixel);

    GBufferFile result;
    GBuffer& g = result.gbuffer;
    g.resize(spec.width, spec.height);
    float* float_planes[6] = {g.pos_x.data(), g.pos_y.data(), g.pos_z.data(),
                              g.normal_x.data(), g.normal_y.data(), g.normal_z.data()};
    std::vector<float> mask(g.pixel_count());
    // A material channel stored as float or half (a tool writing every channel in one type,
    // oiiotool's copy of a UINT channel) is read as float and turned into indices below.
    std::vector<float> material_as_float;
    for (int c = 0; c < 8; ++c) {
        const int index = spec.channelindex(kChannels[c]);
        const std::string where = std::string("channel ") + kChannels[c];
        if (index < 0) throw InputError(file, where, "missing");
        const oiio::TypeDesc type = spec.channelformat(index);
        void* destination = nullptr;
        oiio::TypeDesc as = oiio::TypeDesc::FLOAT;
        if (c == kMaterialChannel && type == oiio::TypeDesc::UINT) {
            destination = g.material.data();
            as = oiio::TypeDesc::UINT;
        } else if (c == kMaterialChannel) {
            if (type.basetype != oiio::TypeDesc::FLOAT && type.basetype != oiio::TypeDesc::HALF)
                throw InputError(file, where,
                                 std::string("must be UINT (or FLOAT or HALF holding whole numbers), is ") + type.c_str());
            material_as_float.resize(g.pixel_count());
            destination = material_as_float.data();
        } else {
            if (type.basetype != oiio::TypeDesc::FLOAT && type.basetype != oiio::TypeDesc::HALF)
                throw InputError(file, where, std::string("must be FLOAT or HALF, is ") + type.c_str());
            destination = c == kMaskChannel ? mask.data() : float_planes[c];
        }
        if (!in->read_image(0, 0, index, index + 1, as, destination))
            throw InputError(file, where, "cannot be read: " + in->geterror());
    }

    CameraTransforms& camera = result.camera;
    // Each attribute must be there, of its type, and finite: a NaN here would shade every
    // pixel NaN, or be blamed later on whatever the shading stage checks first.
    auto attribute = [&](const char* name, oiio::TypeDesc type, const char* expected, float* values, int count) {
        const std::string where = std::string("attribute ") + name;
        const oiio::ParamValue* found = spec.find_attribute(name);
        if (!found) throw InputError(file, where, "missing");
        if (found->type() != type)
            throw InputError(file, where, std::string("must be ") + expected + ", is " + found->type().c_str());
        spec.getattribute(name, type, values);
        for (int i = 0; i < count; ++i)
            if (!std::isfinite(values[i]))
                throw InputError(file, where, "is not finite (element " + std::to_string(i) + " is " +
                                                  std::to_string(values[i]) + ")");
    };
    attribute(kViewFromWorld, oiio::TypeMatrix44, "a 4x4 float matrix", &camera.view_from_world[0][0], 16);
    attribute(kClipFromView, oiio::TypeMatrix44, "a 4x4 float matrix", &camera.clip_from_view[0][0], 16);
    attribute(kNear, oiio::TypeFloat, "a float", &camera.near, 1);
    attribute(kFar, oiio::TypeFloat, "a float", &camera.far, 1);
    require_view_transform(camera.view_from_world, file);
    if (!(camera.near > 0.0f))
        throw InputError(file, std::string("attribute ") + kNear, "must be > 0, is " + std::to_string(camera.near));
    if (!(camera.far > camera.near))
        throw InputError(file, std::string("attribute ") + kFar,
                         "must be greater than near (" + std::to_string(camera.near) + "), is " +
                             std::to_string(camera.far));
    camera.orthographic = camera.clip_from_view[3][3] == 1.0f && camera.clip_from_view[2][3] == 0.0f;
    result.material_names = material_names(spec, file);

    // OpenImageIO converts an unsigned channel to float as a fraction of its largest value:
    // `oiiotool in.exr -o out.exr` writes index k as k / 4294967295 (background as 1). A
    // channel of whole numbers is read as they are; one with any other covered value in that form.
    bool normalized = false;
    for (std::size_t i = 0; i < material_as_float.size() && !normalized; ++i)
        normalized = mask[i] != 0.0f && material_as_float[i] != std::floor(material_as_float[i]);
    for (std::size_t i = 0; i < mask.size(); ++i) {
        auto pixel = [&] {
            return "pixel (" + std::to_string(i % std::size_t(g.width)) + ", " +
                   std::to_string(i / std::size_t(g.width)) + ")";
        };
        if (mask[i] == 0.0f) {
            g.material[i] = PHONGCL_BACKGROUND;
            continue;
        }
        if (!material_as_float.empty()) {
            const std::optional<std::uint32_t> index = float_material_index(material_as_float[i], normalized);
            if (!index)
                throw InputError(file, pixel(),
                                 "channel material is " + format_number(material_as_float[i]) + ", not a material index: " +
                                     (normalized ? "the channel holds UINT indices normalized to [0, 1] (as oiiotool "
                                                   "writes them), and this is not one"
                                                 : "a whole number from 0 to 4294967294"));
            g.material[i] = *index;
        }
        if (g.material[i] == PHONGCL_BACKGROUND)
            throw InputError(file, pixel(), "mask says covered but material is the background value 4294967295");
        for (int c = 0; c < 6; ++c)
            if (!std::isfinite(float_planes[c][i]))
                throw InputError(file, pixel(), std::string("channel ") + kChannels[c] + " is not finite");
    }
    return result;
}

}  // namespace phongcl
