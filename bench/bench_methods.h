// Benchmarks, the methods: every way phongcl (or a peer) can light a frame, as the benchmark names them.
//
// Every KernelVariant of the shading stage (all_kernel_variants()) is a method of its own
// ("opencl-" + its name), so a new variant is benchmarked, charted and checked by the --quick
// test without another change.
#pragma once

#include "cl/runtime.h"
#include "shading/kernel_plan.h"
#include "shading/shader.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace phongcl::bench {

enum class MethodKind {
    per_pixel,   // a Shader over the frame's G-buffer
    per_vertex,  // Gouraud: ClShader lights the mesh's vertices, the rasterizer interpolates colors
    per_face,    // flat: ClShader lights one point per triangle, the rasterizer fills it
    reference,   // the scalar double reference, timed on a sample of pixels and scaled
};

struct Method {
    std::string name;
    std::string description;  // one line, for --list-methods and the results file
    MethodKind kind = MethodKind::per_pixel;
    // Per-pixel methods: the shader, given the runtime and the threads a host loop may use.
    // Gouraud and flat: the ClShader that lights their points. Empty for the reference.
    std::function<std::unique_ptr<Shader>(ClRuntime&, int host_threads)> make_shader;
    // Whether its threads are PoCL's (the kernels) or std::threads of its own (the C++ loop).
    bool runs_on_opencl = true;
    // Pixel-lights per second it reached on the development machine (frame pixels for Gouraud
    // and flat). Only sizes the progress line's estimate of the time left; never a result.
    double planning_rate = 1e9;
    // The share of the point budget its points may take. Below 1 for the per-pixel baseline:
    // it is 200 times slower than the float16 kernels, linear from L = 1, and exists to show
    // why they exist, which a few points show as well as many.
    double budget_share = 1.0;
    bool needs_mesh() const { return kind == MethodKind::per_vertex || kind == MethodKind::per_face; }
};

// In the order the results list them: the kernel variants, the unspecialized exact kernel,
// the C++ loop, Gouraud, flat, the reference.
const std::vector<Method>& all_methods();

// The method of that name; throws std::invalid_argument listing the known names.
const Method& method_named(const std::string& name);

// The time of the last shade() of a shader all_methods() made: the kernel's profiling-event
// time for a ClShader, the call's wall time (passed in) for a host shader.
double shade_seconds(const Shader& shader, double wall_seconds);

}  // namespace phongcl::bench
