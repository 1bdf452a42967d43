// Sequences: keyframes and orbits against hand values, the scene's animation keys refused by
// name, and a sequence's frames equal to single renders of their scenes, bit for bit.
#include "support/test_runtime.h"
#include "errors.h"
#include "geometry/scene_meshes.h"
#include "image/frame_pattern.h"
#include "render/frame_sequence.h"
#include "render/renderer.h"
#include "scene/animation.h"
#include "scene/scene.h"

#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>

using namespace phongcl;
namespace fs = std::filesystem;

namespace {

const fs::path kDefaultScene = fs::path(PHONGCL_SCENE_DIR) / "default.json";

// The camera keys of these tests: three, unevenly spaced in time.
const char* kAnimatedScene = R"({
  "image": {"width": 64, "height": 48},
  "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fovy": 40},
  "lights": [{"position": [1, 1, 1, 0]}, {"position": [0, 2, 2, 1]}],
  "objects": [{"mesh": "sphere"}],
  "animation": {
    "camera": [{"time": 0, "eye": [0, 0, 5]},
               {"time": 0.25, "eye": [4, 0, 3], "fovy": 60},
               {"time": 1, "eye": [4, 4, 3], "target": [0, 1, 0], "up": [0, 0, 1]}],
    "lights": [{"light": 1, "keys": [{"time": 0.5, "position": [0, 2, 2, 1]},
                                     {"time": 1, "position": [2, -2, 6, 1]}]}]
  }
})";

Scene animated_scene() { return parse_scene(kAnimatedScene, "animated.json"); }

void check_vec(const glm::vec3& got, const glm::vec3& want) {
    CHECK(got.x == Approx(want.x).margin(1e-6));
    CHECK(got.y == Approx(want.y).margin(1e-6));
    CHECK(got.z == Approx(want.z).margin(1e-6));
}

// The InputError parsing `text` throws; fails the test when there is none.
InputError parse_error(const std::string& text) {
    try {
        parse_scene(text, "bad.json");
    } catch (const InputError& e) {
        return e;
    }
    FAIL("the scene was accepted: " << text);
    throw std::logic_error("unreachable");
}

// `frames` frames of `scene` shaded by the double reference: for the tests of what the keys
// do between frames, which no kernel changes.
FrameSequence reference_sequence(const Scene& scene, int frames) {
    RenderOptions options;
    options.method = ShadingMethod::reference;
    SequenceSettings settings;
    settings.frames = frames;
    return FrameSequence(test_runtime(), scene, options, ShadeRequest{}, settings);
}

