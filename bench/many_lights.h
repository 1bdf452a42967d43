// Benchmarks, the many-light part: light culling within an error budget against the dense kernel.
//
// Two scenes, each rasterized through the geometry stage:
//  - floor: a 400 × 400 plane seen from 100 units above at 55° below the horizon (it fills the
//    frame), under L small pools of light 0.1 to 0.3 above it (kc 1, kq 20, diffuse up to 2),
//    spread uniformly over the part of the floor the frame sees: each light adds more than
//    1/510 only within about 2 units of its foot, a small share of the frame (the run measures
//    it: reach_share in the CSV header), so most lights are far from most tiles;
//  - bunny: the Stanford bunny of the other parts among L point lights spread uniformly through
//    the box of its visible surface (kc 1, kq 2000, diffuse up to 1): lights in a volume, whose
//    1/d² tails do not fall off as fast as a floor's 1/d³.
// At each L every method runs on the same inputs: the dense exact kernel (culling off), and the
// exact kernel culling with each error budget E (culling always). Each gets a warm-up where it
// is cheap, then repetitions run round-robin; a row holds the medians of the binning time
// (bounds kernel + merge + culling, wall), the shading kernel's device time and their sum, the
// ratios to the dense kernel of the same rounds, the lights a lit tile kept, and the largest
// error against the dense image (every pixel) and against the double reference (a sample of
// pixels), which must be at most E + 2^-12.
// The fallback check: 256 directional lights, then 256 point lights that reach everywhere
// (weak attenuation), with culling automatic at E = 1/510 against the dense kernel; its cost
// is the binning the automatic mode spends before it gives up.
#pragma once

#include "bench/bench_options.h"
#include "bench/progress.h"
#include "cl/runtime.h"
#include "gbuffer/gbuffer.h"
#include "geometry/material_table.h"
#include "scene/mesh.h"
#include "scene/scene.h"
#include "shading/shading_inputs.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace phongcl::bench {

// What the float sums may add to the budget: the tests' tolerance for 10,000 lights and more.
inline constexpr double kManyLightsTolerance = 0x1p-12;

struct ManyLightsSettings {
    FrameSize size{1920, 1080};
    std::vector<std::string> scenes{"floor", "bunny"};
    std::vector<int> lights{256, 1024, 4096, 16384, 65536};
    std::vector<double> budgets{0.0, 1.0 / 510.0, 1.0 / 255.0, 4.0 / 255.0};
    // The method culled-host: culling at this budget with the bounds on the host in double
    // (ClShaderOptions::binning), beside the device's; negative: not run.
    double host_binning_budget = 1.0 / 510.0;
    // A method whose one run is predicted (linear in L from its previous point) to take more
    // is not run at this L or any larger one; nor is a budget below one whose run took more.
    double run_limit_seconds = 10.0;
    // What the repetitions of one point may take together, all methods: each method gets an
    // equal share, so a dear one repeats less (but min_repetitions where 3 runs fit in 3 × the
    // run limit).
    double point_budget_seconds = 40.0;
    int min_repetitions = 3;
    int max_repetitions = 7;
    double reference_budget_seconds = 0.5;  // sizes the reference's pixel sample at each point
    bool fallback = true;
    int fallback_lights = 256;
    int fallback_repetitions = 7;
    int opencl_threads = 1;
    // light_reach_share's measurement: this many of the scene's lights, on this many pixels.
    int reach_lights = 64;
    std::size_t reach_pixels = 16384;
};

// The scenes, built once per frame size.
class ManyLightScene {
public:
    // "floor" or "bunny"; the bunny's mesh from `bunny_mesh`. Throws std::invalid_argument for another name.
    static std::unique_ptr<ManyLightScene> make(const std::string& name, FrameSize size,
                                                const std::filesystem::path& bunny_mesh);

