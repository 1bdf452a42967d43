// Tests for stage 3, rasterization: the z-buffer's depth test and its tie rule.
#include "support/raster_fixtures.h"

#include <catch2/catch.hpp>

using namespace phongcl;
using namespace phongcl::testing;

namespace {

Mesh square_at(float z_eye, float half = 1.0f) {
    return triangle_mesh({{-half, -half, z_eye}, {half, -half, z_eye}, {half, half, z_eye}, {-half, half, z_eye}},
                         {{0, 1, 2}, {0, 2, 3}});
}

std::size_t count_material(const GBuffer& g, std::uint32_t material) {
    std::size_t n = 0;
    for (std::uint32_t m : g.material) n += m == material;
    return n;
}

Scene looking_down_z() { return camera_scene(40, 40, {0, 0, 0}, {0, 0, -1}, 60.0f, 0.5f, 50.0f); }

}  // namespace

TEST_CASE("Depth test GL_LESS: of two identical surfaces the one drawn first wins every pixel", "[raster][depth]") {
    Scene scene = looking_down_z();
    scene.objects.push_back(object_with(CullFace::back));
    scene.objects.push_back(object_with(CullFace::back));
    const Drawn drawn = draw(scene, {square_at(-3.0f), square_at(-3.0f)});
    const std::size_t covered = covered_count(drawn.gbuffer);
    REQUIRE(covered > 100);
    REQUIRE(count_material(drawn.gbuffer, 0) == covered);
    // Every covered pixel received both fragments, so the tie was really tested.
    for (std::size_t i = 0; i < drawn.counts.front.size(); ++i)
        if (drawn.gbuffer.covered(i)) REQUIRE(drawn.counts.front[i] == 2);
}

TEST_CASE("Depth test: the nearer surface wins whichever is drawn first", "[raster][depth]") {
    for (bool near_first : {true, false}) {
        Scene scene = looking_down_z();
        scene.objects.push_back(object_with(CullFace::back));
        scene.objects.push_back(object_with(CullFace::back));
        const Mesh near = square_at(-3.0f), far = square_at(-3.001f);
        const Drawn drawn = draw(scene, near_first ? std::vector<Mesh>{near, far} : std::vector<Mesh>{far, near});
        const std::uint32_t near_material = near_first ? 0 : 1;
        REQUIRE(count_material(drawn.gbuffer, near_material) == covered_count(drawn.gbuffer));
        for (std::size_t i = 0; i < drawn.gbuffer.pixel_count(); ++i)
            if (drawn.gbuffer.covered(i)) REQUIRE(drawn.gbuffer.pos_z[i] == Approx(-3.0f).margin(1e-5));
    }
}

TEST_CASE("Depth test ties within one mesh go to the triangle that comes first", "[raster][depth]") {
    Scene scene = looking_down_z();
    scene.objects.push_back(object_with(CullFace::back));
    Mesh mesh = square_at(-2.0f);
    mesh.triangles.push_back(mesh.triangles[1]);  // triangle 2 repeats triangle 1
    mesh.triangles.push_back(mesh.triangles[0]);  // triangle 3 repeats triangle 0
    mesh.materials.resize(4);
    mesh.triangle_material = {2, 3, 0, 1};
    const std::vector<Mesh> meshes{mesh};
    const ViewGeometry view = transform_to_view(scene, meshes, {{10, 11, 12, 13}});
    const GBuffer g = rasterize_gbuffer(view);
    // Triangles 0 and 1 (materials 2 and 3 → 12, 13) are drawn before their copies.
    REQUIRE(count_material(g, 12) + count_material(g, 13) == covered_count(g));
    REQUIRE(count_material(g, 12) > 50);
    REQUIRE(count_material(g, 13) > 50);
}

TEST_CASE("Depth test resolves surfaces a thousandth of their distance apart, far from the camera", "[raster][depth]") {
    Scene scene = looking_down_z();
    scene.objects.push_back(object_with(CullFace::back));
    scene.objects.push_back(object_with(CullFace::back));
    // z_window = (1 + (f + n)/(f − n) + 2fn/((f − n) z)) / 2 changes by about 1e-5 here, far
    // above float's 6e-8 steps just below 1.
    const Drawn drawn = draw(scene, {square_at(-40.0f, 30.0f), square_at(-39.96f, 30.0f)});
    REQUIRE(covered_count(drawn.gbuffer) == drawn.gbuffer.pixel_count());
    REQUIRE(count_material(drawn.gbuffer, 1) == drawn.gbuffer.pixel_count());
}
