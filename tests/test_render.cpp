// The pipeline end to end: scene files in, images out, through the library and the CLI.
#include "support/test_runtime.h"
#include "cli_runner.h"
#include "errors.h"
#include "gbuffer/gbuffer_exr.h"
#include "image/image_io.h"
#include "render/renderer.h"
#include "scene/scene.h"

#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace phongcl;
using phongcl::test::run_cli;

namespace {

const fs::path kDefaultScene = fs::path(PHONGCL_SCENE_DIR) / "default.json";

// The default scene at a size small enough for the reference to shade quickly.
Scene small_default_scene() {
    Scene scene = load_scene(kDefaultScene);
    scene.image.width = 240;
    scene.image.height = 135;
    return scene;
}

std::size_t pixels_not_background(const ShadedImage& image, const glm::vec3& background) {
    const std::uint32_t bg = pack_rgba8(background.r, background.g, background.b);
    std::size_t count = 0;
    for (std::uint32_t p : image.rgba8) count += p != bg;
    return count;
}

}  // namespace

TEST_CASE("the default scene renders with every method to an image that is mostly not background", "[render]") {
    const Scene scene = small_default_scene();
    for (const char* name : {"phong", "gouraud", "flat", "reference"}) {
        INFO("method " << name);
        RenderOptions options;
        options.method = *shading_method_from_name(name);
        const Frame frame = render_scene(test_runtime(), scene, options, ShadeRequest{true, false, true});
        REQUIRE(frame.image.width == 240);
        REQUIRE(frame.image.height == 135);
        // The floor, the teapot and the spheres fill well over half the frame.
        CHECK(pixels_not_background(frame.image, scene.image.background) > frame.image.pixel_count() / 2);
        for (std::size_t i = 0; i < frame.image.pixel_count(); ++i) {
            REQUIRE(std::isfinite(frame.image.red[i]));
            REQUIRE(frame.image.red[i] >= 0.0f);
            REQUIRE(frame.image.red[i] <= 1.0f);
        }
    }
}

TEST_CASE("the kernels' render of the default scene matches the reference's to one 8-bit step", "[render]") {
    const Scene scene = small_default_scene();
    RenderOptions kernel, reference;
    reference.method = ShadingMethod::reference;
    const Frame a = render_scene(test_runtime(), scene, kernel, ShadeRequest{true, false, true});
    const Frame b = render_scene(test_runtime(), scene, reference, ShadeRequest{true, false, true});
    std::size_t differing = 0;
    for (std::size_t i = 0; i < a.image.pixel_count(); ++i) {
        REQUIRE(std::abs(a.image.red[i] - b.image.red[i]) < 1.0f / 65536);
        REQUIRE(std::abs(a.image.green[i] - b.image.green[i]) < 1.0f / 65536);
        REQUIRE(std::abs(a.image.blue[i] - b.image.blue[i]) < 1.0f / 65536);
        differing += a.image.rgba8[i] != b.image.rgba8[i];
    }
    // A float and a double sum may round to different 8-bit steps only at a half-step boundary.
    CHECK(differing <= a.image.pixel_count() / 10000 + 1);
}

TEST_CASE("Gouraud lights the vertices: where a vertex lands on a pixel, Phong and Gouraud agree there", "[render]") {
    // One big flat square, head-on, under a directional light: N·L is the same everywhere, so
    // per-vertex and per-pixel lighting must give the same color over the whole square.
    const std::string text = R"({
        "image": {"width": 64, "height": 64},
        "camera": {"eye": [0, 5, 0], "target": [0, 0, 0], "up": [0, 0, -1], "ortho": [-2, 2, -2, 2]},
        "lights": [{"position": [0, 1, 0, 0], "specular": [0, 0, 0]}],
        "objects": [{"mesh": "plane", "material": {"diffuse": [0.5, 0.25, 0.75]}}]})";
    const Scene scene = parse_scene(text, "square.json");
    RenderOptions phong, gouraud, flat;
    gouraud.method = ShadingMethod::gouraud;
    flat.method = ShadingMethod::flat;
    const ShadeRequest request{true, false, true};
    const Frame p = render_scene(test_runtime(), scene, phong, request);
    const Frame g = render_scene(test_runtime(), scene, gouraud, request);
    const Frame f = render_scene(test_runtime(), scene, flat, request);
    // Inside the square: A·ka + Id·kd·1 = 0.2·0.2 + kd.
    const std::size_t centre = 32 * 64 + 32;
    CHECK(p.image.red[centre] == Approx(0.04 + 0.5).margin(1e-6));
    CHECK(p.image.blue[centre] == Approx(0.04 + 0.75).margin(1e-6));
    for (std::size_t i = 0; i < p.image.pixel_count(); ++i) {
        CHECK(g.image.rgba8[i] == p.image.rgba8[i]);
        CHECK(f.image.rgba8[i] == p.image.rgba8[i]);
    }
}

