// Benchmarks, machine ceilings: the FMA rate and the memory bandwidth this device reaches.
//
// Measured with kernels of our own (kernels/bench_ceilings.cl) through the same runtime and
// queue the shading kernels use, in the same run, so every shading rate can be stated as a
// fraction of what the machine did at that moment. Times come from OpenCL profiling events.
#pragma once

#include "bench/statistics.h"
#include "cl/runtime.h"

#include <cstddef>
#include <vector>

namespace phongcl::bench {

struct CeilingOptions {
    int repetitions = 7;                      // timed runs, after one untimed warm-up
    int fma_iterations = 16384;               // loop trips per work-item
    int fma_work_items_per_compute_unit = 256;
    std::size_t copy_bytes = 256u << 20;      // per buffer: far beyond any cache of this machine
};

// A rate from the median of the timed runs: GFLOP/s for the FMA kernel (one FMA = 2 flops),
// GB/s (10⁹ bytes) for the copy, counting the bytes read plus the bytes written.
struct Ceiling {
    double rate = 0;
    double work_per_run = 0;  // flops, or bytes read + written
    Summary seconds;          // kernel time per run
};

struct Ceilings {
    Ceiling fma;   // GFLOP/s
    Ceiling copy;  // GB/s
};

Ceiling measure_fma_peak(ClRuntime& runtime, const CeilingOptions& options = {});
Ceiling measure_copy_bandwidth(ClRuntime& runtime, const CeilingOptions& options = {});
Ceilings measure_ceilings(ClRuntime& runtime, const CeilingOptions& options = {});

// Flops one fma_peak work-item performs in one loop trip: 16 chains × 16 lanes × 2.
inline constexpr double kFlopsPerFmaIteration = 16.0 * 16.0 * 2.0;

// Runs fma_peak once and returns its output, 16 floats per work-item: lane j of the sum
// over the 16 chains, chain k of work-item g starting at ((16·g + k) mod 1024)/1024 + j/16384
// and stepped `iterations` times by a ← fma(a, multiplier, addend). For checking the kernel.
std::vector<float> run_fma_kernel(ClRuntime& runtime, std::size_t work_items, int iterations,
                                  float multiplier, float addend);

// Runs copy_bandwidth once on `source` (a whole number of 16-float blocks) and returns the copy.
std::vector<float> run_copy_kernel(ClRuntime& runtime, const std::vector<float>& source);

// End minus start of a finished command, from its profiling event, in seconds.
double kernel_seconds(const cl::Event& event);

}  // namespace phongcl::bench
