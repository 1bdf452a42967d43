// Tests for stage 3, the G-buffer: the OpenEXR file format.
#include "gbuffer/gbuffer_exr.h"
#include "geometry/primitives.h"
#include "support/raster_fixtures.h"

#include <catch2/catch.hpp>

#include <OpenImageIO/imageio.h>

#include <cstring>
#include <filesystem>
#include <string>

using namespace phongcl;
using namespace phongcl::testing;
using Catch::Matchers::Contains;

namespace {

std::filesystem::path temporary_folder() {
    const auto folder = std::filesystem::temp_directory_path() / "phongcl-test-gbuffer-exr";
    std::filesystem::create_directories(folder);
    return folder;
}

// Whether `folder` holds a writer's temporary (".phongcl-PID-N.tmp", temp_files.h).
bool holds_temporary(const std::filesystem::path& folder) {
    if (!std::filesystem::exists(folder)) return false;
    for (const auto& entry : std::filesystem::directory_iterator(folder))
        if (entry.path().filename().string().rfind(".phongcl-", 0) == 0) return true;
    return false;
}

template <class Plane>
bool same_bits(const Plane& a, const Plane& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

// A real frame: a sphere and a box over background, from an oblique camera.
struct Rendered {
    GBuffer gbuffer;
    CameraTransforms camera;
    std::vector<std::string> material_names;
};

Rendered rendered_frame() {
    Scene scene = camera_scene(97, 61, {2.0f, 1.5f, 4.0f}, {0, 0, 0}, 40.0f, 0.25f, 30.0f);
    scene.objects.push_back(object_with(CullFace::back));
    Transform shifted;
    shifted.translate = {1.2f, -0.5f, -1.0f};
    shifted.scale = {0.5f, 0.8f, 0.5f};
    scene.objects.push_back(object_with(CullFace::none, shifted));
    const std::vector<Mesh> meshes{make_sphere(40), make_box()};
    const ViewGeometry view = transform_to_view(scene, meshes, {{3}, {7}});
    return {rasterize_gbuffer(view), view.camera, {"m0", "m1", "m2", "sphere's", "m4", "m5", "m6", "box, \"inline\""}};
}

// Writes an EXR with the given channels (all FLOAT, except `uint_channel`) and attributes.
void write_exr(const std::filesystem::path& path, const std::vector<std::string>& channels, bool with_camera,
               const std::string& uint_channel = "material") {
    OIIO::ImageSpec spec(4, 3, int(channels.size()), OIIO::TypeDesc::FLOAT);
    spec.channelnames = channels;
    spec.channelformats.assign(channels.size(), OIIO::TypeDesc::FLOAT);
    for (std::size_t c = 0; c < channels.size(); ++c)
        if (channels[c] == uint_channel) spec.channelformats[c] = OIIO::TypeDesc::UINT;
    if (with_camera) {
        const glm::mat4 identity(1.0f);
        spec.attribute("phongcl:view_from_world", OIIO::TypeMatrix44, &identity[0][0]);
        spec.attribute("phongcl:clip_from_view", OIIO::TypeMatrix44, &identity[0][0]);
        spec.attribute("phongcl:near", 0.5f);
    }
    std::vector<unsigned char> pixels(12 * channels.size() * 4, 0);  // zeros: background, mask 0
    auto out = OIIO::ImageOutput::create(path.string());
    REQUIRE(out);
    REQUIRE(out->open(path.string(), spec));
    REQUIRE(out->write_image(OIIO::TypeDesc::UNKNOWN, pixels.data()));
    REQUIRE(out->close());
}

}  // namespace

TEST_CASE("A G-buffer saved to OpenEXR and loaded back is bit-identical, camera included", "[gbuffer][exr]") {
    const Rendered frame = rendered_frame();
    const GBuffer& g = frame.gbuffer;
    REQUIRE(covered_count(g) > 500);
    REQUIRE(covered_count(g) < g.pixel_count());
    const auto path = temporary_folder() / "round-trip.exr";
    save_gbuffer_exr(path, g, frame.camera, frame.material_names);
    REQUIRE_FALSE(holds_temporary(path.parent_path()));

    const GBufferFile loaded = load_gbuffer_exr(path);
    const GBuffer& h = loaded.gbuffer;
    REQUIRE(h.width == g.width);
    REQUIRE(h.height == g.height);
    REQUIRE(same_bits(h.pos_x, g.pos_x));
    REQUIRE(same_bits(h.pos_y, g.pos_y));
    REQUIRE(same_bits(h.pos_z, g.pos_z));
    REQUIRE(same_bits(h.normal_x, g.normal_x));
    REQUIRE(same_bits(h.normal_y, g.normal_y));
    REQUIRE(same_bits(h.normal_z, g.normal_z));
    REQUIRE(same_bits(h.material, g.material));
    REQUIRE(std::memcmp(&loaded.camera.view_from_world, &frame.camera.view_from_world, sizeof(glm::mat4)) == 0);
    REQUIRE(std::memcmp(&loaded.camera.clip_from_view, &frame.camera.clip_from_view, sizeof(glm::mat4)) == 0);
    REQUIRE(loaded.camera.near == frame.camera.near);
    REQUIRE(loaded.camera.far == frame.camera.far);
    REQUIRE_FALSE(loaded.camera.orthographic);
    REQUIRE(loaded.material_names == frame.material_names);
}

TEST_CASE("The saved file has the documented channels, types and mask", "[gbuffer][exr]") {
    const Rendered frame = rendered_frame();
    const auto path = temporary_folder() / "layout.exr";
    save_gbuffer_exr(path, frame.gbuffer, frame.camera, frame.material_names);
    auto in = OIIO::ImageInput::open(path.string());
    REQUIRE(in);
    const OIIO::ImageSpec& spec = in->spec();
    REQUIRE(spec.nchannels == 8);
    for (const char* name : {"P.X", "P.Y", "P.Z", "N.X", "N.Y", "N.Z", "mask"}) {
        INFO(name);
        REQUIRE(spec.channelindex(name) >= 0);
        REQUIRE(spec.channelformat(spec.channelindex(name)) == OIIO::TypeDesc::FLOAT);
    }
    REQUIRE(spec.channelformat(spec.channelindex("material")) == OIIO::TypeDesc::UINT);
    std::vector<float> mask(frame.gbuffer.pixel_count());
    const int m = spec.channelindex("mask");
    REQUIRE(in->read_image(0, 0, m, m + 1, OIIO::TypeDesc::FLOAT, mask.data()));
    for (std::size_t i = 0; i < mask.size(); ++i) REQUIRE(mask[i] == (frame.gbuffer.covered(i) ? 1.0f : 0.0f));
}

TEST_CASE("Loading a G-buffer file without a required channel names the file and the channel", "[gbuffer][exr]") {
    const auto path = temporary_folder() / "missing-channel.exr";
    write_exr(path, {"P.X", "P.Y", "P.Z", "N.X", "N.Z", "material", "mask"}, true);
    REQUIRE_THROWS_WITH(load_gbuffer_exr(path), Contains(path.string()) && Contains("N.Y") && Contains("missing"));
    write_exr(path, {"P.X", "P.Y", "P.Z", "N.X", "N.Y", "N.Z", "material"}, true);
    REQUIRE_THROWS_WITH(load_gbuffer_exr(path), Contains("mask"));
}

TEST_CASE("Loading a G-buffer file without its camera is rejected, naming the attribute", "[gbuffer][exr]") {
    const auto path = temporary_folder() / "bad-types.exr";
    write_exr(path, {"P.X", "P.Y", "P.Z", "N.X", "N.Y", "N.Z", "material", "mask"}, false);
    REQUIRE_THROWS_WITH(load_gbuffer_exr(path), Contains("phongcl:view_from_world"));
    // All present but far.
    write_exr(path, {"P.X", "P.Y", "P.Z", "N.X", "N.Y", "N.Z", "material", "mask"}, true);
    REQUIRE_THROWS_WITH(load_gbuffer_exr(path), Contains("phongcl:far"));
    REQUIRE_THROWS_AS(load_gbuffer_exr(temporary_folder() / "does-not-exist.exr"), InputError);
}

TEST_CASE("Saving a G-buffer where it cannot be written fails and leaves nothing behind", "[gbuffer][exr]") {
    const Rendered frame = rendered_frame();
    const auto path = temporary_folder() / "no-such-folder" / "g.exr";
    REQUIRE_THROWS_WITH(save_gbuffer_exr(path, frame.gbuffer, frame.camera, frame.material_names), Contains(path.string()));
    REQUIRE_FALSE(std::filesystem::exists(path));
    REQUIRE_FALSE(holds_temporary(temporary_folder()));
}
