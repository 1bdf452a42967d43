// A self-describing G-buffer: its materials named in the file and matched to the shading
// scene by name, a material channel stored as float or half, and the Python example of the
// README writing one that `phongcl shade` lights.
#include "support/test_runtime.h"
#include "cli_runner.h"
#include "errors.h"
#include "gbuffer/gbuffer_exr.h"
#include "gbuffer/gbuffer_materials.h"
#include "geometry/primitives.h"
#include "image/image_io.h"
#include "render/renderer.h"
#include "scene/scene.h"

#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace phongcl;
using phongcl::test::run_cli;
using Catch::Matchers::Contains;

namespace {

// Two spheres side by side, "red" on the left and "blue" on the right.
const char* const kTwoSpheres = R"({"image": {"width": 48, "height": 24},
    "materials": {"red": {"diffuse": [0.9, 0.1, 0.1]}, "blue": {"diffuse": [0.1, 0.1, 0.9]},
                  "blue twin": {"diffuse": [0.1, 0.1, 0.9]}},
    "lights": [{"position": [0, 0, 1, 0]}],
    "objects": [{"mesh": "sphere", "material": "red", "transform": {"translate": [-1.2, 0, 0]}},
                {"mesh": "sphere", "material": "blue", "transform": {"translate": [1.2, 0, 0]}}]})";

// A G-buffer of `width` pixels in one row, all covered, facing the eye, with these indices.
GBuffer row_of(const std::vector<std::uint32_t>& materials) {
    GBuffer g(int(materials.size()), 1);
    for (std::size_t i = 0; i < materials.size(); ++i) g.set(i, {0, 0, -2}, {0, 0, 1}, materials[i]);
    return g;
}

// Rewrites a G-buffer file with its material channel stored as `type` (FLOAT or HALF), keeping
// every attribute: holding the indices as whole numbers (as a tool writing floats would), or
// `normalized` as OpenImageIO converts UINT to float, k / 4294967295 (as oiiotool does).
void rewrite_material_channel(const fs::path& from, const fs::path& to, OIIO::TypeDesc type, bool normalized) {
    auto in = OIIO::ImageInput::open(from.string());
    REQUIRE(in);
    OIIO::ImageSpec spec = in->spec();
    const std::size_t channels = std::size_t(spec.nchannels), pixel_count = spec.image_pixels();
    std::vector<float> pixels(pixel_count * channels);
    REQUIRE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
    const std::size_t m = std::size_t(spec.channelindex("material"));
    std::vector<std::uint32_t> indices(pixel_count);
    REQUIRE(in->read_image(0, 0, int(m), int(m) + 1, OIIO::TypeDesc::UINT, indices.data()));
    if (!normalized)
        for (std::size_t i = 0; i < pixel_count; ++i)  // background's 4294967295 does not fit a half
            pixels[i * channels + m] = indices[i] == PHONGCL_BACKGROUND ? 0.0f : float(indices[i]);
    spec.channelformats.assign(channels, OIIO::TypeDesc::FLOAT);
    spec.channelformats[m] = type;
    auto out = OIIO::ImageOutput::create(to.string());
    REQUIRE(out);
    REQUIRE(out->open(to.string(), spec));
    REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
    REQUIRE(out->close());
}

std::string read_text(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

}  // namespace

TEST_CASE("A rendered G-buffer names its materials, and shading it matches them to the scene by name",
          "[gbuffer][materials]") {
    const Scene scene = parse_scene(kTwoSpheres, "two.json");
    const Frame frame = render_scene(test_runtime(), scene, RenderOptions{}, ShadeRequest{});
    REQUIRE(frame.material_names == std::vector<std::string>{"red", "blue"});
    // A scene that lists the same materials in another order, with no objects: the file's
    // names, not the scene's order or objects, say what each index means.
    const Scene reordered = parse_scene(R"({"materials": {"blue": {"diffuse": [0.1, 0.1, 0.9]},
        "green": {}, "red": {"diffuse": [0.9, 0.1, 0.1]}}, "lights": [{"position": [0, 0, 1, 0]}]})",
                                        "reordered.json");
    const MaterialTable table = materials_for_gbuffer(frame.gbuffer, frame.material_names, reordered, {}, "g.exr");
    REQUIRE(table.materials.size() == 2);
    CHECK(table.materials[0].diffuse == glm::vec3(0.9f, 0.1f, 0.1f));
    CHECK(table.materials[1].diffuse == glm::vec3(0.1f, 0.1f, 0.9f));

    const ShadedImage again = shade_saved_gbuffer(test_runtime(), frame.gbuffer, frame.camera, frame.material_names,
                                                  reordered, RenderOptions{}, ShadeRequest{}, "g.exr");
    REQUIRE(again.rgba8 == frame.image.rgba8);
}

