// Benchmarks, the frame part: per-stage times of a sequence, and the process it saves per frame.
#include "bench/frames.h"

#include "bench/bench_scenes.h"
#include "bench/csv_writer.h"
#include "bench/statistics.h"
#include "bench/synthetic.h"
#include "image/frame_pattern.h"
#include "image/image_io.h"
#include "render/frame_sequence.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <thread>

#include <sys/wait.h>

namespace phongcl::bench {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

nlohmann::ordered_json json_vec(const glm::vec3& v) { return {v.x, v.y, v.z}; }
nlohmann::ordered_json json_vec(const glm::vec4& v) { return {v.x, v.y, v.z, v.w}; }

// The scene as a scene file, for the `phongcl render` processes: every value the bench sets,
// floats written in full (a double holds a float exactly, and reads back as the same float).
std::string scene_file_text(const Scene& scene) {
    nlohmann::ordered_json root;
    root["image"] = {{"width", scene.image.width},
                     {"height", scene.image.height},
                     {"background", json_vec(scene.image.background)}};
    root["camera"] = {{"eye", json_vec(scene.camera.eye)},   {"target", json_vec(scene.camera.target)},
                      {"up", json_vec(scene.camera.up)},     {"fovy", scene.camera.fovy},
                      {"near", scene.camera.near},           {"far", scene.camera.far}};
    const Material& m = scene.materials.at(0);
    root["materials"]["bench"] = {{"ambient", json_vec(m.ambient)},   {"diffuse", json_vec(m.diffuse)},
                                  {"specular", json_vec(m.specular)}, {"emission", json_vec(m.emission)},
                                  {"shininess", m.shininess}};
    root["lights"] = nlohmann::ordered_json::array();
    for (const Light& l : scene.lights)
        root["lights"].push_back({{"ambient", json_vec(l.ambient)},
                                  {"diffuse", json_vec(l.diffuse)},
                                  {"specular", json_vec(l.specular)},
                                  {"position", json_vec(l.position)},
                                  {"constantAttenuation", l.constant_attenuation},
                                  {"linearAttenuation", l.linear_attenuation},
                                  {"quadraticAttenuation", l.quadratic_attenuation}});
    const Object& o = scene.objects.at(0);
    root["objects"] = {{{"mesh", o.mesh_path.string()},
                        {"material", "bench"},
                        {"transform",
                         {{"translate", json_vec(o.transform.translate)},
                          {"rotate", json_vec(o.transform.rotate_degrees)},
                          {"scale", json_vec(o.transform.scale)}}}}};
    return root.dump(1);
}

// Wall seconds of one `phongcl render SCENE -o OUT`; throws when it fails.
double time_process(const fs::path& cli, const fs::path& scene, const fs::path& out) {
    const std::string command =
        "'" + cli.string() + "' render '" + scene.string() + "' -o '" + out.string() + "' > /dev/null 2>&1";
    const auto start = Clock::now();
    const int status = std::system(command.c_str());
    const double seconds = seconds_since(start);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw std::runtime_error("the frame part's baseline failed: " + command);
    return seconds;
}

// "positions+normals+coverage" and the like: the planes a G-buffer holds.
std::string planes_name(const GBufferPlanes& p) {
    return std::string(p.positions ? "positions+" : "") + "normals" + (p.material ? "+material" : "+coverage");
}

}  // namespace

const std::vector<std::string>& frames_columns() {
    static const std::vector<std::string> columns = {
        "scene", "lights", "width", "height", "frames", "raster_ms", "shade_ms", "raster_shade_ms",
        "raster_shade_fps", "encode_ms", "png_smallest_ms", "png_fastest_ms", "png_sequence_ms", "writer_threads", "png_core_writers_ms", "png_sequence_fps", "png_over_raster_shade",
        "process_ms", "process_over_png_sequence", "planes", "raster_every_plane_ms", "shade_every_plane_ms",
        "raster_over_every_plane", "shade_over_every_plane"};
    return columns;
}

std::vector<std::string> frames_row(const FramesRow& r) {
    return {"bunny", std::to_string(r.lights), std::to_string(r.width), std::to_string(r.height),
            std::to_string(r.frames), format_number(r.raster_ms), format_number(r.shade_ms),
            format_number(r.raster_shade_ms), format_number(r.raster_shade_fps), format_number(r.encode_ms),
            format_number(r.png_smallest_ms), format_number(r.png_fastest_ms), 
            format_number(r.png_sequence_ms), std::to_string(r.writer_threads), format_number(r.png_core_writers_ms), format_number(r.png_sequence_fps),
            format_number(r.png_over_raster_shade), format_number(r.process_ms),
            format_number(r.process_over_png_sequence), r.planes, format_number(r.raster_every_plane_ms),
            format_number(r.shade_every_plane_ms), format_number(r.raster_over_every_plane),
            format_number(r.shade_over_every_plane)};
}

