// Stage 3, the G-buffer: hostile G-buffer files. Every camera attribute is validated, naming
// the attribute, and the size in the header is checked before any plane is allocated.
#include "gbuffer/gbuffer_exr.h"
#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <OpenImageIO/imageio.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <limits>

using namespace phongcl;
using phongcl::testing::TempFolder;

namespace {

struct CameraAttributes {
    glm::mat4 view = glm::lookAt(glm::vec3(0, 0, 5), glm::vec3(0), glm::vec3(0, 1, 0));
    glm::mat4 clip = glm::perspective(0.8f, 1.0f, 0.1f, 100.0f);
    float near = 0.1f;
    float far = 100.0f;
    bool near_as_int = false;
};

// A G-buffer file of width x height background pixels with the given camera attributes.
std::filesystem::path write_gbuffer(const TempFolder& folder, const CameraAttributes& camera, int width = 4,
                                    int height = 3) {
    const auto path = folder.path / "g.exr";
    const std::vector<std::string> channels = {"P.X", "P.Y", "P.Z", "N.X", "N.Y", "N.Z", "material", "mask"};
    OIIO::ImageSpec spec(width, height, 8, OIIO::TypeDesc::FLOAT);
    spec.channelnames = channels;
    spec.channelformats.assign(8, OIIO::TypeDesc::FLOAT);
    spec.channelformats[6] = OIIO::TypeDesc::UINT;
    spec.attribute("compression", "zip");
    spec.attribute("phongcl:view_from_world", OIIO::TypeMatrix44, &camera.view[0][0]);
    spec.attribute("phongcl:clip_from_view", OIIO::TypeMatrix44, &camera.clip[0][0]);
    if (camera.near_as_int) spec.attribute("phongcl:near", 1);
    else spec.attribute("phongcl:near", camera.near);
    spec.attribute("phongcl:far", camera.far);
    std::vector<unsigned char> pixels(std::size_t(width) * std::size_t(height) * 32, 0);
    auto out = OIIO::ImageOutput::create(path.string());
    REQUIRE(out);
    REQUIRE(out->open(path.string(), spec));
    REQUIRE(out->write_image(OIIO::TypeDesc::UNKNOWN, pixels.data()));
    REQUIRE(out->close());
    return path;
}

InputError gbuffer_error(const std::filesystem::path& path) {
    try {
        load_gbuffer_exr(path);
    } catch (const InputError& e) {
        CHECK(e.file() == path.string());
        return e;
    }
    FAIL("no InputError for " << path);
    throw std::logic_error("unreachable");
}

}  // namespace

TEST_CASE("A valid G-buffer file of background loads with its camera", "[gbuffer][robust]") {
    TempFolder folder;
    const GBufferFile file = load_gbuffer_exr(write_gbuffer(folder, {}));
    CHECK(file.gbuffer.width == 4);
    CHECK(file.camera.near == 0.1f);
    CHECK(file.camera.far == 100.0f);
}

TEST_CASE("Every G-buffer camera attribute is checked: finite, near < far, its type", "[gbuffer][robust]") {
    TempFolder folder;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    CameraAttributes c;

    c = {};
    c.near = nan;  // shaded every pixel NaN before
    InputError e = gbuffer_error(write_gbuffer(folder, c));
    CHECK(e.where() == "attribute phongcl:near");
    CHECK_THAT(e.reason(), Catch::Contains("is not finite"));

    c = {};
    c.far = 0.05f;  // accepted before
    e = gbuffer_error(write_gbuffer(folder, c));
    CHECK(e.where() == "attribute phongcl:far");
    CHECK_THAT(e.reason(), Catch::Contains("must be greater than near"));

    c = {};
    c.near = -1.0f;
    CHECK(gbuffer_error(write_gbuffer(folder, c)).where() == "attribute phongcl:near");

    c = {};
    c.view[3][1] = nan;  // was blamed on lights[0].position
    e = gbuffer_error(write_gbuffer(folder, c));
    CHECK(e.where() == "attribute phongcl:view_from_world");
    CHECK_THAT(e.reason(), Catch::Contains("element 13"));

    c = {};
    c.clip[2][2] = std::numeric_limits<float>::infinity();
    CHECK(gbuffer_error(write_gbuffer(folder, c)).where() == "attribute phongcl:clip_from_view");

    c = {};
    c.near_as_int = true;
    e = gbuffer_error(write_gbuffer(folder, c));
    CHECK(e.where() == "attribute phongcl:near");
    CHECK_THAT(e.reason(), Catch::Contains("must be a float, is int"));
}