TEST_CASE("Two materials with the same coefficients stay two names", "[gbuffer][materials]") {
    const Scene scene = parse_scene(R"({"materials": {"blue": {"diffuse": [0.1, 0.1, 0.9]},
                                                       "blue twin": {"diffuse": [0.1, 0.1, 0.9]}},
        "objects": [{"mesh": "sphere", "material": "blue"}, {"mesh": "sphere", "material": "blue twin"},
                    {"mesh": "sphere", "material": {"diffuse": [0.1, 0.1, 0.9]}}]})",
                                    "twins.json");
    const MaterialTable table = build_material_table(scene, std::vector<Mesh>(3, make_sphere(8)));
    CHECK(table.names == std::vector<std::string>{"blue", "blue twin", "objects[2].material"});
    CHECK(table.object_materials == std::vector<std::vector<std::uint32_t>>{{0}, {1}, {2}});
}

TEST_CASE("A name the scene lacks is reported with the file, the pixel and the name", "[gbuffer][materials]") {
    const Scene scene = parse_scene(kTwoSpheres, "two.json");
    // Pixel 2 uses "blu": unknown; "purple" is unknown too but no pixel uses it.
    const std::vector<Mesh> meshes(2, make_sphere(8));
    const GBuffer g = row_of({0, 0, 1, 0});
    CHECK_THROWS_WITH(materials_for_gbuffer(g, {"red", "blu", "purple"}, scene, meshes, "g.exr"),
                      Contains("g.exr") && Contains("pixel (2, 0)") && Contains("\"blu\"") &&
                          Contains("two.json") && Contains("did you mean blue?"));
    const MaterialTable table = materials_for_gbuffer(row_of({0, 0, 2, 0}), {"red", "purple", "blue twin"}, scene, meshes, "g.exr");
    CHECK(table.materials[2].diffuse == glm::vec3(0.1f, 0.1f, 0.9f));
    // An index past the names.
    CHECK_THROWS_WITH(materials_for_gbuffer(row_of({0, 3}), {"red", "blue"}, scene, meshes, "g.exr"),
                      Contains("pixel (1, 0)") && Contains("material 3 has no name"));
    // Without names, indices follow the scene's own table: two entries here.
    CHECK_THROWS_WITH(materials_for_gbuffer(row_of({0, 2}), {}, scene, meshes, "g.exr"),
                      Contains("pixel (1, 0)") && Contains("material 2"));
}

TEST_CASE("A material channel stored as float or half loads as the same indices; a fraction is refused",
          "[gbuffer][materials][exr]") {
    const phongcl::testing::TempFolder folder;
    const Scene scene = parse_scene(kTwoSpheres, "two.json");
    const Frame frame = render_scene(test_runtime(), scene, RenderOptions{}, ShadeRequest{});
    const fs::path saved = folder.path / "g.exr";
    save_gbuffer_exr(saved, frame.gbuffer, frame.camera, frame.material_names);
    struct Form {
        OIIO::TypeDesc type;
        bool normalized;
    };
    for (const Form& form : {Form{OIIO::TypeDesc::FLOAT, false}, Form{OIIO::TypeDesc::HALF, false},
                            Form{OIIO::TypeDesc::FLOAT, true}}) {
        INFO(form.type.c_str() << (form.normalized ? ", normalized" : ", whole numbers"));
        const fs::path rewritten = folder.path / "float.exr";
        rewrite_material_channel(saved, rewritten, form.type, form.normalized);
        const GBufferFile file = load_gbuffer_exr(rewritten);
        REQUIRE(file.gbuffer.material == frame.gbuffer.material);
        REQUIRE(file.material_names == frame.material_names);
    }

    // A fraction where the mask says covered.
    const fs::path bad = folder.path / "fraction.exr";
    OIIO::ImageSpec spec(2, 1, 8, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"P.X", "P.Y", "P.Z", "N.X", "N.Y", "N.Z", "material", "mask"};
    const glm::mat4 identity(1.0f);
    spec.attribute("phongcl:view_from_world", OIIO::TypeMatrix44, &identity[0][0]);
    spec.attribute("phongcl:clip_from_view", OIIO::TypeMatrix44, &identity[0][0]);
    spec.attribute("phongcl:near", 0.5f);
    spec.attribute("phongcl:far", 5.0f);
    // Two pixels: each a position, a normal facing the eye, a material value and a mask.
    auto load_two = [&](float material0, float mask0, float material1) {
        const float pixels[16] = {0, 0, -1, 0, 0, 1, material0, mask0, 0, 0, -1, 0, 0, 1, material1, 1};
        auto out = OIIO::ImageOutput::create(bad.string());
        REQUIRE(out->open(bad.string(), spec));
        REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, pixels));
        REQUIRE(out->close());
        const auto loaded = load_gbuffer_exr(bad).gbuffer.material;
        return std::vector<std::uint32_t>(loaded.begin(), loaded.end());
    };
    // A background pixel's value does not matter (NaN here); 1.5 is neither a whole number nor
    // an index normalized to [0, 1].
    CHECK_THROWS_WITH(load_two(std::nanf(""), 0, 1.5f), Contains(bad.string()) && Contains("pixel (1, 0)") &&
                                                           Contains("1.5") && Contains("not a material index"));
    // Normalized: index 3 as oiiotool writes it, and 0.75, which is 3221225471.25 normalized.
    const float three = float(3.0 / 4294967295.0);
    CHECK(load_two(three, 1, 0.0f) == std::vector<std::uint32_t>{3, 0});
    CHECK_THROWS_WITH(load_two(three, 1, 0.75f), Contains("pixel (1, 0)") && Contains("normalized"));
    CHECK(load_two(2.0f, 1, 7.0f) == std::vector<std::uint32_t>{2, 7});
}