bool same_bits(const AlignedVector<float>& a, const AlignedVector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace

TEST_CASE("Frame times run from 0 at the first frame to 1 at the last; an orbit's angle is D·k/N", "[sequence]") {
    CHECK(frame_time(0, 5) == 0.0);
    CHECK(frame_time(1, 5) == 0.25);
    CHECK(frame_time(4, 5) == 1.0);
    CHECK(frame_time(0, 1) == 0.0);
    CHECK(orbit_angle(0, 8, 360) == 0.0);
    CHECK(orbit_angle(1, 8, 360) == 45.0);
    CHECK(orbit_angle(7, 8, 360) == 315.0);  // a loop: the last frame is one step short of the first
    CHECK(orbit_angle(3, 4, -90) == -67.5);
}

TEST_CASE("An orbit turns the eye about the target, right-handed about up, keeping the distance", "[sequence]") {
    Camera camera;
    camera.eye = {0, 0, 5};
    camera.target = {0, 0, 0};
    camera.up = {0, 1, 0};
    // About +y, counter-clockwise seen from above: +z turns toward +x.
    check_vec(orbit_camera(camera, 90).eye, {5, 0, 0});
    check_vec(orbit_camera(camera, 180).eye, {0, 0, -5});
    check_vec(orbit_camera(camera, -90).eye, {-5, 0, 0});
    check_vec(orbit_camera(camera, 45).eye, {5 / std::sqrt(2.0f), 0, 5 / std::sqrt(2.0f)});
    CHECK(orbit_camera(camera, 0).eye == camera.eye);  // exactly: frame 0 is the scene's camera
    // About a target off the origin, with up along +z: the eye circles in the plane z = 2.
    camera.eye = {4, 1, 2};
    camera.target = {1, 1, 2};
    camera.up = {0, 0, 3};  // any length
    const Camera turned = orbit_camera(camera, 90);
    check_vec(turned.eye, {1, 4, 2});
    CHECK(turned.target == camera.target);
    CHECK(turned.up == camera.up);
    CHECK(turned.fovy == camera.fovy);
}

TEST_CASE("Camera keys interpolate linearly in eye, target, up and fovy, and hold before and after", "[sequence]") {
    const Scene scene = animated_scene();
    REQUIRE(scene.animation.camera.size() == 3);
    // A key that leaves values out takes the scene camera's.
    CHECK(scene.animation.camera[0].fovy == 40.0f);
    CHECK(scene.animation.camera[1].target == glm::vec3(0, 0, 0));
    // Halfway between the first two keys (time 0.125).
    Camera c = camera_at(scene, 0.125);
    check_vec(c.eye, {2, 0, 4});
    CHECK(c.fovy == Approx(50.0));
    // On a key: the key exactly.
    c = camera_at(scene, 0.25);
    CHECK(c.eye == glm::vec3(4, 0, 3));
    CHECK(c.fovy == 60.0f);
    // A third of the way from 0.25 to 1: time 0.5.
    c = camera_at(scene, 0.5);
    check_vec(c.eye, {4, 4.0f / 3, 3});
    check_vec(c.target, {0, 1.0f / 3, 0});
    check_vec(c.up, {0, 2.0f / 3, 1.0f / 3});
    CHECK(c.fovy == Approx(160.0 / 3));  // 60 toward the last key's 40, the scene camera's
    c = camera_at(scene, 1.0);
    CHECK(c.eye == glm::vec3(4, 4, 3));
    CHECK(c.up == glm::vec3(0, 0, 1));
    // Five frames: frame 1 is at time 0.25, frame 2 at 0.5.
    CHECK(scene_at_frame(scene, 1, 5, std::nullopt).camera.eye == glm::vec3(4, 0, 3));
    check_vec(scene_at_frame(scene, 2, 5, std::nullopt).camera.eye, {4, 4.0f / 3, 3});
    // The orbit turns the interpolated camera: frame 1 of 4 at 90° about up (0, 1, 0).
    const Scene orbited = scene_at_frame(scene, 1, 4, 360.0);
    const Camera keyed = camera_at(scene, 1.0 / 3);
    check_vec(orbited.camera.eye - orbited.camera.target,
              glm::vec3(orbit_camera(keyed, 90).eye - keyed.target));
    CHECK(orbited.animation.empty());
}

TEST_CASE("Light keys interpolate the light's position and hold outside their times", "[sequence]") {
    const Scene scene = animated_scene();
    CHECK(light_position_at(scene, 0, 0.7) == glm::vec4(1, 1, 1, 0));  // no track: its own
    CHECK(light_position_at(scene, 1, 0.0) == glm::vec4(0, 2, 2, 1));  // before the first key
    CHECK(light_position_at(scene, 1, 0.5) == glm::vec4(0, 2, 2, 1));
    const glm::vec4 p = light_position_at(scene, 1, 0.75);
    CHECK(p.x == Approx(1));
    CHECK(p.y == Approx(0));
    CHECK(p.z == Approx(4));
    CHECK(p.w == 1.0f);
    CHECK(light_position_at(scene, 1, 1.0) == glm::vec4(2, -2, 6, 1));
}

TEST_CASE("Bad animation keys are refused naming the key and the reason", "[sequence][scene]") {
    const std::string head = R"({"lights": [{"position": [0, 0, 1, 0]}, {"position": [0, 3, 0, 1]}], "animation": )";
    struct Case {
        std::string animation, where, reason;
    };
    const std::vector<Case> cases = {
        {R"({"camera": []})", "animation.camera", "at least one key"},
        {R"({"camera": [{"eye": [1, 0, 5]}]})", "animation.camera[0].time", "missing"},
        {R"({"camera": [{"time": 1.5}]})", "animation.camera[0].time", "[0, 1]"},
        {R"({"camera": [{"time": 0.5}, {"time": 0.5}]})", "animation.camera[1].time", "later than the key before"},
        // A float key time is shown as the file wrote it (0.3), not as its float's nine digits.
        {R"({"camera": [{"time": 0.3}, {"time": 0.2}]})", "animation.camera[1].time",
         "later than the key before it (0.3), got 0.2"},
        {R"({"camera": [{"time": 0, "eys": [1, 2, 3]}]})", "animation.camera[0].eys", "did you mean eye"},
        {R"({"camera": [{"time": 0, "eye": [0, 0, 0]}]})", "animation.camera[0].eye", "eye and target must differ"},
        {R"({"camera": [{"time": 0, "up": [0, 0, 2]}]})", "animation.camera[0].up", "parallel"},
        {R"({"camera": [{"time": 0, "fovy": 180}]})", "animation.camera[0].fovy", "(0, 180)"},
        {R"({"lights": [{"light": 2, "keys": [{"time": 0, "position": [0, 0, 1, 0]}]}]})", "animation.lights[0].light",
         "[0, 1]"},
        {R"({"lights": [{"light": 1, "keys": [{"time": 0, "position": [0, 0, 1, 0]}]}]})",
         "animation.lights[0].keys[0].position[3]", "the light's own w (1, positional)"},
        {R"({"lights": [{"light": 0, "keys": [{"time": 0, "position": [0, 0, 0, 0]}]}]})",
         "animation.lights[0].keys[0].position", "non-zero direction"},
        {R"({"lights": [{"light": 0, "keys": [{"time": 0}]}]})", "animation.lights[0].keys[0].position", "missing"},
        {R"({"lights": [{"light": 1, "keys": [{"time": 0, "position": [1, 1, 1, 1]}]},
                        {"light": 1, "keys": [{"time": 0, "position": [1, 1, 1, 1]}]}]})",
         "animation.lights[1].light", "already has keys"},
        {R"({"camera": [{"time": 0}], "light": []})", "animation.light", "did you mean lights"},
        // Shading's reach for a positional light, checked against the camera at the key's time.
        {R"({"lights": [{"light": 1, "keys": [{"time": 0, "position": [0, 3, 0, 1]},
                                              {"time": 1, "position": [3e38, 0, 3, 1]}]}]})",
         "animation.lights[0].keys[1].position", "must lie within 2^60 of the eye; at this key's time (1) it lies 3e+38"},
        {R"({"camera": [{"time": 0}, {"time": 0.5, "eye": [2e18, 0, 5], "target": [2e18, 0, 0]}],
             "lights": [{"light": 1, "keys": [{"time": 0.5, "position": [0, 3, 0, 1]}]}]})",
         "animation.lights[0].keys[0].position", "at this key's time (0.5) it lies 2e+18 from it"},
    };
    for (const Case& c : cases) {
        INFO(c.animation);
        const InputError e = parse_error(head + c.animation + "}");
        CHECK(e.file() == "bad.json");
        CHECK(e.where() == c.where);
        CHECK_THAT(e.reason(), Catch::Contains(c.reason));
    }
}