TEST_CASE("A G-buffer's view_from_world must be orthonormal (a rotation, or a mirror) and a translation", "[gbuffer][robust]") {
    // Each of these was read, then blamed on the scene's first light at shading time.
    TempFolder folder;
    const std::string where = "attribute phongcl:view_from_world";
    CameraAttributes c;

    c.view = glm::mat4(0.0f);
    InputError e = gbuffer_error(write_gbuffer(folder, c));
    CHECK(e.where() == where);
    CHECK_THAT(e.reason(), Catch::Contains("its 3x3 part is singular (determinant 0)"));

    for (int k = 0; k < 16; ++k) (&c.view[0][0])[k] = 3e38f;
    CHECK_THAT(gbuffer_error(write_gbuffer(folder, c)).reason(), Catch::Contains("singular"));

    c = {};
    c.view = glm::scale(c.view, glm::vec3(3e38f));
    e = gbuffer_error(write_gbuffer(folder, c));
    CHECK(e.where() == where);
    CHECK_THAT(e.reason(), Catch::Contains("not a rotation or a mirror: its columns have lengths 3e+38, 3e+38, 3e+38"));

    c = {};
    c.view = glm::scale(c.view, glm::vec3(1.0f, 1.0f, 1.01f));  // a 1% stretch along z
    CHECK_THAT(gbuffer_error(write_gbuffer(folder, c)).reason(), Catch::Contains("differs from the identity by 0.0201 (at most 0.001)"));

    c = {};
    c.view[1][3] = 0.5f;
    CHECK_THAT(gbuffer_error(write_gbuffer(folder, c)).reason(), Catch::Contains("its last row is 0 0.5 0 1, not 0 0 0 1"));

    // An eye far from the world's origin is a camera a scene may have, not a bad file.
    c = {};
    c.view[3][0] = 3e38f;
    CHECK(load_gbuffer_exr(write_gbuffer(folder, c)).camera.view_from_world == c.view);

    // Any look-at passes, as does a mirror (an orthonormal matrix of determinant -1) and a
    // rotation rounded to half precision.
    c = {};
    c.view = glm::lookAt(glm::vec3(1e6f, -3e5f, 7e5f), glm::vec3(1, 2, 3), glm::vec3(0.3f, 1, -0.2f));
    CHECK(load_gbuffer_exr(write_gbuffer(folder, c)).camera.view_from_world == c.view);
    c.view = glm::scale(glm::mat4(1.0f), glm::vec3(1, 1, -1));
    CHECK(load_gbuffer_exr(write_gbuffer(folder, c)).camera.view_from_world == c.view);
    c.view = glm::rotate(glm::mat4(1.0f), 0.7f, glm::vec3(0, 1, 0));
    c.view[0][0] += 4e-4f;
    CHECK(load_gbuffer_exr(write_gbuffer(folder, c)).camera.view_from_world == c.view);
}

TEST_CASE("A G-buffer larger than the limit is refused from its header, naming the memory", "[gbuffer][robust]") {
    TempFolder folder;
    const InputError e = gbuffer_error(write_gbuffer(folder, {}, 17000, 2));
    CHECK(e.where() == "data window");
    CHECK_THAT(e.reason(), Catch::Contains("17000x2 pixels: a G-buffer may be at most 16384x16384"));
    CHECK_THAT(e.reason(), Catch::Contains("MiB of memory to load"));
}

TEST_CASE("Only a regular file is read as a G-buffer", "[gbuffer][robust]") {
    CHECK_THAT(gbuffer_error("/dev/zero").reason(), Catch::Contains("is a character device, not a regular G-buffer file"));
    TempFolder folder;
    CHECK_THAT(gbuffer_error(folder.path).reason(), Catch::Contains("is a directory"));
}

TEST_CASE("An attribute whose size passes the end of the file is refused before OpenEXR allocates it", "[gbuffer][robust]") {
    // Found by fuzz/fuzz_gbuffer: a 7 KB file whose Software string claims 1.9 GB; OpenEXR
    // allocated that much before finding the file too short.
    const InputError e = gbuffer_error(PHONGCL_TEST_DATA_DIR "/fuzz/gbuffer_attribute_past_end.exr");
    CHECK(e.where() == "attribute Software");
    CHECK_THAT(e.reason(), Catch::Contains("claims 1979711580 bytes of string, more than the 6750 bytes left"));
    CHECK_THAT(e.reason(), Catch::Contains("a damaged or truncated OpenEXR file"));
}