TEST_CASE("A G-buffer that went through oiiotool shades as the original did", "[gbuffer][materials][cli]") {
    const phongcl::testing::TempFolder folder;
    const fs::path scene = folder.path / "two.json";
    std::ofstream(scene) << kTwoSpheres;
    const fs::path gbuffer = folder.path / "g.exr", copy = folder.path / "copy.exr";
    auto result = run_cli("render '" + scene.string() + "' -o '" + (folder.path / "a.png").string() + "' --gbuffer '" +
                          gbuffer.string() + "'");
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    REQUIRE(std::system(("oiiotool '" + gbuffer.string() + "' -o '" + copy.string() + "'").c_str()) == 0);
    {
        auto in = OIIO::ImageInput::open(copy.string());
        REQUIRE(in);
        // What the shading must cope with: oiiotool stored the material channel as float.
        REQUIRE(in->spec().channelformat(in->spec().channelindex("material")) == OIIO::TypeDesc::FLOAT);
    }
    result = run_cli("shade '" + copy.string() + "' --scene '" + scene.string() + "' -o '" +
                     (folder.path / "b.png").string() + "'");
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    const RgbImage a = read_rgb_image(folder.path / "a.png"), b = read_rgb_image(folder.path / "b.png");
    REQUIRE(a.rgb == b.rgb);
}

TEST_CASE("The README's Python example writes a G-buffer that phongcl shades", "[gbuffer][materials][cli]") {
    const fs::path examples = fs::path(PHONGCL_SOURCE_DIR) / "docs" / "examples";
    const std::string script = read_text(examples / "write_gbuffer.py");
    REQUIRE(script.size() > 500);
    // The README shows the script as it is here, so what it documents runs.
    REQUIRE(read_text(fs::path(PHONGCL_SOURCE_DIR) / "README.md").find(script) != std::string::npos);

    const phongcl::testing::TempFolder folder;
    const fs::path gbuffer = folder.path / "sphere.exr", image = folder.path / "sphere.exr.png";
    REQUIRE(std::system(("/usr/bin/python3 '" + (examples / "write_gbuffer.py").string() + "' '" + gbuffer.string() + "'")
                            .c_str()) == 0);
    const auto result = run_cli("shade '" + gbuffer.string() + "' --scene '" + (examples / "shade_gbuffer.json").string() +
                                "' -o '" + image.string() + "'");
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    const RgbImage shaded = read_rgb_image(image);
    REQUIRE(shaded.width == 64);
    // Pixel (16, 32): X = −1.5 + 3·16.5/64, Y = 1.5 − 3·32.5/64, on the sphere, left half (red).
    // N = (X, Y, √(1 − X² − Y²)); the light (1, 1, 2)/√6; diffuse 0.9·N·L, ambient 0.2·0.2.
    // The red material's highlight (R·V)^30 is below 10⁻⁴ there.
    const double X = -1.5 + 3.0 * 16.5 / 64, Y = 1.5 - 3.0 * 32.5 / 64, Z = std::sqrt(1 - X * X - Y * Y);
    const double n_dot_l = (X + Y + 2 * Z) / std::sqrt(6.0);
    const std::size_t left = (32 * 64 + 16) * 3;
    CHECK(shaded.rgb[left + 0] == Approx(std::round(255 * (0.04 + 0.9 * n_dot_l)) / 255).margin(1e-6));
    CHECK(shaded.rgb[left + 1] == Approx(std::round(255 * (0.04 + 0.1 * n_dot_l)) / 255).margin(1e-6));
    // Its mirror image (47, 32), on the right half: blue, and no highlight.
    const double n_dot_l_right = (-X + Y + 2 * Z) / std::sqrt(6.0);
    const std::size_t right = (32 * 64 + 47) * 3;
    CHECK(shaded.rgb[right + 2] == Approx(std::round(255 * (0.04 + 0.9 * n_dot_l_right)) / 255).margin(1e-6));
    CHECK(shaded.rgb[right + 1] == Approx(std::round(255 * (0.04 + 0.2 * n_dot_l_right)) / 255).margin(1e-6));
}
