// Tests for stage 2, geometry: modeling, viewing and projection transforms.
#include "geometry/transforms.h"
#include "support/scene_fixtures.h"

#include <catch2/catch.hpp>

using namespace phongcl;
using Catch::Matchers::Contains;

namespace {

glm::vec3 apply(const glm::mat4& m, const glm::vec3& p) {
    const glm::vec4 q = m * glm::vec4(p, 1.0f);
    return glm::vec3(q) / q.w;
}

void require_near(const glm::vec3& a, const glm::vec3& b, float tolerance = 1e-5f) {
    INFO("got (" << a.x << ", " << a.y << ", " << a.z << "), want (" << b.x << ", " << b.y << ", " << b.z << ")");
    REQUIRE(glm::length(a - b) <= tolerance);
}

}  // namespace

TEST_CASE("The modeling transform scales, then rotates about x, y, z in that order, then translates", "[transform]") {
    Transform t;
    t.scale = {2, 1, 1};
    t.translate = {1, 2, 3};
    // (1,1,0) scaled → (2,1,0); Rx 90° → (2,0,1); translated → (3,2,4).
    t.rotate_degrees = {90, 0, 0};
    require_near(apply(world_from_object(t), {1, 1, 0}), {3, 2, 4});
    // Rx 90° → (2,0,1), then Ry 90° (x' = x cos + z sin, z' = −x sin + z cos) → (1,0,−2).
    // Rotating about y first would give (0,2,1) instead.
    t.rotate_degrees = {90, 90, 0};
    require_near(apply(world_from_object(t), {1, 1, 0}), glm::vec3(1, 0, -2) + t.translate);
    // Then Rz 90° (x' = −y, y' = x) → (0,1,−2).
    t.rotate_degrees = {90, 90, 90};
    require_near(apply(world_from_object(t), {1, 1, 0}), glm::vec3(0, 1, -2) + t.translate);
}

TEST_CASE("The view transform puts the eye at the origin looking down -z with up as +y", "[transform]") {
    Camera camera;
    camera.eye = {5, 0, 0};
    camera.target = {0, 0, 0};
    camera.up = {0, 1, 0};
    const glm::mat4 view = view_from_world(camera);
    require_near(apply(view, camera.eye), {0, 0, 0});
    require_near(apply(view, {0, 0, 0}), {0, 0, -5});
    require_near(apply(view, {0, 1, 0}), {0, 1, -5});
    // Looking toward −x with +y up, the camera's right is −z.
    require_near(apply(view, {0, 0, -1}), {1, 0, -5});
}

TEST_CASE("The perspective projection maps the frustum's planes and corners onto the NDC cube", "[transform]") {
    Camera camera;
    camera.fovy = 60.0f;
    camera.near = 0.5f;
    camera.far = 20.0f;
    const float aspect = 2.0f;
    const glm::mat4 clip = clip_from_view(camera, aspect);
    const float tan_half = std::tan(glm::radians(30.0f));
    REQUIRE(apply(clip, {0, 0, -0.5f}).z == Approx(-1.0f).margin(1e-6));
    REQUIRE(apply(clip, {0, 0, -20.0f}).z == Approx(1.0f).margin(1e-5));
    const float d = 3.0f;
    require_near(apply(clip, {d * aspect * tan_half, d * tan_half, -d}),
                 {1.0f, 1.0f, apply(clip, {0, 0, -d}).z});
}

TEST_CASE("The orthographic projection maps its bounds and the near and far planes onto the NDC cube", "[transform]") {
    Camera camera;
    camera.ortho = glm::vec4(-2, 2, -1, 1);
    camera.near = 1.0f;
    camera.far = 11.0f;
    const glm::mat4 clip = clip_from_view(camera, 1.0f);
    require_near(apply(clip, {2, -1, -1}), {1, -1, -1});
    require_near(apply(clip, {-2, 1, -11}), {-1, 1, 1});
    require_near(apply(clip, {0, 0, -6}), {0, 0, 0});
}

TEST_CASE("Normals follow the inverse transpose so they stay perpendicular under non-uniform scale", "[transform]") {
    Transform t;
    t.scale = {2, 1, 1};
    const glm::mat4 m = world_from_object(t);
    const glm::vec3 tangent_object(1, -1, 0), normal_object(1, 1, 0);
    const glm::vec3 tangent = glm::mat3(m) * tangent_object;
    const glm::vec3 normal = normal_view_from_object(m) * normal_object;
    REQUIRE(glm::dot(tangent, normal) == Approx(0.0f).margin(1e-6));
    // Transforming the normal like a point would tilt it off the surface.
    REQUIRE(std::abs(glm::dot(tangent, glm::mat3(m) * normal_object)) > 1.0f);
    REQUIRE(glm::dot(normal, glm::vec3(1, 1, 0)) > 0.0f);
}

TEST_CASE("A negative scale is reported as mirroring, rotations and positive scales are not", "[transform]") {
    Transform t;
    t.rotate_degrees = {30, 60, 90};
    t.scale = {2, 3, 4};
    REQUIRE_FALSE(is_mirroring(world_from_object(t)));
    t.scale = {-2, 3, 4};
    REQUIRE(is_mirroring(world_from_object(t)));
}

TEST_CASE("A degenerate camera is rejected naming the scene file and the camera key", "[transform]") {
    Scene scene = testing::camera_scene(64, 48);
    scene.camera.target = scene.camera.eye;
    REQUIRE_THROWS_WITH(camera_transforms(scene), Contains("test-scene.json") && Contains("camera.target"));
    scene = testing::camera_scene(64, 48);
    scene.camera.up = {0, 0, 1};
    REQUIRE_THROWS_WITH(camera_transforms(scene), Contains("camera.up"));
    scene = testing::camera_scene(64, 48);
    scene.camera.near = 0.0f;
    REQUIRE_THROWS_WITH(camera_transforms(scene), Contains("camera.near"));
    scene = testing::camera_scene(64, 48);
    scene.camera.fovy = 180.0f;
    REQUIRE_THROWS_WITH(camera_transforms(scene), Contains("camera.fovy"));
    scene = testing::camera_scene(64, 48);
    scene.camera.ortho = glm::vec4(1, 1, -1, 1);
    REQUIRE_THROWS_AS(camera_transforms(scene), InputError);
}
