// Benchmarks, machine description: what a results file must say about where it was measured.
#pragma once

#include "bench/ceilings.h"
#include "cl/runtime.h"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace phongcl::bench {

struct MachineDescription {
    std::string cpu_model;           // /proc/cpuinfo's "model name"
    int cpu_cores = 0;               // logical processors the OS offers
    std::string opencl_platform_version;  // e.g. "OpenCL 3.0 PoCL 3.1+debian ..."
    std::string opencl_device;
    std::string opencl_device_version;
    std::string opencl_driver_version;
    unsigned compute_units = 0;
    double fma_peak_gflops = 0;      // measured in this run
    double bandwidth_gbs = 0;        // measured in this run, read + write bytes
};

// The first "model name" line of a cpuinfo file; "unknown" when it has none or cannot be read.
std::string read_cpu_model(const std::filesystem::path& cpuinfo = "/proc/cpuinfo");
// The "processor" lines of a cpuinfo file; the hardware concurrency when it cannot be read.
int count_cpu_cores(const std::filesystem::path& cpuinfo = "/proc/cpuinfo");

MachineDescription describe_machine(ClRuntime& runtime, const Ceilings& ceilings);

// Key/value pairs in a fixed order, for the header of a results file. The keys are what
// bench/plot.py reads: cpu_model, cpu_cores, opencl_platform_version, opencl_device,
// opencl_device_version, opencl_driver_version, compute_units, fma_peak_gflops, bandwidth_gbs.
std::vector<std::pair<std::string, std::string>> header_entries(const MachineDescription& machine);

}  // namespace phongcl::bench
