// Benchmarks, the scenes: the frames every method is timed on, with their lights for each point.
//
// Both are in eye space from the start (the camera sits at the origin looking down −z), so the
// synthetic light sets of bench/synthetic.h, placed around the box of surfaces, light either.
#pragma once

#include "bench/bench_options.h"
#include "bench/synthetic.h"
#include "gbuffer/gbuffer.h"
#include "scene/mesh.h"
#include "geometry/view_geometry.h"
#include "scene/scene.h"
#include "shading/shading_inputs.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace phongcl::bench {

// One seed for every G-buffer, light set and pixel sample, so a rerun measures the same work.
inline constexpr std::uint64_t kBenchSeed = 20240601;

// The shininess of the sweep and of every part but the shininess part: a whole 32, for which
// the exact kernel's power is 5 squarings.
inline constexpr double kBenchShininess = 32.0;

// What both scenes' surfaces are made of: one material with shininess q (kBenchShininess but
// in the shininess part), no emission. One material keeps the kernels on their
// neighbouring-pixels-share-a-material path, as a real object does.
Material bench_material(double shininess = kBenchShininess);

class BenchScene {
public:
    const std::string& name() const { return name_; }
    int width() const { return gbuffer_.width; }
    int height() const { return gbuffer_.height; }
    std::size_t pixel_count() const { return gbuffer_.pixel_count(); }
    std::size_t covered_pixels() const { return covered_; }
    // Its material's shininess q as it was asked for (the material holds it as a float).
    double shininess() const { return shininess_; }

    // The frame's G-buffer: made for the synthetic scene, rasterized once for the bunny.
    const GBuffer& gbuffer() const { return gbuffer_; }
    // The shading inputs with `count` synthetic lights of `kind` (make_synthetic_lights).
    ShadingInputs inputs(LightKind kind, int count) const;

    // A scene with a mesh can be rasterized, so its frames are timed end to end and it can
    // be shaded per vertex and per face.
    bool has_mesh() const { return !meshes_.empty(); }
    // The geometry stage for one frame: the mesh moved into eye space (points into this object).
    ViewGeometry view() const;
    const glm::vec3& background() const { return inputs_.background; }
    // The scene the bunny's frame was rasterized from (empty for the synthetic frame).
    const Scene& scene() const { return scene_; }
    std::size_t triangle_count() const;
    std::size_t vertex_count() const;

    // Fully covered: every pixel a surface between 3 and 6 units away (make_synthetic_gbuffer),
    // of bench_material(shininess). The G-buffer does not depend on the shininess.
    static std::unique_ptr<BenchScene> synthetic(FrameSize size, double shininess = kBenchShininess);
    // The Stanford bunny, centered where the synthetic surfaces are and scaled so that its
    // body fills most of the frame (its ears and sides cut by the frame's edges).
    static std::unique_ptr<BenchScene> bunny(FrameSize size, const std::filesystem::path& mesh_file);

private:
    BenchScene() = default;

    std::string name_;
    GBuffer gbuffer_;
    std::size_t covered_ = 0;
    double shininess_ = kBenchShininess;
    ShadingInputs inputs_;  // everything but the lights
    Scene scene_;
    std::vector<Mesh> meshes_;
    MaterialTable table_;
};

}  // namespace phongcl::bench