TEST_CASE("render writes the image and the G-buffer, and shade of that G-buffer gives the same image", "[render][cli]") {
    const phongcl::testing::TempFolder folder;
    const fs::path& dir = folder.path;
    const std::string scene = kDefaultScene.string();
    const auto render = run_cli("render '" + scene + "' -o '" + (dir / "r.exr").string() + "' --width 200 --height 120 --gbuffer '" +
                                (dir / "g.exr").string() + "'");
    REQUIRE(render.exit_code == 0);
    CHECK(render.output.find("wrote") != std::string::npos);
    const auto shade = run_cli("shade '" + (dir / "g.exr").string() + "' --scene '" + scene + "' -o '" +
                               (dir / "s.exr").string() + "'");
    REQUIRE(shade.exit_code == 0);
    const RgbImage r = read_rgb_image(dir / "r.exr");
    const RgbImage s = read_rgb_image(dir / "s.exr");
    REQUIRE(r.width == 200);
    REQUIRE(r.height == 120);
    REQUIRE(r.rgb.size() == s.rgb.size());
    for (std::size_t i = 0; i < r.rgb.size(); ++i) REQUIRE(r.rgb[i] == s.rgb[i]);
    CHECK(run_cli("compare '" + (dir / "r.exr").string() + "' '" + (dir / "s.exr").string() + "'").exit_code == 0);
}

TEST_CASE("a bad scene exits 2 naming the file and key, and writes nothing", "[render][cli]") {
    const phongcl::testing::TempFolder folder;
    const fs::path& dir = folder.path;
    {
        std::ofstream bad(dir / "bad.json");
        bad << R"({"lights": [{"spotCutoff": 120}]})";
    }
    const auto result = run_cli("render '" + (dir / "bad.json").string() + "' -o '" + (dir / "out.png").string() + "'");
    CHECK(result.exit_code == 2);
    CHECK(result.output.find("bad.json") != std::string::npos);
    CHECK(result.output.find("lights[0].spotCutoff") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out.png"));
}

TEST_CASE("a render to a folder that does not exist fails cleanly and leaves nothing", "[render][cli]") {
    const phongcl::testing::TempFolder folder;
    const fs::path& dir = folder.path;
    const fs::path target = dir / "no" / "such" / "folder" / "out.png";
    const auto result = run_cli("render '" + kDefaultScene.string() + "' -o '" + target.string() + "' --width 32 --height 32");
    CHECK(result.exit_code == 2);
    CHECK(result.output.find(target.string()) != std::string::npos);
    CHECK(fs::is_empty(dir));
}

TEST_CASE("a saved G-buffer whose materials the scene lacks is refused", "[render]") {
    GBuffer gbuffer(2, 1);
    gbuffer.material[1] = 7;
    gbuffer.normal_z[1] = 1.0f;
    gbuffer.pos_z[1] = -1.0f;
    const Scene scene = parse_scene(R"({"objects": [{"mesh": "sphere"}]})", "one.json");
    CHECK_THROWS_AS(shade_saved_gbuffer(test_runtime(), gbuffer, CameraTransforms{}, {}, scene, RenderOptions{}, ShadeRequest{}, "g.exr"),
                    InputError);
}

TEST_CASE("The --kernel option picks the kernel variant: fast math renders the default scene as the exact kernel does, "
          "Schlick's power visibly not",
          "[render][cli]") {
    const phongcl::testing::TempFolder folder;
    const fs::path& dir = folder.path;
    const std::string scene = kDefaultScene.string();
    auto render = [&](const std::string& kernel) {
        const fs::path out = dir / (kernel + ".png");
        const auto result =
            run_cli("render '" + scene + "' -o '" + out.string() + "' --width 240 --height 135 --kernel " + kernel);
        INFO(result.output);
        REQUIRE(result.exit_code == 0);
        CHECK(result.output.find("kernel " + kernel) != std::string::npos);
        return out.string();
    };
    const std::string exact = render("exact");
    // compare exits 0 when no pixel differs by more than one 8-bit step, 1 otherwise.
    CHECK(run_cli("compare '" + exact + "' '" + render("fast-math") + "'").exit_code == 0);
    CHECK(run_cli("compare '" + exact + "' '" + render("power-exp2-log2") + "'").exit_code == 0);
    CHECK(run_cli("compare '" + exact + "' '" + render("power-schlick") + "'").exit_code == 1);
}

TEST_CASE("an unknown --kernel, or one with the reference method, exits 2 naming the choices", "[render][cli]") {
    const std::string scene = kDefaultScene.string();
    const auto unknown = run_cli("render '" + scene + "' -o /tmp/never.png --kernel fastest");
    CHECK(unknown.exit_code == 2);
    CHECK(unknown.output.find("fastest") != std::string::npos);
    CHECK(unknown.output.find("power-schlick") != std::string::npos);
    const auto reference = run_cli("render '" + scene + "' -o /tmp/never.png --method reference --kernel fast-math");
    CHECK(reference.exit_code == 2);
    CHECK(reference.output.find("runs no kernel") != std::string::npos);
    CHECK_FALSE(fs::exists("/tmp/never.png"));
}
