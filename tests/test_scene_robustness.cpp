// Stage 1, the scene: hostile scene files. Large objects read in O(n log n), nesting and file
// size are bounded before anything is allocated, and nothing may follow the JSON value.
#include "geometry/scene_meshes.h"
#include "scene/obj_loader.h"
#include "scene/scene.h"
#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>

#include <sys/stat.h>

using namespace phongcl;
using phongcl::testing::TempFolder;

namespace {

InputError scene_error(const std::string& text) {
    try {
        parse_scene(text, "hostile.json");
    } catch (const InputError& e) {
        CHECK(e.file() == "hostile.json");
        return e;
    }
    FAIL("no InputError for a scene of " << text.size() << " bytes");
    throw std::logic_error("unreachable");
}

InputError load_error(const std::filesystem::path& path) {
    try {
        load_scene(path);
    } catch (const InputError& e) {
        CHECK(e.file() == path.string());
        return e;
    }
    FAIL("no InputError for " << path);
    throw std::logic_error("unreachable");
}

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

TEST_CASE("A scene with 300,000 named materials reads in about a second, in file order", "[scene][robust]") {
    // nlohmann's ordered objects searched every earlier key on each insert: 100,000 materials
    // took 33 s, 300,000 would take minutes.
    const int count = 300000;
    std::string text = R"({"materials": {)";
    for (int i = 0; i < count; ++i) text += (i ? ",\"m" : "\"m") + std::to_string(i) + "\":{\"shininess\":" + std::to_string(i % 128) + "}";
    text += R"(}, "objects": [{"mesh": "sphere", "material": "m299999"}, {"mesh": "box", "material": "m7"}]})";
    const auto start = std::chrono::steady_clock::now();
    const Scene scene = parse_scene(text, "many.json");
    const double seconds = seconds_since(start);
    REQUIRE(scene.material_names.size() == std::size_t(count));
    CHECK(scene.material_names[12345] == "m12345");
    CHECK(scene.materials[12345].shininess == float(12345 % 128));
    CHECK(scene.objects[0].material == count - 1);
    CHECK(scene.objects[1].material == 7);
    CHECK(seconds < 20.0);  // about 1 s on two cores; quadratic reading took minutes
}

TEST_CASE("A duplicate key is refused with its path, not silently overwritten", "[scene][robust]") {
    const InputError error = scene_error(R"({"camera": {"fovy": 30, "near": 1, "fovy": 60}})");
    CHECK(error.where() == "camera.fovy");
    CHECK_THAT(error.reason(), Catch::Contains("duplicate key"));
    CHECK(scene_error(R"({"materials": {"a": {}, "b": {}, "a": {}}})").where() == "materials.a");
}

TEST_CASE("Nesting deeper than the limit is refused before the reader recurses", "[scene][robust]") {
    const std::string deep = "{\"objects\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
    const InputError error = scene_error(deep);
    CHECK_THAT(error.reason(), Catch::Contains("nested more than 64 levels"));
    CHECK_THAT(error.where(), Catch::StartsWith("objects[0][0][0]"));
}

TEST_CASE("Nothing may follow the scene's JSON value, not even after a NUL byte", "[scene][robust]") {
    const InputError nul = scene_error(std::string("{}\n\0garbage{", 12));
    CHECK(nul.where() == "line 2, column 1");
    CHECK_THAT(nul.reason(), Catch::Contains("NUL byte"));
    const InputError trailing = scene_error("{\"image\": {}}\n{\"image\": {}}\n");
    CHECK(trailing.where() == "line 2, column 1");
    CHECK_THAT(trailing.reason(), Catch::Contains("invalid JSON"));
}

TEST_CASE("A number too large for a double is named by its key, as one too large for a float is", "[scene][robust]") {
    // nlohmann refuses 1e999 while lexing, before the reader sees the key's value: the message
    // named only a line and column, where 1e39 at the same place names the key.
    const InputError overflow = scene_error(R"({"materials":{"m":{"shininess":1e999}}})");
    CHECK(overflow.where() == "materials.m.shininess");
    CHECK(overflow.reason() ==
          "must be a finite number, got 1e999, too large even for a double (line 1, column 32)");
    CHECK(scene_error(R"({"materials":{"m":{"shininess":1e39}}})").where() == "materials.m.shininess");
    const std::pair<const char*, const char*> keys[] = {
        {R"({"image": {"width": 1e999}})", "image.width"},
        {R"({"camera": {"fovy": -1e999}})", "camera.fovy"},
        {R"({"camera": {"eye": [0, 1E400, 0]}})", "camera.eye[1]"},
        {R"({"objects": [{"mesh": "box"}, {"mesh": "box", "transform": {"translate": [1, 2, 3e999]}}]})",
         "objects[1].transform.translate[2]"},
        {R"({"lights": [{"spotCutoff": 1e999}]})", "lights[0].spotCutoff"},
        {R"({"lights": [{}, {"quadraticAttenuation": 5e308}]})", "lights[1].quadraticAttenuation"},
        {R"({"animation": {"camera": [{"time": 0, "eye": [1e999, 0, 0]}]}})", "animation.camera[0].eye[0]"},
    };
    for (const auto& [text, key] : keys) {
        INFO(text);
        const InputError error = scene_error(text);
        CHECK(error.where() == key);
        CHECK_THAT(error.reason(), Catch::Contains("too large even for a double (line 1, column "));
        CHECK_THAT(error.reason(), !Catch::Contains("float"));  // image.width wants a whole number
    }
    // No key to name at the root; where an object expects a key, a number is a syntax error.
    const InputError root = scene_error("1e999");
    CHECK(root.where() == "line 1, column 1");
    CHECK(root.reason() == "number overflow: 1e999 is too large for a double");
    const InputError as_key = scene_error(R"({"image": {}, 1e999: 1})");
    CHECK(as_key.where() == "line 1, column 19");
    CHECK_THAT(as_key.reason(), Catch::StartsWith("invalid JSON: syntax error while parsing object key"));
}

TEST_CASE("Only a regular scene file of bounded size is read", "[scene][robust]") {
    TempFolder folder;
    CHECK_THAT(load_error("/dev/zero").reason(), Catch::Contains("is a character device, not a regular scene file"));
    const auto link = folder.path / "zero.json";
    std::filesystem::create_symlink("/dev/zero", link);
    CHECK_THAT(load_error(link).reason(), Catch::Contains("is a character device"));
    const auto fifo = folder.path / "pipe.json";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    CHECK_THAT(load_error(fifo).reason(), Catch::Contains("is a FIFO (named pipe)"));
    CHECK_THAT(load_error(folder.path).reason(), Catch::Contains("is a directory"));
    // A sparse file: 65 MiB long, nothing written.
    const auto big = folder.write("big.json", "{}");
    std::filesystem::resize_file(big, std::uintmax_t(65) << 20);
    CHECK_THAT(load_error(big).reason(), Catch::Contains("65.0 MiB, more than the limit of 64.0 MiB"));
}

TEST_CASE("A directory or FIFO given as a mesh is named as what it is", "[scene][robust]") {
    TempFolder folder;
    std::filesystem::create_directories(folder.path / "dir.obj");
    const auto fifo = folder.path / "pipe.obj";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    const auto scene = folder.write("s.json", R"({"objects": [{"mesh": "dir.obj"}]})");
    InputError error = load_error(scene);
    CHECK(error.where() == "objects[0].mesh");
    CHECK_THAT(error.reason(), Catch::Contains("dir.obj is a directory, not an OBJ file"));
    folder.write("s.json", R"({"objects": [{"mesh": "pipe.obj"}]})");
    error = load_error(scene);
    CHECK_THAT(error.reason(), Catch::Contains("pipe.obj is a FIFO (named pipe), not an OBJ file"));
}

TEST_CASE("Primitives whose triangles would pass the limit are refused before they are built", "[scene][robust]") {
    // 20 boxes at tessellation 1024 reached 6 GB before.
    std::string objects;
    for (int i = 0; i < 20; ++i) objects += std::string(i ? "," : "") + R"({"mesh": "box", "tessellation": 1024})";
    const Scene scene = parse_scene(R"({"objects": [)" + objects + "]}", "boxes.json");
    try {
        build_scene_meshes(scene, load_obj);
        FAIL("no error for 20 boxes at tessellation 1024");
    } catch (const InputError& e) {
        CHECK(e.where() == "objects[2].tessellation");  // 3 x 12,582,912 > 33,554,432
        CHECK_THAT(e.reason(), Catch::Contains("37748736 triangles, pass the limit of 33554432"));
        CHECK_THAT(e.reason(), Catch::Contains("GiB"));
    }
    // Two of them fit.
    const Scene two = parse_scene(R"({"objects": [{"mesh": "box", "tessellation": 4}, {"mesh": "plane", "tessellation": 3}]})",
                                  "two.json");
    const auto meshes = build_scene_meshes(two, load_obj);
    CHECK(meshes[0].triangles.size() == 6 * 2 * 16);
    CHECK(meshes[1].triangles.size() == 2 * 9);
}

TEST_CASE("A camera whose float math overflows or loses all depth precision is refused by its key", "[scene][robust]") {
    InputError e = scene_error(R"({"camera": {"near": 1e-8}})");  // rendered only background
    CHECK(e.where() == "camera.near");
    CHECK_THAT(e.reason(), Catch::Contains("far / near = 1e+10 leaves a float depth no precision"));
    CHECK_NOTHROW(parse_scene(R"({"camera": {"near": 1e-4}})", "fine.json"));

    e = scene_error(R"({"camera": {"eye": [3e38, 0, 0], "target": [-3e38, 0, 0]}})");  // was "parallel"
    CHECK(e.where() == "camera.target");
    CHECK_THAT(e.reason(), Catch::Contains("target - eye overflows float math"));

    e = scene_error(R"({"camera": {"up": [1e-30, 1e-30, 0]}})");  // was "zero"
    CHECK(e.where() == "camera.up");
    CHECK_THAT(e.reason(), Catch::Contains("too small or too large for float math"));

    e = scene_error(R"({"camera": {"ortho": [-3e38, 3e38, -1, 1]}})");
    CHECK(e.where() == "camera.ortho");
    CHECK_THAT(e.reason(), Catch::Contains("projection matrix overflows"));
    // Parallel and zero still say so.
    CHECK_THAT(scene_error(R"({"camera": {"up": [0, 0, 1]}})").reason(), Catch::Contains("parallel"));
    CHECK_THAT(scene_error(R"({"camera": {"up": [0, 0, 0]}})").reason(), Catch::Contains("zero vector"));
}

TEST_CASE("A background or atmosphere color above 1 is refused when the scene is read", "[scene][robust]") {
    // Both are final pixel colors that no clamp follows; shading refused them with no value.
    InputError error = scene_error(R"({"image": {"background": [0, 1.5, 0]}})");
    CHECK(error.where() == "image.background[1]");
    CHECK(error.reason() == "must be in [0, 1] (a pixel's final color, not light: nothing clamps it), got 1.5");
    error = scene_error(R"({"depthCue": {"color": [0.5, 0.5, 2]}})");
    CHECK(error.where() == "depthCue.color[2]");
    CHECK_THAT(error.reason(), Catch::StartsWith("must be in [0, 1]") && Catch::EndsWith("got 2"));
    // Light and material colors stay uncapped: a light brighter than 1 is meaningful.
    const Scene scene = parse_scene(
        R"({"image": {"background": [1, 1, 1]}, "depthCue": {"color": [0, 1, 0]}, "lights": [{"diffuse": [4, 4, 4]}],
            "materials": {"m": {"emission": [2, 0, 0]}}})",
        "bright.json");
    CHECK(scene.image.background == glm::vec3(1.0f));
    CHECK(scene.depth_cue->color == glm::vec3(0.0f, 1.0f, 0.0f));
    CHECK(scene.lights[0].diffuse == glm::vec3(4.0f));
    CHECK(scene.materials[0].emission == glm::vec3(2.0f, 0.0f, 0.0f));
}