std::vector<std::pair<std::string, std::string>> run_frames(ClRuntime& runtime, const FramesSettings& settings,
                                                            const fs::path& bunny_mesh,
                                                            const std::function<void(const FramesRow&)>& sink) {
    const std::unique_ptr<BenchScene> bunny = BenchScene::bunny(settings.size, bunny_mesh);
    Scene scene = bunny->scene();
    // Looking at the bunny's center rather than down −z from the origin: the same view (eye
    // space is still world space), and an orbit about the target circles the bunny.
    scene.camera.target = glm::vec3(0.0f, 0.0f, -0.5f * (kSyntheticNearestSurface + kSyntheticFarthestSurface));
    fs::create_directories(settings.scratch);
    SequenceSettings sequence_settings;
    sequence_settings.frames = settings.frames;
    sequence_settings.orbit_degrees = 360.0;
    const ShadeRequest png_request{false, false, true};

    for (int lights : settings.lights) {
        scene.lights = make_synthetic_lights(LightKind::point, lights, kBenchSeed);
        FramesRow row;
        row.lights = lights;
        row.width = settings.size.width;
        row.height = settings.size.height;
        row.frames = settings.frames;

        // What `phongcl render --frames` does: only the planes the scene's shading reads.
        RenderOptions reduced_options;
        reduced_options.complete_gbuffer = false;
        FrameSequence sequence(runtime, scene, reduced_options, png_request, sequence_settings);
        FrameSequence every_plane(runtime, scene, RenderOptions{}, png_request, sequence_settings);
        ShadedImage image;
        for (int k = 0; k < std::min(2, settings.frames); ++k) {  // builds the kernels
            sequence.render(k, image);
            every_plane.render(k, image);
        }
        row.planes = planes_name(sequence.gbuffer_planes());
        std::vector<double> raster, shade, both, raster_all, shade_all, raster_ratio, shade_ratio;
        for (int pass = 0; pass < settings.repetitions; ++pass)
            for (int k = 0; k < settings.frames; ++k) {
                const FrameStageTimes t = sequence.render(k, image);
                const FrameStageTimes all = every_plane.render(k, image);
                raster.push_back(t.raster_seconds);
                shade.push_back(t.shade_seconds);
                both.push_back(t.raster_seconds + t.shade_seconds);
                raster_all.push_back(all.raster_seconds);
                shade_all.push_back(all.shade_seconds);
                raster_ratio.push_back(t.raster_seconds / all.raster_seconds);
                shade_ratio.push_back(t.shade_seconds / all.shade_seconds);
            }
        row.raster_ms = 1e3 * summarize(raster).median;
        row.shade_ms = 1e3 * summarize(shade).median;
        row.raster_shade_ms = 1e3 * summarize(both).median;
        row.raster_shade_fps = 1e3 / row.raster_shade_ms;
        row.raster_every_plane_ms = 1e3 * summarize(raster_all).median;
        row.shade_every_plane_ms = 1e3 * summarize(shade_all).median;
        row.raster_over_every_plane = summarize(raster_ratio).median;
        row.shade_over_every_plane = summarize(shade_ratio).median;

        const FramePattern pattern((settings.scratch / "frame_%04d.png").string(), "--scratch");
        std::vector<double> png_wall, core_writers_wall, encode;
        row.writer_threads = std::max(1, int(std::thread::hardware_concurrency()));
        for (int pass = 0; pass < settings.png_repetitions; ++pass) {
            const SequenceSummary s = render_sequence(sequence, pattern, false, nullptr, nullptr);
            png_wall.push_back(s.wall_seconds / s.frames_rendered);
            encode.push_back(s.encode_seconds / s.frames_written);
            const SequenceSummary more = render_sequence(sequence, pattern, false, nullptr, nullptr, row.writer_threads);
            core_writers_wall.push_back(more.wall_seconds / more.frames_rendered);
        }
        row.png_sequence_ms = 1e3 * summarize(png_wall).median;
        row.png_core_writers_ms = 1e3 * summarize(core_writers_wall).median;
        row.png_sequence_fps = 1e3 / row.png_sequence_ms;
        row.encode_ms = 1e3 * summarize(encode).median;
        row.png_over_raster_shade = row.png_sequence_ms / row.raster_shade_ms;
        std::vector<double> smallest, fastest;
        const fs::path alone = settings.scratch / "alone.png";
        for (int pass = 0; pass < settings.repetitions; ++pass)
            for (const PngCompression png : {PngCompression::smallest, PngCompression::fastest}) {
                const auto start = Clock::now();
                write_image(alone, image, false, png);
                (png == PngCompression::smallest ? smallest : fastest).push_back(seconds_since(start));
            }
        row.png_smallest_ms = 1e3 * summarize(smallest).median;
        row.png_fastest_ms = 1e3 * summarize(fastest).median;

        const fs::path scene_path = settings.scratch / ("bunny_" + std::to_string(lights) + ".json");
        std::ofstream(scene_path) << scene_file_text(scene);
        const fs::path single = settings.scratch / "single.png";
        // A warm-up: the first process of a light count builds its kernel into PoCL's cache,
        // where a user's later renders find it; the OBJ file is in the page cache after it too.
        time_process(settings.cli, scene_path, single);
        std::vector<double> process;
        for (int run = 0; run < settings.process_runs; ++run)
            process.push_back(time_process(settings.cli, scene_path, single));
        row.process_ms = 1e3 * summarize(process).median;
        row.process_over_png_sequence = row.process_ms / row.png_sequence_ms;
        sink(row);
    }
    std::error_code ignored;
    fs::remove_all(settings.scratch, ignored);
    char text[300];
    std::snprintf(text, sizeof text,
                  "Stanford bunny, %zu triangles, at %dx%d, the camera orbiting it 360 degrees over %d frames (every "
                  "frame rasterized again); L point lights of make_synthetic_lights; PNG output",
                  bunny->triangle_count(), settings.size.width, settings.size.height, settings.frames);
    return {{"scene.bunny", text}};
}

}  // namespace phongcl::bench
