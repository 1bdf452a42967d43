// phongcl_bench_culling: where a culled frame's time goes, on the many-light part's scenes.
//
// The many-light part (bench/many_lights.h) times whole frames; this program splits one
// culled frame into its stages, as medians of several frames after a warm-up, for the work on
// the binning (bench/NOTES.md, "Many lights"). It prints a table, writes nothing.
//
//   phongcl_bench_culling [--scene floor|bunny] [--lights L] [--budget E] [--frames N] [--size WxH]
//                         [--tile-size T] [--dense]   (also time the dense kernel once, for the ratio)
//                         [--automatic]  (automatic culling, whose look ahead may pick the dense
//                         kernel, instead of always)
//                         [--versus work-items|host-binning|kept-gbuffer]  (and a second shader
//                         with that option, its frames alternating with the first's, for a
//                         ratio within one run on a busy machine; kept-gbuffer: told that the
//                         G-buffer is the last frame's, as a sequence whose camera stays)
#include "bench/many_lights.h"
#include "bench/statistics.h"
#include "cl/runtime.h"
#include "shading/cl_shader.h"
#include "shading/shaded_image.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

using namespace phongcl;

namespace {

double median_of(std::vector<double> v) { return bench::summarize(std::move(v)).median; }

struct StageTimes {
    std::vector<double> wall, binning, tile_bounds, light_bounds, host_binning, shading, kept;
    int culled = 0;

    void add(const ClShader& shader, double wall_seconds) {
        const CullingReport& r = shader.last_culling();
        wall.push_back(wall_seconds);
        binning.push_back(r.binning_seconds);
        tile_bounds.push_back(r.tile_bounds_seconds);
        light_bounds.push_back(r.light_bounds_seconds);
        host_binning.push_back(r.binning_seconds - r.tile_bounds_seconds - r.light_bounds_seconds);
        shading.push_back(shader.last_kernel_seconds());
        kept.push_back(r.mean_kept);
        culled += r.culled;
    }
    void print(const char* title) const {
        const double b = median_of(binning), s = median_of(shading);
        std::printf("%s\n", title);
        std::printf("  binning          %9.3f  (%.1f%% of binning + shading)\n", 1e3 * b, 100.0 * b / (b + s));
        std::printf("    tile bounds    %9.3f\n", 1e3 * median_of(tile_bounds));
        std::printf("    light bounds   %9.3f\n", 1e3 * median_of(light_bounds));
        std::printf("    host (rest)    %9.3f\n", 1e3 * median_of(host_binning));
        std::printf("  shading          %9.3f\n", 1e3 * s);
        std::printf("  shade() wall     %9.3f\n", 1e3 * median_of(wall));
        std::printf("  lights kept a tile %.2f\n", median_of(kept));
        std::printf("  frames culled      %d of %zu\n", culled, wall.size());
    }
};

}  // namespace

int main(int argc, char** argv) {
    std::string scene_name = "floor";
    int light_count = 4096;
    double budget = 1.0 / 510.0;
    int frames = 9;
    bool dense = false, automatic = false;
    unsigned tile_size = PHONGCL_TILE_SIZE;
    std::string versus;
    bench::FrameSize size{1920, 1080};
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "phongcl_bench_culling: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--scene") scene_name = next();
        else if (a == "--lights") light_count = std::stoi(next());
        else if (a == "--budget") budget = std::stod(next());
        else if (a == "--frames") frames = std::stoi(next());
        else if (a == "--dense") dense = true;
        else if (a == "--automatic") automatic = true;
        else if (a == "--tile-size") tile_size = unsigned(std::stoul(next()));
        else if (a == "--versus") versus = next();
        else if (a == "--size") {
            const std::string s = next();
            if (std::sscanf(s.c_str(), "%dx%d", &size.width, &size.height) != 2) {
                std::fprintf(stderr, "phongcl_bench_culling: --size wants WxH, not '%s'\n", s.c_str());
                return 2;
            }
        } else {
            std::fprintf(stderr, "phongcl_bench_culling: unknown option '%s'\n", a.c_str());
            return 2;
        }
    }
    const auto scene = bench::ManyLightScene::make(scene_name, size, std::string(PHONGCL_SCENE_DIR) + "/meshes/stanford-bunny.obj");
    const ShadingInputs inputs = scene->inputs(light_count);
    ClRuntime runtime;
    ClShaderOptions options;
    options.culling = automatic ? LightCulling::automatic : LightCulling::always;
    options.error_budget = budget;
    options.tile_size = tile_size;
    ClShader shader(runtime, options);
    ClShaderOptions other_options = options;
    if (versus == "work-items")
        other_options.tile_records = TileRecords::work_items;
    else if (versus == "host-binning")
        other_options.binning = CullingBinning::host;
    else if (versus != "kept-gbuffer" && !versus.empty()) {
        std::fprintf(stderr, "phongcl_bench_culling: --versus wants work-items, host-binning or kept-gbuffer, not '%s'\n",
                     versus.c_str());
        return 2;
    }
    ClShader other(runtime, other_options);
    ShadedImage image;
    const ShadeRequest request{};
    StageTimes times, other_times;
    for (int f = 0; f < frames + 1; ++f)
        for (int which = 0; which < (versus.empty() ? 1 : 2); ++which) {
            ClShader& s = which == 0 ? shader : other;
            const auto start = std::chrono::steady_clock::now();
            ShadeRequest r = request;
            r.same_gbuffer = which == 1 && versus == "kept-gbuffer" && f > 0;
            s.shade(scene->gbuffer(), inputs, r, image);
            const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            if (f > 0) (which == 0 ? times : other_times).add(s, w);  // the first builds the programs
        }
    char title[256];
    std::snprintf(title, sizeof title, "%s, %d lights, E = %.6g, %dx%d, medians of %d frames (ms)", scene_name.c_str(),
                  light_count, budget, size.width, size.height, frames);
    times.print(title);
    if (!versus.empty()) {
        other_times.print(("versus " + versus + ", frames alternating with the above").c_str());
        std::printf("  binning ratio (versus / first) %.3f, shading ratio %.3f\n",
                    median_of(other_times.binning) / median_of(times.binning),
                    median_of(other_times.shading) / median_of(times.shading));
    }
    const double b = median_of(times.binning), s = median_of(times.shading);
    if (dense) {
        ClShaderOptions dense_options;
        dense_options.culling = LightCulling::off;
        ClShader dense_shader(runtime, dense_options);
        dense_shader.shade(scene->gbuffer(), inputs, request, image);
        dense_shader.shade(scene->gbuffer(), inputs, request, image);
        const double d = dense_shader.last_kernel_seconds();
        std::printf("  dense shading    %9.3f  (culled frame %.1fx faster, shading %.1fx)\n", 1e3 * d, d / (b + s), d / s);
    }
    return 0;
}
