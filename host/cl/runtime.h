// OpenCL runtime: picks the device, owns the context and queue, builds and caches programs.
#pragma once

#include <CL/opencl.hpp>

#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace phongcl {

struct DeviceDescription {
    int platform_index = 0;
    int device_index = 0;
    std::string platform_name;
    std::string device_name;
    std::string version;
    cl_device_type type = 0;
    unsigned compute_units = 0;
};

// Every OpenCL device the ICD loader can see. Throws DeviceError, naming the Debian package to
// install, when there is no platform at all.
std::vector<DeviceDescription> list_devices();

// The device a spec names: "" picks the first CPU device of a platform called Portable
// Computing Language (PoCL), else the first CPU device, else the first device; "P:D" picks
// platform P's device D; anything else picks the first device whose name contains it.
// Throws UsageError when the spec names no device: the user asked for one that is not there.
DeviceDescription choose_device(const std::vector<DeviceDescription>& devices, const std::string& spec);

// One per program, made by its main() (or a test's fixture) and passed to whatever runs
// kernels, so programs built by one render are reused by the next. There is deliberately no
// global instance: which device a program uses is decided in one visible place.
class ClRuntime {
public:
    explicit ClRuntime(const std::string& device_spec = "");

    const DeviceDescription& description() const { return description_; }
    cl::Context& context() { return context_; }
    cl::Device& device() { return device_; }
    // Profiling is on, so benchmarks can read kernel times from events.
    cl::CommandQueue& queue() { return queue_; }

    // The program built from kernels/<file> with these options, built once per process per
    // (file, options) pair. Throws DeviceError carrying the build log on a build failure.
    cl::Program& program(const std::string& file, const std::string& options);

    // How many programs this runtime has built (not served from its cache): tests use it to
    // check that specialization reuses programs.
    int programs_built() const { return programs_built_; }

private:
    DeviceDescription description_;
    cl::Device device_;
    cl::Context context_;
    cl::CommandQueue queue_;
    std::mutex programs_mutex_;
    std::map<std::pair<std::string, std::string>, cl::Program> programs_;
    int programs_built_ = 0;
};

}  // namespace phongcl
