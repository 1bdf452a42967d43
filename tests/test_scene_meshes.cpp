// Tests for stage 2, geometry: building every object's mesh for a scene.
#include "geometry/primitives.h"
#include "geometry/scene_meshes.h"
#include "geometry/sphere_tessellation.h"
#include "support/scene_fixtures.h"
#include "support/simple_obj.h"

#include <catch2/catch.hpp>

using namespace phongcl;
using Catch::Matchers::Contains;

namespace {

Object named(const std::string& mesh) {
    Object object;
    object.mesh = mesh;
    if (mesh != "sphere" && mesh != "plane" && mesh != "box")
        object.mesh_path = std::filesystem::path(PHONGCL_SCENE_DIR) / mesh;
    return object;
}

}  // namespace

TEST_CASE("Scene meshes are built per object: primitives tessellated for the view, files loaded with normals", "[geometry]") {
    Scene scene = testing::camera_scene(640, 480);
    scene.objects.push_back(named("sphere"));
    scene.objects.push_back(named("plane"));
    scene.objects.push_back(named("box"));
    scene.objects.push_back(named("meshes/spot.obj"));
    scene.objects.push_back(named("meshes/spot.obj"));
    scene.objects.push_back(named("meshes/spot.obj"));
    scene.objects[5].crease_angle_degrees = 40.0f;
    scene.objects.push_back(named("sphere"));
    scene.objects[6].tessellation = 12;

    int loads = 0;
    const auto meshes = build_scene_meshes(scene, [&](const std::filesystem::path& path) {
        ++loads;
        return testing::read_obj_positions(path.string());
    });
    REQUIRE(meshes.size() == scene.objects.size());
    const int segments = sphere_segments_for_view(scene.camera, 640, 480, scene.objects[0].transform);
    REQUIRE(meshes[0].positions.size() == make_sphere(segments).positions.size());
    REQUIRE(meshes[1].triangles.size() == 2);
    REQUIRE(meshes[2].triangles.size() == 12);
    // The same file with the same crease angle is read once; another crease angle reads it again.
    REQUIRE(loads == 2);
    REQUIRE(meshes[3].triangles.size() == 5856);
    REQUIRE(meshes[4].positions == meshes[3].positions);
    REQUIRE(meshes[3].normals.size() == meshes[3].positions.size());
    REQUIRE(meshes[5].positions.size() > meshes[3].positions.size());  // creases split vertices
    REQUIRE(meshes[6].positions.size() == std::size_t(2 + 12 * 5));
}

TEST_CASE("A tessellation level out of range is rejected naming the object's key", "[geometry]") {
    Scene scene = testing::camera_scene(64, 48);
    scene.objects.push_back(named("box"));
    scene.objects.push_back(named("sphere"));
    scene.objects[1].tessellation = 2;
    const auto no_files = [](const std::filesystem::path&) -> Mesh { throw std::logic_error("no file expected"); };
    REQUIRE_THROWS_WITH(build_scene_meshes(scene, no_files),
                        Contains("test-scene.json") && Contains("objects[1].tessellation"));
    scene.objects[1].tessellation.reset();
    scene.objects[0].tessellation = 0;
    REQUIRE_THROWS_WITH(build_scene_meshes(scene, no_files), Contains("objects[0].tessellation"));
}
