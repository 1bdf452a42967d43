// G-buffer planes: which planes the kernel plan asks for, per scene kind, and that a frame
// rasterized with only those planes shades to the complete G-buffer's image bit for bit, and
// within the exact tolerance of the double reference.
#include "shading_conditioning.h"
#include "shading_test_support.h"
#include "support/test_runtime.h"
#include "errors.h"
#include "geometry/material_table.h"
#include "geometry/scene_meshes.h"
#include "geometry/view_geometry.h"
#include "render/frame_pipeline.h"
#include "render/renderer.h"
#include "scene/camera_matrices.h"
#include "scene/scene.h"
#include "shading/cl_shader.h"
#include "shading/kernel_plan.h"
#include "shading/reference_shader.h"
#include "gbuffer/rasterizer.h"

#include <catch2/catch.hpp>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

using namespace phongcl;

using Catch::Matchers::Contains;

namespace {

Light directional_light() {
    Light light;
    light.position = glm::vec4(0.3f, 0.5f, 1.0f, 0.0f);
    return light;
}

Light point_light() {
    Light light;
    light.position = glm::vec4(1.0f, 2.0f, 3.0f, 1.0f);
    return light;
}

ShadingInputs inputs_of(std::vector<Light> lights, std::size_t materials) {
    ShadingInputs inputs;
    inputs.lights = std::move(lights);
    inputs.materials.assign(materials, Material{});
    return inputs;
}

std::string planes_name(const GBufferPlanes& p) {
    return std::string(p.positions ? "positions+" : "") + "normals" + (p.material ? "+material" : "+coverage");
}

// Which planes each scene kind needs, and why: see gbuffer_planes_for.
struct PlanCase {
    const char* name;
    ShadingInputs inputs;
    ClShaderOptions options;
    bool positions, material;
};

std::vector<PlanCase> plan_cases() {
    std::vector<PlanCase> cases;
    const ClShaderOptions exact;
    cases.push_back({"directional, infinite viewer, one material", inputs_of({directional_light()}, 1), exact, false,
                     false});
    cases.push_back({"no lights, one material", inputs_of({}, 1), exact, false, false});
    cases.push_back({"directional, two materials", inputs_of({directional_light()}, 2), exact, false, true});
    cases.push_back({"a point light", inputs_of({directional_light(), point_light()}, 1), exact, true, false});
    Light spot = point_light();
    spot.spot_cutoff = 30.0f;
    cases.push_back({"a spot light, three materials", inputs_of({spot}, 3), exact, true, true});
    ShadingInputs local = inputs_of({directional_light()}, 1);
    local.light_model.local_viewer = true;
    cases.push_back({"local viewer", local, exact, true, false});
    ShadingInputs cued = inputs_of({directional_light()}, 1);
    cued.depth_cue = DepthCue{};
    cases.push_back({"depth cue", cued, exact, true, false});
    ShadingInputs blinn = inputs_of({directional_light()}, 1);
    blinn.light_model.specular_model = SpecularModel::blinn;
    cases.push_back({"Blinn, infinite viewer (H needs no position)", blinn, exact, false, false});
    ClShaderOptions culled;
    culled.culling = LightCulling::always;
    cases.push_back({"culling forced on, directional", inputs_of({directional_light()}, 1), culled, true, false});
    ClShaderOptions unspecialized;
    unspecialized.specialize = false;
    cases.push_back({"unspecialized program", inputs_of({directional_light()}, 1), unspecialized, true, true});
    cases.push_back({"per-pixel baseline", inputs_of({directional_light()}, 1),
                     options_for_variant(KernelVariant::per_pixel), true, true});
    cases.push_back({"half G-buffer variant", inputs_of({directional_light()}, 1),
                     options_for_variant(KernelVariant::half_gbuffer), true, true});
    cases.push_back({"power table variant", inputs_of({directional_light()}, 1),
                     options_for_variant(KernelVariant::power_table), false, false});
    return cases;
}

// A scene of spheres (the primitive) filling most of a small frame, with a background
// corner, so every work-item kind occurs: all background, mixed, all covered.
struct RenderCase {
    const char* name;
    std::string json;
    bool positions, material;
};

std::string sphere_scene(const std::string& light_model, const std::string& extra, const std::string& materials,
                         const std::string& lights, const std::string& objects) {
    return R"({"image": {"width": 83, "height": 61, "background": [0.1, 0.2, 0.3]},
        "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 50, "near": 0.5, "far": 20},
        "lightModel": )" + light_model + extra + R"(,
        "materials": )" + materials + R"(,
        "lights": )" + lights + R"(,
        "objects": )" + objects + "}";
}