TEST_CASE("A frame pattern has exactly one integer field", "[sequence]") {
    CHECK(FramePattern("out_%04d.png", "-o").name(7) == "out_0007.png");
    CHECK(FramePattern("out_%04d.png", "-o").name(12345) == "out_12345.png");
    CHECK(FramePattern("f%d.exr", "-o").name(42) == "f42.exr");
    CHECK(FramePattern("f%3d.png", "-o").name(5) == "f  5.png");
    CHECK(FramePattern("100%%_%02d.png", "-o").name(3) == "100%_03.png");
    for (const char* bad : {"out.png", "out_%s.png", "out_%04d_%04d.png", "out_%x.png", "out_%.png", "out_%",
                            "out_%10d.png", "out_%%.png", "out_%-4d.png"}) {
        INFO(bad);
        CHECK_THROWS_AS(FramePattern(bad, "-o"), UsageError);
    }
    CHECK_THROWS_WITH(FramePattern("a_%s.png", "-o"), Catch::Contains("'%s' is not a frame number field"));
    CHECK_THROWS_WITH(FramePattern("a.png", "-o"), Catch::Contains("one frame number field"));
}

TEST_CASE("A sequence's frames equal single renders of their scenes bit for bit", "[sequence][render]") {
    // The default scene (an OBJ, two view-cut spheres, a box; a directional, a point and a spot
    // light) at a small size: camera keys move in, so the spheres are cut again, hold still
    // while a light moves (the G-buffer is kept), and the orbit turns everything.
    Scene scene = load_scene(kDefaultScene);
    scene.image.width = 160;
    scene.image.height = 90;
    const std::string animation = R"({"image": {"width": 160, "height": 90},
        "camera": {"eye": [0, 2.6, 6.5], "target": [0, 0.8, 0], "fovy": 40, "near": 0.5, "far": 30},
        "lights": [{"position": [4, 3, 3, 1]}],
        "objects": [{"mesh": "sphere"}],
        "animation": {"camera": [{"time": 0, "eye": [0, 2.6, 6.5]}, {"time": 0.5, "eye": [0, 1.2, 2.5]},
                                 {"time": 1, "eye": [0, 1.2, 2.5]}],
                      "lights": [{"light": 0, "keys": [{"time": 0.5, "position": [4, 3, 3, 1]},
                                                       {"time": 1, "position": [-4, 1, 2, 1]}]}]}})";
    const Scene keyed = parse_scene(animation, kDefaultScene);
    scene.animation = keyed.animation;
    scene.animation.lights[0].light = 1;  // the default scene's point light
    const int frames = 5;
    for (const bool orbit : {false, true}) {
        INFO("orbit " << orbit);
        SequenceSettings settings;
        settings.frames = frames;
        if (orbit) settings.orbit_degrees = 360.0;
        const ShadeRequest request{true, false, true};
        RenderOptions options;
        FrameSequence sequence(test_runtime(), scene, options, request, settings);
        ShadedImage image;
        std::vector<int> segments;
        for (int k = 0; k < frames; ++k) {
            INFO("frame " << k);
            const FrameStageTimes times = sequence.render(k, image);
            // Frames 2 to 4 share the camera (time 0.5 to 1) unless the orbit turns it.
            CHECK(times.rasterized == (orbit || k <= 2));
            const Scene still = scene_at_frame(scene, k, frames, settings.orbit_degrees);
            segments.push_back(sphere_segments_of(still, 1));
            const Frame single = render_scene(test_runtime(), still, options, request);
            REQUIRE(single.image.width == image.width);
            CHECK(single.image.rgba8 == image.rgba8);
            CHECK(same_bits(single.image.red, image.red));
            CHECK(same_bits(single.image.green, image.green));
            CHECK(same_bits(single.image.blue, image.blue));
        }
        // The camera moving in cut the spheres finer: the sequence had to rebuild them.
        CHECK(segments.back() > segments.front());
    }
}

