// Benchmark for stage 3, rasterization: the Stanford bunny filling a 1920×1080 frame, into the G-buffer.
//
// Prints medians over timed runs after warm-up runs, for one thread and for all threads,
// interleaved so both see the same machine load; compare them as a ratio within one run.
// Usage: phongcl_bench_raster [runs] [width height] [mesh.obj]
#include "geometry/rasterizer.h"
#include "geometry/vertex_normals.h"
#include "geometry/view_geometry.h"
#include "support/simple_obj.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

using namespace phongcl;

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double milliseconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

struct Series {
    std::vector<double> transform, vertex, setup, tiles, total;
};

}  // namespace

int main(int argc, char** argv) {
    const int runs = argc > 1 ? std::atoi(argv[1]) : 31;
    const int width = argc > 3 ? std::atoi(argv[2]) : 1920;
    const int height = argc > 3 ? std::atoi(argv[3]) : 1080;
    const std::string path = argc > 4 ? argv[4] : std::string(PHONGCL_SCENE_DIR) + "/meshes/stanford-bunny.obj";

    Mesh mesh = testing::read_obj_positions(path);
    compute_vertex_normals(mesh);
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);

    // Frame the mesh's bounding box so its height fills the frame, seen from the front.
    Scene scene;
    scene.image.width = width;
    scene.image.height = height;
    const glm::vec3 center = 0.5f * (lo + hi);
    const float half_height = 0.5f * std::max(hi.y - lo.y, (hi.x - lo.x) * height / width);
    const float distance = half_height / std::tan(glm::radians(22.5f)) + 0.5f * (hi.z - lo.z);
    scene.camera.eye = center + glm::vec3(0.0f, 0.0f, distance);
    scene.camera.target = center;
    scene.camera.near = 0.1f * distance;
    scene.camera.far = 10.0f * distance;
    Object object;
    object.mesh = path;
    object.cull = CullFace::back;
    scene.objects.push_back(object);
    const std::vector<Mesh> meshes{mesh};
    const std::vector<std::vector<std::uint32_t>> materials{{0}};

    const int all_threads = std::max(1, int(std::thread::hardware_concurrency()));
    const std::vector<int> thread_counts = all_threads > 1 ? std::vector<int>{1, all_threads} : std::vector<int>{1};
    std::vector<Series> series(thread_counts.size());
    Rasterizer rasterizer;
    GBuffer gbuffer;
    RasterStats stats;
    const int warm_up = 5;
    for (int run = 0; run < warm_up + runs; ++run)
        for (std::size_t k = 0; k < thread_counts.size(); ++k) {
            const auto start = std::chrono::steady_clock::now();
            const ViewGeometry view = transform_to_view(scene, meshes, materials);
            const double transform_ms = milliseconds_since(start);
            RasterOptions options;
            options.threads = thread_counts[k];
            options.stats = &stats;
            rasterizer.draw_gbuffer(view, gbuffer, options);
            const double total_ms = milliseconds_since(start);
            if (run < warm_up) continue;
            series[k].transform.push_back(transform_ms);
            series[k].vertex.push_back(stats.vertex_seconds * 1e3);
            series[k].setup.push_back(stats.setup_seconds * 1e3);
            series[k].tiles.push_back(stats.tile_seconds * 1e3);
            series[k].total.push_back(total_ms);
        }

    std::size_t covered = 0;
    for (std::size_t i = 0; i < gbuffer.pixel_count(); ++i) covered += gbuffer.covered(i);
    std::printf("mesh %s: %zu triangles, %zu vertices\n", path.c_str(), mesh.triangles.size(), mesh.positions.size());
    std::printf("frame %dx%d: %zu pixels covered (%.1f%%), %zu triangles drawn, %zu triangle-tile pairs\n", width,
                height, covered, 100.0 * double(covered) / double(gbuffer.pixel_count()), stats.triangles,
                stats.bin_entries);
    std::printf("medians of %d runs after %d warm-up runs, milliseconds:\n", runs, warm_up);
    std::printf("%8s %10s %8s %8s %8s %8s\n", "threads", "transform", "vertex", "setup", "tiles", "total");
    for (std::size_t k = 0; k < thread_counts.size(); ++k)
        std::printf("%8d %10.3f %8.3f %8.3f %8.3f %8.3f\n", thread_counts[k], median(series[k].transform),
                    median(series[k].vertex), median(series[k].setup), median(series[k].tiles), median(series[k].total));
    if (thread_counts.size() > 1)
        std::printf("speed-up %d threads / 1 thread: %.2f\n", thread_counts.back(),
                    median(series.front().total) / median(series.back().total));
}
