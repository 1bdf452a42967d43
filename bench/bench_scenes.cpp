// Benchmarks, the scenes: the synthetic frame and the bunny, built once per frame size.
#include "bench/bench_scenes.h"

#include "gbuffer/rasterizer.h"
#include "geometry/scene_meshes.h"
#include "scene/obj_loader.h"


#include <algorithm>
#include <cmath>
#include <limits>

namespace phongcl::bench {

namespace {

constexpr float kFovyDegrees = 45.0f;  // as make_synthetic_gbuffer's rays
// Where the bunny's bounding box is centered, on the axis halfway through the synthetic box.
constexpr float kBunnyDistance = 0.5f * (kSyntheticNearestSurface + kSyntheticFarthestSurface);
// The bounding box's height over the frame's: above 1 the frame cuts the ears and the body
// fills most of it, as a close-up does.
constexpr float kBunnyZoom = 1.35f;

const glm::vec3 kBackground{0.05f, 0.05f, 0.1f};

std::size_t count_covered(const GBuffer& g) {
    std::size_t covered = 0;
    for (std::size_t i = 0; i < g.pixel_count(); ++i) covered += g.covered(i);
    return covered;
}

}  // namespace

Material bench_material(double shininess) {
    Material m;
    m.diffuse = {0.75f, 0.6f, 0.45f};
    m.ambient = 0.5f * m.diffuse;
    m.specular = glm::vec3(0.5f);
    m.shininess = float(shininess);
    return m;
}

ShadingInputs BenchScene::inputs(LightKind kind, int count) const {
    ShadingInputs inputs = inputs_;
    inputs.lights = make_synthetic_lights(kind, count, kBenchSeed);
    return inputs;
}

ViewGeometry BenchScene::view() const { return transform_to_view(scene_, meshes_, table_.object_materials); }

std::size_t BenchScene::triangle_count() const {
    std::size_t n = 0;
    for (const Mesh& m : meshes_) n += m.triangles.size();
    return n;
}

std::size_t BenchScene::vertex_count() const {
    std::size_t n = 0;
    for (const Mesh& m : meshes_) n += m.positions.size();
    return n;
}

std::unique_ptr<BenchScene> BenchScene::synthetic(FrameSize size, double shininess) {
    std::unique_ptr<BenchScene> s(new BenchScene);
    s->name_ = "synthetic";
    s->shininess_ = shininess;
    s->gbuffer_ = make_synthetic_gbuffer(size.width, size.height, 1, kBenchSeed);
    s->covered_ = count_covered(s->gbuffer_);
    s->inputs_ = make_synthetic_inputs(LightKind::point, 0, 1, kBenchSeed);
    s->inputs_.materials = {bench_material(shininess)};
    s->inputs_.background = kBackground;
    return s;
}

std::unique_ptr<BenchScene> BenchScene::bunny(FrameSize size, const std::filesystem::path& mesh_file) {
    std::unique_ptr<BenchScene> s(new BenchScene);
    s->name_ = "bunny";
    const Mesh mesh = load_obj(mesh_file);
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const glm::vec3& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);

    Scene& scene = s->scene_;
    scene.source = mesh_file;
    scene.image.width = size.width;
    scene.image.height = size.height;
    scene.image.background = kBackground;
    // The camera at the origin looking down −z: eye space is world space.
    scene.camera.eye = glm::vec3(0.0f);
    scene.camera.target = glm::vec3(0.0f, 0.0f, -1.0f);
    scene.camera.fovy = kFovyDegrees;
    scene.camera.near = 1.0f;
    scene.camera.far = 10.0f;
    scene.materials = {bench_material()};
    scene.material_names = {"bench"};
    const float frame_height = 2.0f * kBunnyDistance * std::tan(glm::radians(0.5f * kFovyDegrees));
    const float scale = kBunnyZoom * frame_height / std::max(hi.y - lo.y, 1e-6f);
    Object object;
    object.mesh = mesh_file.string();
    object.mesh_path = mesh_file;
    object.material = 0;
    object.cull = CullFace::back;
    object.transform.scale = glm::vec3(scale);
    object.transform.translate = glm::vec3(0.0f, 0.0f, -kBunnyDistance) - scale * 0.5f * (lo + hi);
    scene.objects = {object};

    s->meshes_ = build_scene_meshes(scene, [&mesh](const std::filesystem::path&) { return mesh; });
    s->table_ = build_material_table(scene, s->meshes_);
    const ViewGeometry view = s->view();
    s->inputs_ = make_shading_inputs(scene, view.camera.view_from_world, s->table_);
    s->gbuffer_ = rasterize_gbuffer(view);
    s->covered_ = count_covered(s->gbuffer_);
    return s;
}

}  // namespace phongcl::bench