const char* kShiny = R"({"shiny": {"ambient": [0.2, 0.2, 0.2], "diffuse": [0.7, 0.3, 0.2], "specular": [0.8, 0.8, 0.8],
                          "shininess": 40, "emission": [0.02, 0, 0]}})";
const char* kTwoMaterials = R"({"shiny": {"diffuse": [0.7, 0.3, 0.2], "specular": [0.8, 0.8, 0.8], "shininess": 40},
                                "matte": {"diffuse": [0.2, 0.6, 0.3], "shininess": 7, "specular": [0.3, 0.3, 0.3]}})";
const char* kDirectional = R"([{"position": [0.4, 0.6, 1, 0], "diffuse": [0.9, 0.9, 0.8], "specular": [1, 1, 1]},
                               {"position": [-1, 0.2, 0.3, 0], "diffuse": [0.3, 0.3, 0.9], "specular": [0.5, 0.5, 1]}])";
const char* kPoint = R"([{"position": [1.5, 1, 2, 1], "diffuse": [0.9, 0.9, 0.8], "specular": [1, 1, 1],
                          "quadraticAttenuation": 0.05},
                         {"position": [-1, 0.2, 0.3, 0], "diffuse": [0.3, 0.3, 0.9]}])";
const char* kOneSphere = R"([{"mesh": "sphere", "material": "shiny", "transform": {"scale": [1.4, 1.4, 1.4]}}])";
const char* kTwoSpheres = R"([{"mesh": "sphere", "material": "shiny", "transform": {"translate": [-0.8, 0, 0]}},
                              {"mesh": "sphere", "material": "matte", "transform": {"translate": [0.8, 0.3, -0.5]}}])";

std::vector<RenderCase> render_cases() {
    const std::string plain = R"({"ambient": [0.1, 0.1, 0.1]})";
    std::vector<RenderCase> cases;
    cases.push_back({"directional, infinite viewer, no depth cue, one material",
                     sphere_scene(plain, "", kShiny, kDirectional, kOneSphere), false, false});
    cases.push_back({"directional, Blinn, one material",
                     sphere_scene(R"({"ambient": [0.1, 0.1, 0.1], "specularModel": "blinn"})", "", kShiny,
                                  kDirectional, kOneSphere),
                     false, false});
    cases.push_back({"directional, several materials",
                     sphere_scene(plain, "", kTwoMaterials, kDirectional, kTwoSpheres), false, true});
    cases.push_back({"point light, one material", sphere_scene(plain, "", kShiny, kPoint, kOneSphere), true, false});
    cases.push_back({"point light, several materials",
                     sphere_scene(plain, "", kTwoMaterials, kPoint, kTwoSpheres), true, true});
    cases.push_back({"local viewer", sphere_scene(R"({"ambient": [0.1, 0.1, 0.1], "localViewer": true})", "", kShiny,
                                                  kDirectional, kOneSphere),
                     true, false});
    cases.push_back({"depth cue",
                     sphere_scene(plain, R"(, "depthCue": {"zf": 0.9, "zb": 0.7, "sf": 1, "sb": 0.2})", kShiny,
                                  kDirectional, kOneSphere),
                     true, false});
    // A sphere cut open by the near plane: inside it, back faces lit two-sided with the back
    // material, which is a table entry of its own.
    cases.push_back({"back material, two-sided",
                     R"({"image": {"width": 83, "height": 61},
                         "camera": {"eye": [0, 0, 1.3], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 60, "near": 0.8, "far": 20},
                         "lightModel": {"ambient": [0.1, 0.1, 0.1], "twoSide": true},
                         "materials": {"outside": {"diffuse": [0.8, 0.2, 0.1]}, "inside": {"diffuse": [0.1, 0.3, 0.9]}},
                         "lights": [{"position": [0.3, 0.4, 1, 0]}],
                         "objects": [{"mesh": "sphere", "material": "outside", "backMaterial": "inside", "cull": "none"}]})",
                     false, true});
    return cases;
}

ShadeRequest every_output() {
    ShadeRequest request;
    request.color = true;
    request.unclamped = true;
    request.rgba8 = true;
    return request;
}

