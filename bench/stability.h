// Benchmarks, the stability part: every method on every hard input, against the double reference.
//
// For each case of bench/stability_cases.h and each method, the part measures the largest and
// RMS error of the clamped, depth-cued colour against the double reference (in [0,1] units;
// the table shows them in 8-bit steps), the largest relative error, and whether any output
// (colour or the sum before the clamp) was NaN or Inf or a colour left [0,1]. Beside it, the
// case's condition: how far the double reference itself moves, per pixel, when every input
// float (G-buffer positions and normals, light positions, directions, attenuation and spot
// parameters, shininess, the depth cue's planes) is moved by one unit in the last place in a
// random direction. A method fails where its error is far above what that explains.
#pragma once

#include "bench/stability_cases.h"
#include "cl/runtime.h"
#include "shading/shader.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace phongcl::bench {

enum class StabilityRate { per_pixel, per_vertex, per_face };

struct StabilityMethod {
    std::string name;
    std::string description;
    StabilityRate rate = StabilityRate::per_pixel;
    std::function<std::unique_ptr<Shader>(ClRuntime&)> make_shader;
    // Error the method is allowed by construction on top of what the condition explains
    // (light culling's budget); 0 for the others.
    double allowance = 0.0;
};

// The benchmark's per-pixel methods (every kernel variant, the unspecialized exact kernel,
// the C++ loop), the exact kernel keeping denormals and culling lights at E = 1/510, then
// Gouraud and flat, which run on the cases that render a scene.
const std::vector<StabilityMethod>& stability_methods();
const StabilityMethod& stability_method_named(const std::string& name);

// Half an 8-bit step: an error below it changes no pixel of a PNG by more than rounding.
inline constexpr double kHalfStep = 1.0 / 510.0;
// What float evaluation may add to a well-conditioned pixel (the tests' tolerance).
inline constexpr double kFloatTolerance = 0x1p-16;
// How many times its condition a pixel's error may be before the method is blamed: a float
// evaluation rounds each input a few times over.
inline constexpr double kConditionFactor = 8.0;

// The double reference of a case and its condition, computed once for every method.
struct StabilityReference {
    std::vector<glm::dvec3> color;      // per pixel of the reference G-buffer
    std::vector<std::uint8_t> covered;  // 1 where the reference G-buffer covers the pixel
    std::vector<double> condition;      // per pixel: the largest move of any channel
    int perturbations = 0;
};
StabilityReference stability_reference(const StabilityCase& c);

struct StabilityResult {
    std::string method;
    bool applies = true;          // Gouraud and flat apply only to cases that render a scene
    std::size_t pixels = 0;       // compared: covered in the reference and the method's frame
    double max_error = 0.0;       // largest |method - reference|, any channel, finite outputs
    double rms_error = 0.0;
    double max_relative_error = 0.0;  // |method - reference| / max(reference, 1/255)
    double condition = 0.0;       // the largest reference move of the compared pixels
    double unexplained = 0.0;     // largest error beyond kConditionFactor · condition + kFloatTolerance + allowance
    double ill_conditioned_share = 0.0;  // compared pixels whose condition exceeds kHalfStep
    std::size_t non_finite = 0;   // NaN or Inf values in any output plane
    std::size_t out_of_range = 0; // colour values outside [0, 1]
    double seconds = 0.0;         // wall time of the method's shade (for the record, no speed claim)

    // "fails: NaN", "fails: out of range", "fails" (error unexplained by the condition beyond
    // half an 8-bit step), "ill-conditioned" (over half a step, explained), "ok".
    std::string verdict() const;
};

// Runs one method on one case. Gouraud and flat on a case without a scene: applies = false.
StabilityResult run_stability_method(ClRuntime& runtime, const StabilityCase& c, const StabilityMethod& method,
                                     const StabilityReference& reference);

// L lights of 1/L (or any case): each pixel's diffuse sum over the lights, in the
// kernel's order, in float plainly, with Kahan's compensation and pairwise, against double.
struct SummationStudy {
    int lights = 0;
    double plain_float_error = 0.0;  // largest |float sum - double sum|, any pixel and channel
    double kahan_float_error = 0.0;
    double pairwise_float_error = 0.0;
    double largest_sum = 0.0;
};
SummationStudy study_summation(const StabilityCase& c);

// A scene case's eye-space vertex and light positions as float would compose the transforms
// (the float view_from_world times world_from_object, as the geometry stage did before it
// composed them in double), against the double composition: the largest difference of any
// coordinate, in scene units. 0 for a G-buffer case.
double float_eye_space_error(const StabilityCase& c);

// A family's name as a results-file key: lower-case letters and digits, every other run of
// characters one '_' ("R·V = 1 - 1e-7" → "r_v_1_1e_7"; bench/plot.py and
// bench/stability_table.py make the same).
std::string stability_key(const std::string& family);

const std::vector<std::string>& stability_columns();
std::vector<std::string> stability_row(const StabilityCase& c, const StabilityResult& r);

}  // namespace phongcl::bench
