// Stage 3, the G-buffer: saved to and loaded from one multi-channel OpenEXR file.
#include "gbuffer/gbuffer_exr.h"

#include "errors.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

namespace phongcl {
namespace {

namespace oiio = OIIO;

const char* const kChannels[] = {"P.X", "P.Y", "P.Z", "N.X", "N.Y", "N.Z", "material", "mask"};
constexpr int kMaterialChannel = 6;
constexpr int kMaskChannel = 7;

const char* const kViewFromWorld = "phongcl:view_from_world";
const char* const kClipFromView = "phongcl:clip_from_view";
const char* const kNear = "phongcl:near";
const char* const kFar = "phongcl:far";

// One pixel as the file stores it, in channel order: the native layout write_image takes.
struct FilePixel {
    float p[3];
    float n[3];
    std::uint32_t material;
    float mask;
};
static_assert(sizeof(FilePixel) == 32, "FilePixel must match the file's native pixel layout");

}  // namespace

void save_gbuffer_exr(const std::filesystem::path& path, const GBuffer& g, const CameraTransforms& camera) {
    const std::string file = path.string();
    if (g.width <= 0 || g.height <= 0 || g.material.size() != g.pixel_count())
        throw InternalError(file + ": cannot save an empty or unsized G-buffer");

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

    std::vector<FilePixel> pixels(g.pixel_count());
    for (std::size_t i = 0; i < pixels.size(); ++i) {
        pixels[i] = {{g.pos_x[i], g.pos_y[i], g.pos_z[i]},
                     {g.normal_x[i], g.normal_y[i], g.normal_z[i]},
                     g.material[i],
                     g.covered(i) ? 1.0f : 0.0f};
    }

    std::filesystem::path temporary = path;
    temporary += ".tmp";
    auto fail = [&](const std::string& why) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw std::runtime_error(file + ": cannot write the G-buffer: " + why);
    };
    auto out = oiio::ImageOutput::create("openexr");
    if (!out) fail(oiio::geterror());
    if (!out->open(temporary.string(), spec)) fail(out->geterror());
    if (!out->write_image(oiio::TypeDesc::UNKNOWN, pixels.data())) {
        const std::string why = out->geterror();
        out->close();
        fail(why);
    }
    if (!out->close()) fail(out->geterror());
    std::error_code error;
    std::filesystem::rename(temporary, path, error);
    if (error) fail(error.message());
}

GBufferFile load_gbuffer_exr(const std::filesystem::path& path) {
    const std::string file = path.string();
    auto in = oiio::ImageInput::open(file);
    if (!in) throw InputError(file, "", "cannot read as an image: " + oiio::geterror());
    const oiio::ImageSpec& spec = in->spec();
    if (std::strcmp(in->format_name(), "openexr") != 0)
        throw InputError(file, "", std::string("is a ") + in->format_name() + " file, not OpenEXR");
    if (spec.depth > 1) throw InputError(file, "", "is a volume image; a G-buffer is 2D");

    GBufferFile result;
    GBuffer& g = result.gbuffer;
    g.resize(spec.width, spec.height);
    float* float_planes[6] = {g.pos_x.data(), g.pos_y.data(), g.pos_z.data(),
                              g.normal_x.data(), g.normal_y.data(), g.normal_z.data()};
    std::vector<float> mask(g.pixel_count());
    for (int c = 0; c < 8; ++c) {
        const int index = spec.channelindex(kChannels[c]);
        const std::string where = std::string("channel ") + kChannels[c];
        if (index < 0) throw InputError(file, where, "missing");
        const oiio::TypeDesc type = spec.channelformat(index);
        void* destination = nullptr;
        oiio::TypeDesc as = oiio::TypeDesc::FLOAT;
        if (c == kMaterialChannel) {
            if (type != oiio::TypeDesc::UINT) throw InputError(file, where, std::string("must be UINT, is ") + type.c_str());
            destination = g.material.data();
            as = oiio::TypeDesc::UINT;
        } else {
            if (type.basetype != oiio::TypeDesc::FLOAT && type.basetype != oiio::TypeDesc::HALF)
                throw InputError(file, where, std::string("must be FLOAT or HALF, is ") + type.c_str());
            destination = c == kMaskChannel ? mask.data() : float_planes[c];
        }
        if (!in->read_image(0, 0, index, index + 1, as, destination))
            throw InputError(file, where, "cannot be read: " + in->geterror());
    }

    CameraTransforms& camera = result.camera;
    auto matrix = [&](const char* name, glm::mat4& m) {
        if (!spec.getattribute(name, oiio::TypeMatrix44, &m[0][0]))
            throw InputError(file, std::string("attribute ") + name, "missing or not a 4x4 float matrix");
    };
    auto number = [&](const char* name, float& value) {
        if (!spec.getattribute(name, oiio::TypeFloat, &value))
            throw InputError(file, std::string("attribute ") + name, "missing or not a float");
    };
    matrix(kViewFromWorld, camera.view_from_world);
    matrix(kClipFromView, camera.clip_from_view);
    number(kNear, camera.near);
    number(kFar, camera.far);
    camera.orthographic = camera.clip_from_view[3][3] == 1.0f && camera.clip_from_view[2][3] == 0.0f;

    for (std::size_t i = 0; i < mask.size(); ++i) {
        auto pixel = [&] {
            return "pixel (" + std::to_string(i % std::size_t(g.width)) + ", " +
                   std::to_string(i / std::size_t(g.width)) + ")";
        };
        if (mask[i] == 0.0f) {
            g.material[i] = PHONGCL_BACKGROUND;
            continue;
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