template <class T>
bool same_bits(const AlignedVector<T>& a, const AlignedVector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void require_same_image(const ShadedImage& complete, const ShadedImage& reduced) {
    CHECK(same_bits(complete.red, reduced.red));
    CHECK(same_bits(complete.green, reduced.green));
    CHECK(same_bits(complete.blue, reduced.blue));
    CHECK(same_bits(complete.unclamped_red, reduced.unclamped_red));
    CHECK(same_bits(complete.unclamped_green, reduced.unclamped_green));
    CHECK(same_bits(complete.unclamped_blue, reduced.unclamped_blue));
    CHECK(same_bits(complete.rgba8, reduced.rgba8));
}

// The scene's geometry and inputs as render_scene builds them.
// The view points into the meshes, so they are kept with it.
struct Prepared {
    std::vector<Mesh> meshes;
    ViewGeometry view;
    ShadingInputs inputs;
};

std::unique_ptr<Prepared> prepare(const Scene& scene) {
    auto p = std::make_unique<Prepared>();
    p->meshes = build_scene_meshes(scene);
    const MaterialTable table = build_material_table(scene, p->meshes);
    p->view = transform_to_view(scene, p->meshes, table.object_materials, table.object_back_materials);
    p->inputs = make_shading_inputs(scene, view_from_world_double(scene.camera), table);
    return p;
}

std::size_t covered_pixels(const GBuffer& g) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < g.pixel_count(); ++i) n += g.covered(i);
    return n;
}

// The reduced frame's image against the double reference of the complete G-buffer (the
// conditioning test reads every plane), and the reference of the reduced G-buffer, which
// reads what it holds, against that of the complete one: the same doubles.
test::ImageDifference reduced_against_reference(const GBuffer& complete, const GBuffer& reduced,
                                                const ShadedImage& reduced_image, const ShadingInputs& inputs) {
    ShadedImage reference, reference_of_reduced;
    ReferenceShader().shade(complete, inputs, every_output(), reference);
    ReferenceShader().shade(reduced, inputs, every_output(), reference_of_reduced);
    require_same_image(reference, reference_of_reduced);
    const std::vector<std::uint8_t> skip = test::ill_conditioned_pixels(complete, inputs, test::kTolerance / 2.0);
    return test::compare_images(reference, reduced_image, &skip);
}

}  // namespace

TEST_CASE("The kernel plan asks for the G-buffer planes each scene kind reads", "[gbuffer_planes]") {
    for (const PlanCase& c : plan_cases()) {
        INFO(c.name);
        const GBufferPlanes planes = gbuffer_planes_for(c.inputs, c.options);
        CHECK(planes.positions == c.positions);
        CHECK(planes.material == c.material);
        const KernelPlan plan = plan_shading_kernel(c.inputs, ShadeRequest{}, c.options, 65536);
        CHECK(plan.planes == planes);
    }
    CHECK(gbuffer_plane_build_options(GBufferPlanes::all()).empty());
    CHECK(gbuffer_plane_build_options(GBufferPlanes{false, true}) == " -DPHONGCL_NO_POSITIONS");
    CHECK(gbuffer_plane_build_options(GBufferPlanes{true, false}) == " -DPHONGCL_COVERAGE_MASK");
}

TEST_CASE("A frame rasterized with only the planes its scene needs shades to the complete frame's image",
          "[gbuffer_planes]") {
    ClRuntime& runtime = test_runtime();
    for (const RenderCase& c : render_cases()) {
        INFO(c.name);
        const Scene scene = parse_scene(c.json, "planes.json");
        const std::unique_ptr<Prepared> owned = prepare(scene);
    const Prepared& prepared = *owned;
        ClShader shader(runtime);
        const GBufferPlanes needed = shader.gbuffer_planes(prepared.inputs);
        INFO("planes: " << planes_name(needed));
        CHECK(needed.positions == c.positions);
        CHECK(needed.material == c.material);

        FramePipeline complete, reduced;
        complete.set_complete_gbuffer(true);
        ShadedImage complete_image, reduced_image;
        complete.render(prepared.view, LightingRate::per_pixel, shader, prepared.inputs, every_output(), complete_image);
        reduced.render(prepared.view, LightingRate::per_pixel, shader, prepared.inputs, every_output(), reduced_image);
        REQUIRE(complete.gbuffer().planes.complete());
        REQUIRE(reduced.gbuffer().planes == needed);
        // Only the planes named are held; the coverage is the complete frame's.
        CHECK(reduced.gbuffer().pos_x.size() == (c.positions ? reduced.gbuffer().pixel_count() : 0u));
        CHECK(reduced.gbuffer().material.size() == (c.material ? reduced.gbuffer().pixel_count() : 0u));
        const std::size_t covered = covered_pixels(complete.gbuffer());
        CHECK(covered > complete.gbuffer().pixel_count() / 4);
        CHECK(covered_pixels(reduced.gbuffer()) == covered);
        if (!c.material)
            for (std::size_t i = 0; i < complete.gbuffer().pixel_count(); ++i)
                REQUIRE(reduced.gbuffer().material_at(i) == complete.gbuffer().material[i]);
        CHECK(same_bits(reduced.gbuffer().normal_x, complete.gbuffer().normal_x));
        CHECK(same_bits(reduced.gbuffer().normal_z, complete.gbuffer().normal_z));

        require_same_image(complete_image, reduced_image);
        // The program read only the planes held.
        CHECK((shader.last_build_options().find("PHONGCL_NO_POSITIONS") != std::string::npos) == !c.positions);
        CHECK((shader.last_build_options().find("PHONGCL_COVERAGE_MASK") != std::string::npos) == !c.material);

        const test::ImageDifference d =
            reduced_against_reference(complete.gbuffer(), reduced.gbuffer(), reduced_image, prepared.inputs);
        CHECK(d.max_color <= test::kTolerance);
        CHECK(d.rgba8_off_by_more == 0);
        CHECK(d.non_finite == 0);
    }
}

