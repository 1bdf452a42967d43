// A scene text the band tests and the MPI tests both render.
#pragma once

#include <string>

namespace phongcl::test {

// 32 gray point lights over a floor, undimmed by distance: every light adds more than half a
// unit of 8 bits at every pixel, so at E = 1/510 the look ahead sends the frame to the dense
// kernel (tests/test_band_split.cpp checks that it does; tests/test_mpi.cpp runs it as a job).
inline std::string undimmed_lights_scene() {
    std::string lights;
    for (int k = 0; k < 32; ++k)
        lights += std::string(k ? "," : "") + "{\"position\": [" + std::to_string(k % 8 - 3.5) + ", 1.5, " +
                  std::to_string(k / 8 - 1.5) + ", 1], \"diffuse\": [0.3, 0.3, 0.3], \"specular\": [0.3, 0.3, 0.3]}";
    return R"({"image": {"width": 200, "height": 300},
               "camera": {"eye": [0, 6.5, 8], "target": [0, 0, 0.4], "up": [0, 1, 0], "fovy": 40, "near": 1, "far": 40},
               "materials": {"floor": {"diffuse": [0.45, 0.45, 0.45]}},
               "objects": [{"mesh": "plane", "material": "floor", "transform": {"scale": [5, 1, 5]}}],
               "lights": [)" + lights + "]}";
}

}  // namespace phongcl::test