TEST_CASE("Gouraud and the reference render sequences equal to their single renders too", "[sequence][render]") {
    Scene scene = animated_scene();
    for (const ShadingMethod method : {ShadingMethod::gouraud, ShadingMethod::reference}) {
        RenderOptions options;
        options.method = method;
        SequenceSettings settings;
        settings.frames = 3;
        const ShadeRequest request{false, false, true};
        FrameSequence sequence(test_runtime(), scene, options, request, settings);
        ShadedImage image;
        for (int k = 0; k < settings.frames; ++k) {
            sequence.render(k, image);
            const Frame single =
                render_scene(test_runtime(), scene_at_frame(scene, k, settings.frames, std::nullopt), options, request);
            CHECK(single.image.rgba8 == image.rgba8);
        }
    }
}

TEST_CASE("A camera that degenerates between two keys is refused naming the frame", "[sequence]") {
    // Eye and target swap places: halfway, at frame 2 of 5, they meet.
    const Scene scene = parse_scene(R"({"image": {"width": 8, "height": 8},
        "animation": {"camera": [{"time": 0, "eye": [0, 0, 5], "target": [0, 0, -5]},
                                 {"time": 1, "eye": [0, 0, -5], "target": [0, 0, 5]}]}})",
                                    "swap.json");
    FrameSequence sequence = reference_sequence(scene, 5);
    ShadedImage image;
    sequence.render(0, image);
    sequence.render(1, image);
    CHECK_THROWS_WITH(sequence.render(2, image),
                      "swap.json: animation.camera: frame 2 (time 0.5): eye and target meet between the keys");
}

TEST_CASE("A light that passes beyond shading's reach between keys is refused naming the frame and keys",
          "[sequence]") {
    // Each key lies 3 from the eye at its own time; at time 0.5 the camera's keys carry the eye
    // 2e18 away, where shading blamed the scene's static light, with no frame.
    const Scene scene = parse_scene(R"({"image": {"width": 8, "height": 8}, "lights": [{"position": [0, 3, 0, 1]}],
        "animation": {"camera": [{"time": 0}, {"time": 0.5, "eye": [2e18, 0, 5], "target": [2e18, 0, 0]}, {"time": 1}],
                      "lights": [{"light": 0, "keys": [{"time": 0, "position": [0, 3, 0, 1]},
                                                       {"time": 1, "position": [0, 3, 1, 1]}]}]}})",
                                    "far.json");
    FrameSequence sequence = reference_sequence(scene, 3);
    ShadedImage image;
    sequence.render(0, image);
    try {
        sequence.render(1, image);
        FAIL("frame 1 rendered");
    } catch (const InputError& e) {
        CHECK(e.where() == "animation.lights[0]");
        CHECK(e.reason() == "frame 1 (time 0.5): the light at keys[0] and keys[1] lies 2e+18 from the eye (the camera "
                            "as its keys (animation.camera) place it), beyond the 2^60 a positional light must lie "
                            "within");
    }
    sequence.render(2, image);
}

TEST_CASE("A sequence lights back faces with their back material as a single render does", "[sequence][render]") {
    // The open teapot: glaze outside, clay inside, seen through the missing lid.
    Scene scene = load_scene(fs::path(PHONGCL_SCENE_DIR) / "teapot_open.json");
    scene.image.width = 96;
    scene.image.height = 72;
    SequenceSettings settings;
    settings.frames = 2;
    settings.orbit_degrees = 90.0;
    const ShadeRequest request{true, false, true};
    RenderOptions options;
    FrameSequence sequence(test_runtime(), scene, options, request, settings);
    ShadedImage image;
    for (int k = 0; k < settings.frames; ++k) {
        INFO("frame " << k);
        sequence.render(k, image);
        const Frame single = render_scene(test_runtime(), scene_at_frame(scene, k, settings.frames, 90.0), options, request);
        CHECK(single.image.rgba8 == image.rgba8);
        CHECK(same_bits(single.image.red, image.red));
    }
}
