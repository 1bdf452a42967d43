// Benchmarks, one measurement: its rate and its row in the results file.
#include "bench/measurement.h"

#include "bench/csv_writer.h"

namespace phongcl::bench {

double Measurement::pixel_lights_per_second() const {
    return double(width) * double(height) * double(lights) / shade_seconds.median;
}

const std::vector<std::string>& measurement_columns() {
    static const std::vector<std::string> columns = {
        "scene", "method", "light_kind", "lights", "width", "height", "threads", "repetitions",
        "shade_s_median", "shade_s_min", "shade_s_max", "shade_s_q1", "shade_s_q3",
        "frame_s_median", "frame_s_min", "frame_s_max", "pixel_lights_per_s",
        "max_abs_error", "rmse", "psnr_db", "differing_8bit_share", "accuracy_pixels", "fma_peak_gflops_now",
        "shininess", "part",
        "note",
    };
    return columns;
}

std::vector<std::string> measurement_row(const Measurement& m) {
    std::vector<std::string> row = {
        m.scene, m.method, m.light_kind, std::to_string(m.lights), std::to_string(m.width),
        std::to_string(m.height), std::to_string(m.threads),
    };
    if (!m.measured()) {
        row.resize(measurement_columns().size() - 3);
        row.push_back(format_number(m.shininess));
        row.push_back(m.part);
        row.push_back(m.note);
        return row;
    }
    row.push_back(std::to_string(m.shade_seconds.count));
    for (double seconds : {m.shade_seconds.median, m.shade_seconds.min, m.shade_seconds.max, m.shade_seconds.q1,
                           m.shade_seconds.q3})
        row.push_back(format_number(seconds));
    if (m.frame_seconds) {
        row.push_back(format_number(m.frame_seconds->median));
        row.push_back(format_number(m.frame_seconds->min));
        row.push_back(format_number(m.frame_seconds->max));
    } else {
        row.insert(row.end(), 3, "");
    }
    row.push_back(format_number(m.pixel_lights_per_second()));
    if (m.accuracy) {
        row.push_back(format_number(m.accuracy->max_abs_error));
        row.push_back(format_number(m.accuracy->rmse));
        row.push_back(format_number(m.accuracy->psnr_db));
        row.push_back(format_number(m.accuracy->differing_8bit_share));
        row.push_back(std::to_string(m.accuracy->covered_pixels));
    } else {
        row.insert(row.end(), 5, "");
    }
    row.push_back(format_number(m.fma_peak_gflops_now));
    row.push_back(format_number(m.shininess));
    row.push_back(m.part);
    row.push_back(m.note);
    return row;
}

}  // namespace phongcl::bench
