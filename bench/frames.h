// Benchmarks, the frame part: a sequence rendered in one process against a process per frame.
//
// The bunny of the other parts (bench_scenes.h) at the part's frame size, under L point lights
// (make_synthetic_lights), the camera orbiting it 360° over the sequence, so every frame is
// rasterized again. At each L:
//  - the sequence without files: FrameSequence::render for every frame, `repetitions` passes
//    after a warm-up (which builds the kernel): medians per frame of the raster stage (eye space
//    + rasterization), the shade stage (the shader's call) and their sum, and frames/s from it;
//  - the PNG sequence: render_sequence writing every frame as PNG into a scratch folder, the
//    encode on one writer thread as `phongcl render --frames` does (and, alternating, on one
//    per core): wall time per frame, and the writer thread's encode time per frame; then one
//    frame's PNG written alone at either zlib level, `repetitions` times each;
//  - a process per frame: `phongcl render` of the same scene (its frame 0) to one PNG,
//    spawned `process_runs` times after one warm-up, median wall time.
#pragma once

#include "bench/bench_options.h"
#include "cl/runtime.h"

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace phongcl::bench {

struct FramesSettings {
    FrameSize size{1920, 1080};
    std::vector<int> lights{1, 2, 4, 8, 16, 32, 64};
    int frames = 24;             // of each sequence: a 15° step of the orbit
    int repetitions = 3;         // passes over the sequence without files
    int png_repetitions = 2;     // PNG sequences
    int process_runs = 3;        // spawned renders, after one warm-up
    std::filesystem::path cli;   // the phongcl program
    std::filesystem::path scratch;  // where the scene files and frames go (emptied at the end)
};

struct FramesRow {
    int lights = 0;
    int width = 0, height = 0;
    int frames = 0;
    double raster_ms = 0, shade_ms = 0, raster_shade_ms = 0;  // medians per frame
    double raster_shade_fps = 0;                              // 1000 / raster_shade_ms
    double encode_ms = 0;             // the writer thread's time per PNG (median over the sequences)
    // One frame's PNG written alone on this thread, nothing rendering beside it, at each zlib
    // setting (PngCompression): what the encode costs, and what the sequence's setting saves.
    double png_smallest_ms = 0, png_fastest_ms = 0;
    double png_sequence_ms = 0;       // wall time per frame of the PNG sequence (one writer thread)
    int writer_threads = 0;           // one per core, for the comparison below
    double png_core_writers_ms = 0;   // the same on `writer_threads` writers, alternating with it
    double png_sequence_fps = 0;
    double png_over_raster_shade = 0; // png_sequence_ms / raster_shade_ms
    double process_ms = 0;            // one `phongcl render` process, start to exit, per frame
    double process_over_png_sequence = 0;
    // The G-buffer planes the sequence rasterized (GBufferPlanes), and the same frames with
    // every plane, pass for pass alternating with the above: what leaving planes out saves.
    std::string planes;
    double raster_every_plane_ms = 0, shade_every_plane_ms = 0;
    double raster_over_every_plane = 0, shade_over_every_plane = 0;  // medians of the paired ratios
};

const std::vector<std::string>& frames_columns();
std::vector<std::string> frames_row(const FramesRow& row);

// Runs the part, handing each row to `sink`; the header entries describe the scene.
std::vector<std::pair<std::string, std::string>> run_frames(ClRuntime& runtime, const FramesSettings& settings,
                                                            const std::filesystem::path& bunny_mesh,
                                                            const std::function<void(const FramesRow&)>& sink);

}  // namespace phongcl::bench
