// Benchmarks, one measurement: a method timed on one input, as one row of the results file.
//
// The column names are the contract with bench/plot.py: change them in both places.
#pragma once

#include "bench/accuracy.h"
#include "bench/statistics.h"

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace phongcl::bench {

struct Measurement {
    std::string scene;        // "synthetic" (fully covered G-buffer) or a scene's name, e.g. "bunny"
    std::string method;       // the Shader's name(): "reference", "cpp_loop", a kernel variant
    std::string light_kind;   // point, directional, spot
    int lights = 0;
    int width = 0;
    int height = 0;
    int threads = 0;          // worker threads (PoCL's or std::thread's) the method ran on
    Summary shade_seconds;    // kernel time from profiling events; a host method's shade() call
    std::optional<Summary> frame_seconds;     // rasterize + shade + read back, where measured
    std::optional<AccuracyMetrics> accuracy;  // against the double reference on the same input
    // The FMA rate (GFLOP/s) a short run of the ceiling kernel reached just before this point:
    // on a shared machine the share of the cores this process gets changes from minute to
    // minute, and this says what the machine could do while the point was measured.
    double fma_peak_gflops_now = std::numeric_limits<double>::quiet_NaN();
    // The Phong exponent q of the frame's one material (32 but in the shininess part), as the
    // run was asked for it; the kernels get it as a float. NaN: not stated.
    double shininess = std::numeric_limits<double>::quiet_NaN();
    std::string part;         // which part of the run measured it: threads, sweep, shininess, resolution
    // How to read the row: how a time was estimated, what the accuracy was measured on, or,
    // for a point not measured, why (then shade_seconds is empty and so is every number).
    std::string note;

    bool measured() const { return shade_seconds.count > 0; }
    // pixels × L over the median shading time: the rate the charts plot.
    double pixel_lights_per_second() const;
};

// The columns, in order: scene, method, light_kind, lights, width, height, threads,
// repetitions, shade_s_median, shade_s_min, shade_s_max, shade_s_q1, shade_s_q3,
// frame_s_median, frame_s_min, frame_s_max, pixel_lights_per_s, max_abs_error, rmse,
// psnr_db, differing_8bit_share, accuracy_pixels, fma_peak_gflops_now, shininess, part, note. A value not
// measured is an empty field; a point not measured at all has every measured number empty (its
// inputs, shininess among them, are still there) and a note saying why.
const std::vector<std::string>& measurement_columns();

std::vector<std::string> measurement_row(const Measurement& m);

}  // namespace phongcl::bench
