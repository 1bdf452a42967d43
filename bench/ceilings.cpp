// Benchmarks, machine ceilings: timing the FMA and copy kernels of kernels/bench_ceilings.cl.
#include "bench/ceilings.h"

#include <stdexcept>

namespace phongcl::bench {

namespace {

constexpr const char* kKernelFile = "bench_ceilings.cl";
constexpr std::size_t kFloat16Bytes = 16 * sizeof(float);

// Values that keep every chain near 1 (a ← 0.999·a + 0.001 converges to 1), far from
// overflow and from denormals, which would slow the FMAs down.
constexpr float kMultiplier = 0.999f;
constexpr float kAddend = 0.001f;

cl::Kernel fma_kernel(ClRuntime& runtime, const cl::Buffer& out, int iterations, float multiplier, float addend) {
    cl::Kernel kernel(runtime.program(kKernelFile, ""), "fma_peak");
    kernel.setArg(0, out);
    kernel.setArg(1, cl_int(iterations));
    kernel.setArg(2, cl_float(multiplier));
    kernel.setArg(3, cl_float(addend));
    return kernel;
}

cl::Kernel copy_kernel(ClRuntime& runtime, const cl::Buffer& destination, const cl::Buffer& source) {
    cl::Kernel kernel(runtime.program(kKernelFile, ""), "copy_bandwidth");
    kernel.setArg(0, destination);
    kernel.setArg(1, source);
    return kernel;
}

// One warm-up, then `repetitions` timed runs of the same launch.
Summary time_kernel(ClRuntime& runtime, cl::Kernel& kernel, std::size_t global_size, int repetitions) {
    if (repetitions < 1) throw std::invalid_argument("ceilings: repetitions must be at least 1");
    cl::CommandQueue& queue = runtime.queue();
    std::vector<double> seconds;
    for (int run = 0; run <= repetitions; ++run) {
        cl::Event event;
        queue.enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(global_size), cl::NullRange, nullptr, &event);
        event.wait();
        if (run > 0) seconds.push_back(kernel_seconds(event));
    }
    return summarize(seconds);
}

}  // namespace

double kernel_seconds(const cl::Event& event) {
    const cl_ulong start = event.getProfilingInfo<CL_PROFILING_COMMAND_START>();
    const cl_ulong end = event.getProfilingInfo<CL_PROFILING_COMMAND_END>();
    return double(end - start) * 1e-9;
}

Ceiling measure_fma_peak(ClRuntime& runtime, const CeilingOptions& options) {
    // A whole number of work-items per compute unit, so no core idles at the end.
    const std::size_t work_items =
        std::size_t(runtime.description().compute_units) * std::size_t(options.fma_work_items_per_compute_unit);
    cl::Buffer out(runtime.context(), CL_MEM_WRITE_ONLY, work_items * kFloat16Bytes);
    cl::Kernel kernel = fma_kernel(runtime, out, options.fma_iterations, kMultiplier, kAddend);
    Ceiling c;
    c.seconds = time_kernel(runtime, kernel, work_items, options.repetitions);
    c.work_per_run = double(work_items) * double(options.fma_iterations) * kFlopsPerFmaIteration;
    c.rate = c.work_per_run / c.seconds.median * 1e-9;
    return c;
}

Ceiling measure_copy_bandwidth(ClRuntime& runtime, const CeilingOptions& options) {
    const std::size_t blocks = options.copy_bytes / kFloat16Bytes;
    if (blocks == 0) throw std::invalid_argument("ceilings: copy_bytes must hold at least one float16");
    const std::size_t bytes = blocks * kFloat16Bytes;
    cl::Buffer source(runtime.context(), CL_MEM_READ_ONLY, bytes);
    cl::Buffer destination(runtime.context(), CL_MEM_WRITE_ONLY, bytes);
    // Touch every page of both buffers before timing, so no run pays for page faults.
    runtime.queue().enqueueFillBuffer(source, cl_float(1.0f), 0, bytes);
    runtime.queue().enqueueFillBuffer(destination, cl_float(0.0f), 0, bytes);
    runtime.queue().finish();
    cl::Kernel kernel = copy_kernel(runtime, destination, source);
    Ceiling c;
    c.seconds = time_kernel(runtime, kernel, blocks, options.repetitions);
    c.work_per_run = 2.0 * double(bytes);
    c.rate = c.work_per_run / c.seconds.median * 1e-9;
    return c;
}

Ceilings measure_ceilings(ClRuntime& runtime, const CeilingOptions& options) {
    Ceilings c;
    c.fma = measure_fma_peak(runtime, options);
    c.copy = measure_copy_bandwidth(runtime, options);
    return c;
}

std::vector<float> run_fma_kernel(ClRuntime& runtime, std::size_t work_items, int iterations, float multiplier,
                                  float addend) {
    std::vector<float> result(work_items * 16);
    cl::Buffer out(runtime.context(), CL_MEM_WRITE_ONLY, result.size() * sizeof(float));
    cl::Kernel kernel = fma_kernel(runtime, out, iterations, multiplier, addend);
    runtime.queue().enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(work_items), cl::NullRange);
    runtime.queue().enqueueReadBuffer(out, CL_TRUE, 0, result.size() * sizeof(float), result.data());
    return result;
}

std::vector<float> run_copy_kernel(ClRuntime& runtime, const std::vector<float>& source) {
    if (source.empty() || source.size() % 16 != 0)
        throw std::invalid_argument("run_copy_kernel: the source must be a whole number of 16-float blocks");
    const std::size_t bytes = source.size() * sizeof(float);
    cl::Buffer in(runtime.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, bytes,
                  const_cast<float*>(source.data()));
    cl::Buffer out(runtime.context(), CL_MEM_WRITE_ONLY, bytes);
    cl::Kernel kernel = copy_kernel(runtime, out, in);
    runtime.queue().enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(source.size() / 16), cl::NullRange);
    std::vector<float> result(source.size());
    runtime.queue().enqueueReadBuffer(out, CL_TRUE, 0, bytes, result.data());
    return result;
}

}  // namespace phongcl::bench
