// The pipeline end to end, for many frames: what is set up once, and what each frame redoes.
#include "render/frame_sequence.h"

#include "errors.h"
#include "geometry/primitives.h"
#include "geometry/scene_meshes.h"
#include "geometry/view_geometry.h"
#include "kernels/phongcl_shared.h"
#include "scene/animation.h"
#include "scene/camera_matrices.h"
#include "scene/json_fields.h"

#include <glm/geometric.hpp>

#include <chrono>
#include <cmath>
#include <string>

namespace phongcl {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string frame_label(int frame, int frames) {
    return "frame " + std::to_string(frame) + " (time " + format_number(frame_time(frame, frames)) + ")";
}

bool same_camera(const Camera& a, const Camera& b) {
    return a.eye == b.eye && a.target == b.target && a.up == b.up && a.fovy == b.fovy;
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The scene reader checks every key; between two keys the interpolated camera can still
// degenerate (eye and target crossing, up turning through the view direction or zero).
void check_frame_camera(const Scene& scene, const Camera& camera, int frame, int frames) {
    auto fail = [&](const std::string& reason) {
        throw InputError(scene.source.string(), "animation.camera", frame_label(frame, frames) + ": " + reason);
    };
    if (!finite(camera.eye) || !finite(camera.target) || !finite(camera.up)) fail("the camera is not finite");
    const glm::dvec3 view = glm::dvec3(camera.target) - glm::dvec3(camera.eye);
    const glm::dvec3 up(camera.up);
    if (glm::length(view) == 0.0) fail("eye and target meet between the keys");
    if (glm::length(up) == 0.0) fail("up passes through zero between the keys");
    // The scene reader's bound for a well-defined look-at.
    if (!(glm::length(glm::cross(glm::normalize(view), glm::normalize(up))) > 1e-4))
        fail("up turns parallel to the view direction between the keys");
}

// The scene reader checks each light key against the camera at the key's time; between keys,
// or with the camera moved by its own keys or --orbit, a positional light can still pass beyond
// shading's reach of the eye. Named here, by frame and keys, before make_shading_inputs would
// blame the scene's static light.
void check_frame_lights(const Scene& animated, const Scene& still, int frame, int frames, bool orbit) {
    const glm::dmat4 view = view_from_world_double(still.camera);
    const double time = frame_time(frame, frames);
    for (std::size_t t = 0; t < animated.animation.lights.size(); ++t) {
        const LightTrack& track = animated.animation.lights[t];
        const glm::vec4& p = still.lights[track.light].position;
        const std::string where = "animation.lights[" + std::to_string(t) + "]";
        const std::string keys = keys_at(track.keys, time);
        if (p.w == 0.0f && glm::length(glm::vec3(p)) == 0.0f)
            throw InputError(animated.source.string(), where,
                             frame_label(frame, frames) + ": the direction passes through zero between " + keys);
        if (p.w != 1.0f) continue;
        const glm::dvec3 eye_space(view * glm::dvec4(p));
        const glm::dvec3 a = glm::abs(eye_space);
        if (!(a.x <= PHONGCL_POSITION_MAX && a.y <= PHONGCL_POSITION_MAX && a.z <= PHONGCL_POSITION_MAX)) {
            std::string camera;
            if (!animated.animation.camera.empty()) camera = "the camera as its keys (animation.camera) place it";
            if (orbit) camera += std::string(camera.empty() ? "the camera" : ",") + " turned by --orbit";
            throw InputError(animated.source.string(), where,
                             frame_label(frame, frames) + ": the light at " + keys + " lies " +
                                 format_magnitude(glm::length(eye_space)) + " from the eye" +
                                 (camera.empty() ? "" : " (" + camera + ")") +
                                 ", beyond the 2^60 a positional light must lie within");
        }
    }
}

}  // namespace

FrameSequence::FrameSequence(ClRuntime& runtime, const Scene& scene, const RenderOptions& options,
                             const ShadeRequest& request, const SequenceSettings& settings)
    : scene_(scene), options_(options), request_(request), settings_(settings), shader_(make_shader(runtime, options)) {
    pipeline_.set_complete_gbuffer(options_.complete_gbuffer);
    if (settings_.frames < 1) throw UsageError("--frames wants at least 1 frame");
    if (settings_.first_frame < 0 || settings_.frame_step < 1)
        throw InternalError("FrameSequence: frames from " + std::to_string(settings_.first_frame) + " in steps of " +
                            std::to_string(settings_.frame_step));
    meshes_ = build_scene_meshes(scene_);
    table_ = build_material_table(scene_, meshes_);
    sphere_segments_.assign(scene_.objects.size(), 0);
    for (std::size_t i = 0; i < scene_.objects.size(); ++i)
        if (scene_.objects[i].mesh == "sphere" && !scene_.objects[i].tessellation)
            sphere_segments_[i] = sphere_segments_of(scene_, i);
}

FrameSequence::~FrameSequence() = default;

FrameStageTimes FrameSequence::render(int frame, ShadedImage& image) {
    if (frame < 0 || frame >= settings_.frames)
        throw InternalError("FrameSequence::render: frame " + std::to_string(frame) + " of " +
                            std::to_string(settings_.frames));
    const Scene still = scene_at_frame(scene_, frame, settings_.frames, settings_.orbit_degrees);
    check_frame_camera(scene_, still.camera, frame, settings_.frames);
    check_frame_lights(scene_, still, frame, settings_.frames, settings_.orbit_degrees.has_value());

    FrameStageTimes times;
    const LightingRate rate = lighting_rate_of(options_.method);
    // In double, as render_scene composes it, so a frame is the single render's bit for bit.
    const ShadingInputs inputs = make_shading_inputs(still, view_from_world_double(still.camera), table_);
    // The last frame's G-buffer serves while the camera stays, if it holds what this frame's
    // lights read (an animated light that turns positional needs positions).
    const bool keep_gbuffer = rate == LightingRate::per_pixel && rasterized_camera_ &&
                              same_camera(*rasterized_camera_, still.camera) &&
                              pipeline_.gbuffer().planes.holds(shader_->gbuffer_planes(inputs));
    const auto start = Clock::now();
    try {
        if (!keep_gbuffer) {
            // A sphere cut for the last camera may be too coarse (or finer than needed) for this one.
            for (std::size_t i = 0; i < still.objects.size(); ++i) {
                if (sphere_segments_[i] == 0) continue;
                const int segments = sphere_segments_of(still, i);
                if (segments != sphere_segments_[i]) {
                    meshes_[i] = make_sphere(segments);
                    sphere_segments_[i] = segments;
                }
            }
            view_ = transform_to_view(still, meshes_, table_.object_materials, table_.object_back_materials);
        }
        if (keep_gbuffer) {
            // The shader may keep what it derived from the G-buffer alone (culling's tile bounds).
            ShadeRequest again = request_;
            again.same_gbuffer = true;
            pipeline_.shade_gbuffer(pipeline_.gbuffer(), *shader_, inputs, again, image);
        } else {
            RasterOptions raster;
            raster.threads = options_.raster_threads;
            raster.rows = settings_.band_of ? settings_.band_of(view_) : RowRange{};
            pipeline_.render(view_, rate, *shader_, inputs, request_, image, raster);
            rasterized_camera_ = still.camera;
            rasterized_rows_ = raster.rows;
            times.rasterized = true;
        }
        times.rows = rasterized_rows_;
    } catch (const DeviceError& e) {
        throw DeviceError(frame_label(frame, settings_.frames) + ": " + e.what());
    }
    times.shade_seconds = pipeline_.last_shade_seconds();
    times.raster_seconds = std::max(0.0, seconds_since(start) - times.shade_seconds);
    return times;
}

SequenceSummary render_sequence(FrameSequence& sequence, const FramePattern& pattern, bool hdr,
                                const std::function<void(const SequenceProgress&)>& on_frame,
                                const std::function<int()>& interrupt_signal, int writer_threads) {
    SequenceSummary summary;
    const auto start = Clock::now();
    // A sequence is bound by its encode (bench/NOTES.md, "Frames"): zlib's fastest level.
    BackgroundImageWriter writer(hdr, writer_threads, PngCompression::fastest);
    ShadedImage image;
    const SequenceSettings& settings = sequence.settings();
    // Progress counts frames on disk, not frames handed over: a frame whose write fails then
    // never shows as done, and its error is the first thing said of it.
    int reported = 0;
    auto report_written = [&] {
        const int written = writer.images_written();
        if (!on_frame || written <= reported) return;
        reported = written;
        on_frame(SequenceProgress{settings.first_frame + (written - 1) * settings.frame_step, sequence.frames(),
                                  seconds_since(start)});
    };
    for (int k = settings.first_frame; k < sequence.frames(); k += settings.frame_step) {
        const FrameStageTimes times = sequence.render(k, image);
        summary.raster_seconds += times.raster_seconds;
        summary.shade_seconds += times.shade_seconds;
        summary.frames_rasterized += times.rasterized;
        ++summary.frames_rendered;
        writer.submit(pattern.name(k), image);
        if (const int signal = interrupt_signal ? interrupt_signal() : 0) {
            summary.interrupted_by = signal;
            break;
        }
        report_written();
    }
    writer.finish();
    report_written();
    summary.frames_written = writer.images_written();
    summary.encode_seconds = writer.write_seconds();
    summary.wall_seconds = seconds_since(start);
    return summary;
}

}  // namespace phongcl