TEST_CASE("Culled frames rasterized with only the planes they need match the complete frame", "[gbuffer_planes]") {
    ClRuntime& runtime = test_runtime();
    // Culling forced on: a directional scene then needs positions (the tile bounds box them);
    // one material still needs no material plane.
    ClShaderOptions options;
    options.culling = LightCulling::always;
    std::string lights = "[";
    for (int k = 0; k < 20; ++k)
        lights += std::string(k ? "," : "") + R"({"position": [)" + std::to_string(-2.0 + 0.2 * k) +
                  R"(, 1, 1.5, 1], "diffuse": [0.1, 0.1, 0.1], "specular": [0.1, 0.1, 0.1], "spotDirection": [0, -1, -1],
                      "spotCutoff": 20, "quadraticAttenuation": 0.5})";
    lights += "]";
    const std::string plain = R"({"ambient": [0.1, 0.1, 0.1]})";
    for (const std::string& json : {sphere_scene(plain, "", kShiny, kDirectional, kOneSphere),
                                    sphere_scene(plain, "", kShiny, lights, kOneSphere)}) {
        const std::unique_ptr<Prepared> owned = prepare(parse_scene(json, "culled.json"));
    const Prepared& prepared = *owned;
        ClShader shader(runtime, options);
        const GBufferPlanes needed = shader.gbuffer_planes(prepared.inputs);
        CHECK(needed.positions);
        CHECK_FALSE(needed.material);
        FramePipeline complete, reduced;
        complete.set_complete_gbuffer(true);
        ShadedImage complete_image, reduced_image;
        complete.render(prepared.view, LightingRate::per_pixel, shader, prepared.inputs, every_output(), complete_image);
        CHECK(shader.last_culling().culled);
        reduced.render(prepared.view, LightingRate::per_pixel, shader, prepared.inputs, every_output(), reduced_image);
        CHECK(shader.last_culling().culled);
        CHECK(reduced.gbuffer().planes == needed);
        require_same_image(complete_image, reduced_image);
        const test::ImageDifference d =
            reduced_against_reference(complete.gbuffer(), reduced.gbuffer(), reduced_image, prepared.inputs);
        CHECK(d.max_color <= test::kTolerance);
        CHECK(d.non_finite == 0);
    }
}