    const std::string& name() const { return name_; }
    const GBuffer& gbuffer() const { return gbuffer_; }
    std::size_t covered_pixels() const { return covered_; }
    // The inputs with `count` of the scene's lights, in eye space; the lights of a smaller
    // count are the first of a larger one.
    ShadingInputs inputs(int count) const;
    // The fallback check's inputs: `count` directional lights, or point lights 20 to 60 units
    // above the scene's with weak attenuation (kq = 10^-4) that reach every pixel; each light's
    // diffuse is scaled by 2/count.
    ShadingInputs fallback_inputs(int count, bool directional) const;
    // One line for the CSV header.
    const std::string& description() const { return description_; }

private:
    ManyLightScene() = default;
    std::vector<Light> world_lights(int count) const;

    std::string name_, description_;
    ShadingInputs base_;  // everything but the lights
    glm::mat4 view_from_world_{1.0f};
    GBuffer gbuffer_;
    std::size_t covered_ = 0;
    glm::vec3 light_box_min_{0.0f}, light_box_max_{0.0f};  // world space
    // The floor: the frame's view of it, to keep lights where the frame sees the floor.
    glm::mat4 clip_from_world_{1.0f};
};

// The share of the frame's pixels where one light of the scene adds more than `threshold` in
// some channel (measured with the double reference on `sample_pixels` random pixels), averaged
// over `light_count` of the scene's lights.
double light_reach_share(const ManyLightScene& scene, int light_count, double threshold, std::size_t sample_pixels);

struct ManyLightsRow {
    std::string scene;
    std::string part;          // many-lights, fallback
    std::string light_kind;    // point, directional
    int lights = 0;
    int width = 0, height = 0;
    int threads = 0;
    std::string method;        // dense, culled, culled-host (binning on the host), automatic
    double error_budget = 0;   // E; NaN for dense
    int repetitions = 0;
    double binning_s = NAN, shading_s = NAN, shading_s_min = NAN, shading_s_max = NAN;
    double total_s = NAN;      // binning + shading, median over the repetitions
    double wall_s = NAN;       // the shade() call
    double dense_shading_s = NAN, dense_total_s = NAN;  // the dense kernel in the same rounds
    bool dense_extrapolated = false;  // the dense kernel was over the limit: its times are the previous L's × the L ratio
    double shading_ratio = NAN, total_ratio = NAN, wall_ratio = NAN;  // this / dense
    double pixel_lights_per_s = NAN;  // frame pixels × L / total_s
    bool tried = false, culled = false;
    double mean_kept = NAN, mean_kept_fraction = NAN, largest_dropped_bound = NAN;
    double max_error_vs_dense = NAN;      // every pixel, clamped colour, any channel
    double max_error_vs_reference = NAN;  // the covered pixels of the sample
    std::size_t reference_pixels = 0;
    double error_limit = NAN;             // E + kManyLightsTolerance: both errors must stay within it
    double fma_peak_gflops_now = NAN;
    std::string note;

    bool measured() const { return repetitions > 0; }
    // Both measured errors within error_limit (true where there is nothing to check).
    bool within_limit() const;
};

const std::vector<std::string>& many_lights_columns();
std::vector<std::string> many_lights_row(const ManyLightsRow& row);

struct ManyLightsSummary {
    // For the results file's header: each scene's description, and reach_share.<scene>, the
    // share of the frame where one light adds more than 1/510 (light_reach_share).
    std::vector<std::pair<std::string, std::string>> header;
    int violations = 0;  // rows whose measured error exceeded E + kManyLightsTolerance
};

// Runs the part: every scene of `settings`, then the fallback check (on the first scene),
// handing each row to `sink` as it is done. `progress` (may be null) hears of each point.
ManyLightsSummary run_many_lights(ClRuntime& runtime, const ManyLightsSettings& settings,
                                  const std::filesystem::path& bunny_mesh,
                                  const std::function<void(const ManyLightsRow&)>& sink,
                                  ProgressLine* progress = nullptr);

// What the part is predicted to take, for the progress line.
double planned_many_lights_seconds(const ManyLightsSettings& settings);

}  // namespace phongcl::bench
