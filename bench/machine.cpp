// Benchmarks, machine description: CPU from /proc/cpuinfo, OpenCL versions from the device.
#include "bench/machine.h"

#include "bench/csv_writer.h"

#include <fstream>
#include <thread>

namespace phongcl::bench {

namespace {

// The text after the colon of a "key<tabs>: value" cpuinfo line, when its key is `key`.
bool cpuinfo_value(const std::string& line, const std::string& key, std::string& value) {
    if (line.compare(0, key.size(), key) != 0) return false;
    const std::size_t colon = line.find(':', key.size());
    if (colon == std::string::npos || line.find_first_not_of(" \t", key.size()) != colon) return false;
    const std::size_t start = line.find_first_not_of(" \t", colon + 1);
    value = start == std::string::npos ? "" : line.substr(start);
    return true;
}

}  // namespace

std::string read_cpu_model(const std::filesystem::path& cpuinfo) {
    std::ifstream in(cpuinfo);
    std::string line, value;
    while (std::getline(in, line))
        if (cpuinfo_value(line, "model name", value) && !value.empty()) return value;
    return "unknown";
}

int count_cpu_cores(const std::filesystem::path& cpuinfo) {
    std::ifstream in(cpuinfo);
    std::string line, value;
    int cores = 0;
    while (std::getline(in, line))
        if (cpuinfo_value(line, "processor", value)) ++cores;
    return cores > 0 ? cores : int(std::thread::hardware_concurrency());
}

MachineDescription describe_machine(ClRuntime& runtime, const Ceilings& ceilings) {
    MachineDescription m;
    m.cpu_model = read_cpu_model();
    m.cpu_cores = count_cpu_cores();
    cl::Device& device = runtime.device();
    m.opencl_platform_version = cl::Platform(device.getInfo<CL_DEVICE_PLATFORM>()).getInfo<CL_PLATFORM_VERSION>();
    m.opencl_device = runtime.description().device_name;
    m.opencl_device_version = device.getInfo<CL_DEVICE_VERSION>();
    m.opencl_driver_version = device.getInfo<CL_DRIVER_VERSION>();
    m.compute_units = runtime.description().compute_units;
    m.fma_peak_gflops = ceilings.fma.rate;
    m.bandwidth_gbs = ceilings.copy.rate;
    return m;
}

std::vector<std::pair<std::string, std::string>> header_entries(const MachineDescription& m) {
    return {
        {"cpu_model", m.cpu_model},
        {"cpu_cores", std::to_string(m.cpu_cores)},
        {"opencl_platform_version", m.opencl_platform_version},
        {"opencl_device", m.opencl_device},
        {"opencl_device_version", m.opencl_device_version},
        {"opencl_driver_version", m.opencl_driver_version},
        {"compute_units", std::to_string(m.compute_units)},
        {"fma_peak_gflops", format_number(m.fma_peak_gflops)},
        {"bandwidth_gbs", format_number(m.bandwidth_gbs)},
    };
}

}  // namespace phongcl::bench