TEST_CASE("Without a position plane, a pixel whose position would be unusable is lit as the complete frame lights it",
          "[gbuffer_planes]") {
    // A sphere of radius 1.5e18 seen from 2.2e18: its front is 0.7e18 from the eye, its rim
    // beyond PHONGCL_POSITION_MAX = 2^60 (about 1.15e18). There the complete G-buffer's
    // pixels are unusable (emission and global ambient only), and the reduced one stores a
    // zero normal for them; the front is lit in both.
    const Scene scene = parse_scene(R"({"image": {"width": 40, "height": 30, "background": [0, 0, 1]},
        "camera": {"eye": [0, 0, 2.2e18], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 90, "near": 3e17, "far": 1e20},
        "lightModel": {"ambient": [0.5, 0.5, 0.5]},
        "materials": {"m": {"ambient": [0.4, 0.2, 0.2], "diffuse": [0.8, 0.8, 0.8], "emission": [0.1, 0, 0]}},
        "lights": [{"position": [0, 0, 1, 0]}],
        "objects": [{"mesh": "sphere", "material": "m", "transform": {"scale": [1.5e18, 1.5e18, 1.5e18]}}]})",
                                    "far.json");
    const std::unique_ptr<Prepared> owned = prepare(scene);
    const Prepared& prepared = *owned;
    ClShader shader(test_runtime());
    FramePipeline complete, reduced;
    complete.set_complete_gbuffer(true);
    ShadedImage complete_image, reduced_image;
    complete.render(prepared.view, LightingRate::per_pixel, shader, prepared.inputs, every_output(), complete_image);
    reduced.render(prepared.view, LightingRate::per_pixel, shader, prepared.inputs, every_output(), reduced_image);
    REQUIRE_FALSE(reduced.gbuffer().planes.positions);
    const GBuffer& g = reduced.gbuffer();
    std::size_t zeroed = 0, lit = 0;
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
        if (!g.covered(i)) continue;
        if (g.normal_x[i] == 0.0f && g.normal_y[i] == 0.0f && g.normal_z[i] == 0.0f) {
            ++zeroed;
            // By hand: emission + global ambient · ka = (0.1 + 0.5·0.4, 0.5·0.2, 0.5·0.2).
            CHECK(reduced_image.red[i] == Approx(0.3f).margin(1e-6));
            CHECK(reduced_image.green[i] == Approx(0.1f).margin(1e-6));
        } else {
            ++lit;
            CHECK(reduced_image.green[i] > 0.1f);  // some diffuse: N.L > 0 on the front
        }
    }
    CHECK(zeroed > 0);
    CHECK(lit > 0);
    require_same_image(complete_image, reduced_image);
}

TEST_CASE("A G-buffer lacking a plane the kernel reads is refused, and a saved one is complete", "[gbuffer_planes]") {
    const std::unique_ptr<Prepared> owned = prepare(parse_scene(
        sphere_scene(R"({"ambient": [0.1, 0.1, 0.1]})", "", kShiny, kPoint, kOneSphere), "point.json"));
    const Prepared& prepared = *owned;
    RasterOptions raster;
    raster.planes = GBufferPlanes{false, false};
    GBuffer g;
    Rasterizer().draw_gbuffer(prepared.view, g, raster);
    ClShader shader(test_runtime());
    ShadedImage image;
    CHECK_THROWS_AS(shader.shade(g, prepared.inputs, every_output(), image), InternalError);
    // The reference reads every plane it is given, so the pipeline gives it all of them.
    ReferenceShader reference;
    CHECK(reference.gbuffer_planes(prepared.inputs).complete());

    Frame frame = render_scene(test_runtime(), parse_scene(sphere_scene(R"({"ambient": [0.1, 0.1, 0.1]})", "", kShiny,
                                                                         kDirectional, kOneSphere),
                                                            "directional.json"),
                               RenderOptions{}, every_output());
    CHECK(frame.gbuffer.planes.complete());
    RenderOptions fast;
    fast.complete_gbuffer = false;
    frame = render_scene(test_runtime(), parse_scene(sphere_scene(R"({"ambient": [0.1, 0.1, 0.1]})", "", kShiny,
                                                                   kDirectional, kOneSphere),
                                                      "directional.json"),
                         fast, every_output());
    CHECK(frame.gbuffer.planes == (GBufferPlanes{false, false}));
}

TEST_CASE("A band of a G-buffer holds the planes the G-buffer holds, with their rows", "[gbuffer][planes]") {
    // 3 x 4 pixels, normals and coverage only: pixel i has normal (i, 2i, 3i), covered when odd.
    GBuffer whole(3, 4, GBufferPlanes{false, false});
    for (std::size_t i = 0; i < whole.pixel_count(); ++i)
        whole.set(i, glm::vec3(0.0f), glm::vec3(float(i), 2.0f * float(i), 3.0f * float(i)),
                  i % 2 ? 0u : PHONGCL_BACKGROUND);
    const GBuffer band = gbuffer_rows(whole, 1, 3);  // rows 1 and 2: pixels 3 to 8
    CHECK(band.planes == whole.planes);
    REQUIRE(band.sized());
    CHECK(band.pos_x.empty());
    CHECK(band.material.empty());
    CHECK(band.first_row == 1);
    CHECK(band.full_frame_height() == 4);
    for (std::size_t k = 0; k < band.pixel_count(); ++k) {
        const std::size_t i = k + 3;
        CHECK(band.normal_y[k] == 2.0f * float(i));
        CHECK(band.covered(k) == (i % 2 == 1));
    }
}
