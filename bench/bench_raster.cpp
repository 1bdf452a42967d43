// Benchmark for stage 3, rasterization: the Stanford bunny filling a 1920×1080 frame, into the G-buffer.
//
// One thread and all threads run interleaved, one after the other in every iteration, so both
// see the same machine load (other processes may share the two cores). Prints medians and
// minima after warm-up, in milliseconds, and the median ratio of each to the one-thread run
// of the same iteration. The mesh is read by the scene stage's OBJ loader, the statistics are
// the benchmark support library's (bench/statistics.h).
// Usage: phongcl_bench_raster [runs] [width height] [mesh.obj]
#include "bench/statistics.h"
#include "gbuffer/rasterizer.h"
#include "geometry/vertex_normals.h"
#include "geometry/view_geometry.h"
#include "scene/obj_loader.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

using namespace phongcl;

namespace {

double median(const std::vector<double>& v) { return bench::summarize(v).median; }

double milliseconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

struct Variant {
    std::string name;
    int threads;
    GBufferPlanes planes;
    std::vector<double> transform, vertex, setup, tiles, total, ratio, ratio_every_plane;
    GBuffer gbuffer;  // its own, so no variant resizes another's planes between runs
};

// A camera that frames the mesh's bounding box from the front, its height filling the frame.
Scene framing_scene(const Mesh& mesh, int width, int height) {
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    Scene scene;
    scene.image.width = width;
    scene.image.height = height;
    const glm::vec3 center = 0.5f * (lo + hi);
    const float half_height = 0.5f * std::max(hi.y - lo.y, (hi.x - lo.x) * float(height) / float(width));
    const float distance = half_height / std::tan(glm::radians(22.5f)) + 0.5f * (hi.z - lo.z);
    scene.camera.eye = center + glm::vec3(0.0f, 0.0f, distance);
    scene.camera.target = center;
    scene.camera.near = 0.1f * distance;
    scene.camera.far = 10.0f * distance;
    Object object;
    object.mesh = "bench";
    object.cull = CullFace::back;
    scene.objects.push_back(object);
    return scene;
}

}  // namespace

int main(int argc, char** argv) {
    const int runs = argc > 1 ? std::atoi(argv[1]) : 51;
    const int width = argc > 3 ? std::atoi(argv[2]) : 1920;
    const int height = argc > 3 ? std::atoi(argv[3]) : 1080;
    const std::string path = argc > 4 ? argv[4] : std::string(PHONGCL_SCENE_DIR) + "/meshes/stanford-bunny.obj";

    Mesh mesh = load_obj(path);
    if (mesh.normals.empty()) compute_vertex_normals(mesh);
    const std::vector<Mesh> meshes{mesh};
    const Scene scene = framing_scene(mesh, width, height);
    const std::vector<std::vector<std::uint32_t>> materials{{0}};

    const int all_threads = std::max(1, int(std::thread::hardware_concurrency()));
    std::vector<Variant> variants;
    for (int threads : all_threads > 1 ? std::vector<int>{1, all_threads} : std::vector<int>{1})
        variants.push_back({std::to_string(threads) + (threads == 1 ? " thread" : " threads"), threads,
                            GBufferPlanes::all(), {}, {}, {}, {}, {}, {}, {}, {}});
    // Every thread, storing only the planes a scene needs (gbuffer/gbuffer.h): positional
    // lights and one material (positions, normals, coverage), directional lights and one
    // material (normals, coverage). "vs all planes" pairs each with the variant before them.
    const std::size_t every_plane = variants.size() - 1;
    variants.push_back({"pos+n+cov", all_threads, GBufferPlanes{true, false}, {}, {}, {}, {}, {}, {}, {}, {}});
    variants.push_back({"n+cov", all_threads, GBufferPlanes{false, false}, {}, {}, {}, {}, {}, {}, {}, {}});

    Rasterizer rasterizer;
    RasterStats stats;
    const int warm_up = 5;
    for (int run = 0; run < warm_up + runs; ++run)
        for (std::size_t index = 0; index < variants.size(); ++index) {
            Variant& v = variants[index];
            const auto start = std::chrono::steady_clock::now();
            const ViewGeometry view = transform_to_view(scene, meshes, materials);
            const double transform_ms = milliseconds_since(start);
            RasterOptions options;
            options.threads = v.threads;
            options.stats = &stats;
            options.planes = v.planes;
            rasterizer.draw_gbuffer(view, v.gbuffer, options);
            const double total_ms = milliseconds_since(start);
            if (run < warm_up) continue;
            v.transform.push_back(transform_ms);
            v.vertex.push_back(stats.vertex_seconds * 1e3);
            v.setup.push_back(stats.setup_seconds * 1e3);
            v.tiles.push_back(stats.tile_seconds * 1e3);
            v.total.push_back(total_ms);
            v.ratio.push_back(total_ms / variants.front().total.back());
            if (index >= every_plane) v.ratio_every_plane.push_back(total_ms / variants[every_plane].total.back());
        }
    const GBuffer& gbuffer = variants.front().gbuffer;

    std::size_t covered = 0;
    for (std::size_t i = 0; i < gbuffer.pixel_count(); ++i) covered += gbuffer.covered(i);
    std::printf("mesh %s: %zu triangles, %zu vertices\n", path.c_str(), mesh.triangles.size(), mesh.positions.size());
    std::printf("frame %dx%d: %zu pixels covered (%.1f%%), %zu triangles drawn, %zu triangle-tile pairs\n", width,
                height, covered, 100.0 * double(covered) / double(gbuffer.pixel_count()), stats.triangles,
                stats.bin_entries);
    std::printf("medians of %d interleaved runs after %d warm-up runs, milliseconds:\n", runs, warm_up);
    std::printf("%-10s %9s %7s %7s %7s %7s %9s %9s %13s\n", "variant", "transform", "vertex", "setup", "tiles",
                "total", "min total", "vs first", "vs all planes");
    for (const Variant& v : variants)
        std::printf("%-10s %9.3f %7.3f %7.3f %7.3f %7.3f %9.3f %9.2f %13.3f\n", v.name.c_str(), median(v.transform),
                    median(v.vertex), median(v.setup), median(v.tiles), median(v.total), bench::summarize(v.total).min,
                    median(v.ratio), v.ratio_every_plane.empty() ? 0.0 : median(v.ratio_every_plane));
}
