// Benchmarks, the methods: the registry the benchmark program and its test enumerate.
#include "bench/bench_methods.h"

#include "bench/cpp_loop_shader.h"
#include "shading/cl_shader.h"

#include <stdexcept>

namespace phongcl::bench {

namespace {

// These methods measure the kernels themselves: every light at every pixel. Light culling
// has its own part (bench/many_lights.h), which sets its options itself.
std::function<std::unique_ptr<Shader>(ClRuntime&, int)> opencl(ClShaderOptions options) {
    options.culling = LightCulling::off;
    return [options](ClRuntime& runtime, int) { return std::make_unique<ClShader>(runtime, options); };
}

std::vector<Method> make_methods() {
    std::vector<Method> methods;
    for (KernelVariant variant : all_kernel_variants()) {
        const std::string name = kernel_variant_name(variant);
        // The per-pixel baseline runs about 200 times slower than the float16 variants.
        const bool baseline = variant == KernelVariant::per_pixel;
        methods.push_back({"opencl-" + name, "OpenCL kernel variant '" + name + "', specialized for the scene",
                           MethodKind::per_pixel, opencl(options_for_variant(variant)), true,
                           baseline ? 1.2e7 : 2.5e9, baseline ? 0.25 : 1.0});
    }
    ClShaderOptions generic = options_for_variant(KernelVariant::exact);
    generic.specialize = false;
    methods.push_back({"opencl-exact-unspecialized",
                       "the exact kernel built once with every feature (what specialization buys)",
                       MethodKind::per_pixel, opencl(generic), true, 1.5e9});
    methods.push_back({"cpp-loop", "the plain multithreaded C++ loop (SoA, -O3 -march=native), the peer",
                       MethodKind::per_pixel,
                       [](ClRuntime&, int threads) { return std::make_unique<CppLoopShader>(threads); }, false,
                       1.2e9});
    methods.push_back({"gouraud", "per-vertex lighting by the exact kernel, colors interpolated by the rasterizer",
                       MethodKind::per_vertex, opencl(options_for_variant(KernelVariant::exact)), true, 5e10});
    methods.push_back({"flat", "per-face lighting by the exact kernel, faces filled by the rasterizer",
                       MethodKind::per_face, opencl(options_for_variant(KernelVariant::exact)), true, 5e10});
    methods.push_back({"reference", "the scalar double-precision reference, one thread (timed on a sample)",
                       MethodKind::reference, nullptr, false, 2e7});
    return methods;
}

}  // namespace

const std::vector<Method>& all_methods() {
    static const std::vector<Method> methods = make_methods();
    return methods;
}

const Method& method_named(const std::string& name) {
    std::string known;
    for (const Method& m : all_methods()) {
        if (m.name == name) return m;
        known += (known.empty() ? "" : ", ") + m.name;
    }
    throw std::invalid_argument("unknown method '" + name + "' (known: " + known + ")");
}

double shade_seconds(const Shader& shader, double wall_seconds) {
    if (const auto* cl_shader = dynamic_cast<const ClShader*>(&shader)) return cl_shader->last_kernel_seconds();
    return wall_seconds;
}

}  // namespace phongcl::bench
