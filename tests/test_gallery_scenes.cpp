// Tests, scenes: every committed scene file loads, renders, and the kernels' picture of it is the
// reference's to one 8-bit step, so what the gallery shows is what the equation gives.
#include "support/test_runtime.h"
#include "render/renderer.h"
#include "scene/scene.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace phongcl;

namespace {

std::vector<fs::path> scene_files(const fs::path& dir) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

int channel(std::uint32_t rgba8, int c) { return int(rgba8 >> (8 * c) & 0xFFu); }

}  // namespace

TEST_CASE("Every scene in scenes/ and scenes/lecture/ loads", "[scenes]") {
    const auto gallery = scene_files(PHONGCL_SCENE_DIR);
    const auto lecture = scene_files(fs::path(PHONGCL_SCENE_DIR) / "lecture");
    CHECK(gallery.size() >= 6);  // default, teapot, bunny, spot, fandisk, many_lights
    CHECK(lecture.size() >= 13);
    for (const auto* files : {&gallery, &lecture})
        for (const fs::path& file : *files) {
            INFO(file);
            CHECK_NOTHROW(load_scene(file));
        }
}

TEST_CASE("The mesh and many-light scenes render through the kernels within one 8-bit step of the reference",
          "[scenes]") {
    const std::string name =
        GENERATE("teapot.json", "teapot_open.json", "bunny.json", "spot.json", "fandisk.json", "many_lights.json");
    INFO(name);
    Scene scene = load_scene(fs::path(PHONGCL_SCENE_DIR) / name);
    // Half size: the reference is single-threaded, and every pixel is compared.
    scene.image.width /= 2;
    scene.image.height /= 2;
    const ShadeRequest request{true, false, true};
    RenderOptions kernels, reference;
    kernels.method = ShadingMethod::phong;
    reference.method = ShadingMethod::reference;
    const Frame fast = render_scene(test_runtime(), scene, kernels, request);
    const Frame exact = render_scene(test_runtime(), scene, reference, request);
    REQUIRE(fast.image.pixel_count() == exact.image.pixel_count());

    std::size_t covered = 0;
    for (std::size_t i = 0; i < fast.image.pixel_count(); ++i) {
        covered += fast.gbuffer.covered(i);
        INFO("pixel " << i);
        REQUIRE(std::isfinite(fast.image.red[i]));
        REQUIRE(std::isfinite(fast.image.green[i]));
        REQUIRE(std::isfinite(fast.image.blue[i]));
        for (int c = 0; c < 3; ++c)
            REQUIRE(std::abs(channel(fast.image.rgba8[i], c) - channel(exact.image.rgba8[i], c)) <= 1);
    }
    // Each scene is framed so its subject fills a good part of the picture.
    CHECK(covered > fast.image.pixel_count() / 8);
}
