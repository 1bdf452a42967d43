// Tests, benchmarks: made-up measurements for the tests of the results file and the charts.
#pragma once

#include "bench/measurement.h"

#include <string>

namespace phongcl::test {

// A point of `method`: where it was measured, and nothing measured yet (times, accuracy,
// part and note are the caller's to fill).
inline bench::Measurement made_up_point(const std::string& scene, const std::string& method,
                                        const std::string& light_kind, int lights, int width, int height,
                                        int threads) {
    bench::Measurement m;
    m.scene = scene;
    m.method = method;
    m.light_kind = light_kind;
    m.lights = lights;
    m.width = width;
    m.height = height;
    m.threads = threads;
    return m;
}

}  // namespace phongcl::test
