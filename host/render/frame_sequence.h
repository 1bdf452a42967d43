// The pipeline end to end, for many frames: a sequence rendered in one process.
//
// Set up once: the OpenCL shader (its programs are built at the first frame and kept), every
// object's mesh (OBJ files read, vertex normals computed), the material table, the frame
// pipeline's G-buffer, rasterizer scratch and image planes. Per frame, only what the frame
// changes: the camera (scene/animation.h) moves the meshes into eye space and rasterizes them
// again; a frame whose camera is the previous frame's keeps the G-buffer and only shades it
// again (light keys alone move nothing the rasterizer sees). A sphere whose silhouette needs
// another tessellation from the new camera is cut again.
//
// The eye-space transform (view_from_world · world_from_object, once per vertex) stays a
// per-frame step of the raster stage, exactly as a single render does it: carrying the meshes
// into world space once and then by the view would round every vertex twice, and a sequence's
// frame would no longer equal the single render of its camera bit for bit.
#pragma once

#include "cl/runtime.h"
#include "image/background_image_writer.h"
#include "image/frame_pattern.h"
#include "render/frame_pipeline.h"
#include "render/renderer.h"
#include "scene/scene.h"

#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace phongcl {

struct SequenceSettings {
    int frames = 1;
    std::optional<double> orbit_degrees;  // --orbit: the turn about the target over the sequence
    // The frames this process renders and writes, first_frame, first_frame + frame_step, ...:
    // a sequence's frames dealt to the ranks of a job (the others render the rest).
    int first_frame = 0;
    int frame_step = 1;
    // Picks the rows of each rasterized frame to render (a frame split across ranks); empty:
    // every row. A frame that keeps the last G-buffer keeps its rows too.
    BandChooser band_of;
};

// The time one frame spent in each stage on the rendering thread.
struct FrameStageTimes {
    double raster_seconds = 0.0;  // eye space + rasterization (+ Gouraud's and flat's color fill)
    double shade_seconds = 0.0;   // the shader's call
    bool rasterized = false;      // false: the previous frame's G-buffer was shaded again
    RowRange rows;                // the rows the image holds (SequenceSettings::band_of)
};

class FrameSequence {
public:
    // Throws InputError for a bad mesh, UsageError for settings out of range.
    FrameSequence(ClRuntime& runtime, const Scene& scene, const RenderOptions& options, const ShadeRequest& request,
                  const SequenceSettings& settings);
    ~FrameSequence();

    int frames() const { return settings_.frames; }
    const SequenceSettings& settings() const { return settings_; }

    // Renders frame `frame` (0 to frames() − 1) into `image`: the image render_scene gives for
    // scene_at_frame(scene, frame, frames, orbit), bit for bit. Throws InputError naming the
    // frame when its camera or a light's direction between keys is degenerate.
    FrameStageTimes render(int frame, ShadedImage& image);

    // The planes the last rendered frame's G-buffer holds: every plane under
    // options.complete_gbuffer, else those its shader reads.
    GBufferPlanes gbuffer_planes() { return pipeline_.gbuffer().planes; }

private:
    Scene scene_;
    RenderOptions options_;
    ShadeRequest request_;
    SequenceSettings settings_;
    std::unique_ptr<Shader> shader_;
    std::vector<Mesh> meshes_;
    std::vector<int> sphere_segments_;  // per object; 0 for anything but a view-cut sphere
    MaterialTable table_;
    FramePipeline pipeline_;
    ViewGeometry view_;
    std::optional<Camera> rasterized_camera_;  // the camera of the G-buffer the pipeline holds
    RowRange rasterized_rows_;                 // and its rows
};

struct SequenceProgress {
    int frame = 0;                  // the latest frame whose file is written (in the order handed over)
    int frames = 0;
    double elapsed_seconds = 0.0;   // since the first frame began
};

struct SequenceSummary {
    int frames_rendered = 0;
    int frames_written = 0;
    int frames_rasterized = 0;
    double raster_seconds = 0.0;    // totals over the frames rendered
    double shade_seconds = 0.0;
    double encode_seconds = 0.0;    // on the writer threads (summed), overlapped with rendering
    double wall_seconds = 0.0;      // the first frame's start to the last file's rename
    int interrupted_by = 0;         // the signal that stopped the sequence early, or 0
};

// Renders every frame of `sequence` (those its settings deal to this process) and writes frame
// k to pattern.name(k) (format by its extension, hdr as write_image, PNG at
// PngCompression::fastest), encoding on `writer_threads` background threads while the next
// frame renders. One by default: on the 2-core machine a second writer gained nothing
// (bench/NOTES.md, "Frames"), as the cores were never idle. `on_frame` hears of frames as their
// files are written, so never of one whose write failed. After each frame `interrupt_signal` is
// asked whether to stop: non-zero stops after that frame, once its file and every earlier one is
// whole.
SequenceSummary render_sequence(FrameSequence& sequence, const FramePattern& pattern, bool hdr,
                                const std::function<void(const SequenceProgress&)>& on_frame,
                                const std::function<int()>& interrupt_signal,
                                int writer_threads = 1);

}  // namespace phongcl
