// OpenCL runtime: device choice, context, queue, and the per-process program cache.
#include "cl/runtime.h"

#include "cl/kernel_sources.h"
#include "errors.h"

#include <cstdlib>

namespace phongcl {

namespace {

const char* kNoPlatformHelp =
    "no OpenCL platform found: install PoCL's CPU device with `apt-get install pocl-opencl-icd` "
    "(scripts/install-deps.sh installs everything phongcl needs)";

std::vector<cl::Platform> platforms_or_throw() {
    std::vector<cl::Platform> platforms;
    try {
        cl::Platform::get(&platforms);
    } catch (const cl::Error&) {
        // The ICD loader reports CL_PLATFORM_NOT_FOUND_KHR as an error when no ICD is installed.
        platforms.clear();
    }
    if (platforms.empty()) throw DeviceError(kNoPlatformHelp);
    return platforms;
}

cl::Device device_at(int platform_index, int device_index) {
    std::vector<cl::Device> devices;
    platforms_or_throw().at(std::size_t(platform_index)).getDevices(CL_DEVICE_TYPE_ALL, &devices);
    return devices.at(std::size_t(device_index));
}

}  // namespace

std::vector<DeviceDescription> list_devices() {
    std::vector<DeviceDescription> out;
    const std::vector<cl::Platform> platforms = platforms_or_throw();
    for (std::size_t p = 0; p < platforms.size(); ++p) {
        std::vector<cl::Device> devices;
        try {
            platforms[p].getDevices(CL_DEVICE_TYPE_ALL, &devices);
        } catch (const cl::Error&) {
            continue;  // a platform with no devices reports CL_DEVICE_NOT_FOUND
        }
        for (std::size_t d = 0; d < devices.size(); ++d) {
            DeviceDescription desc;
            desc.platform_index = int(p);
            desc.device_index = int(d);
            desc.platform_name = platforms[p].getInfo<CL_PLATFORM_NAME>();
            desc.device_name = devices[d].getInfo<CL_DEVICE_NAME>();
            desc.version = devices[d].getInfo<CL_DEVICE_VERSION>();
            desc.type = devices[d].getInfo<CL_DEVICE_TYPE>();
            desc.compute_units = devices[d].getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>();
            out.push_back(desc);
        }
    }
    if (out.empty()) throw DeviceError(kNoPlatformHelp);
    return out;
}

DeviceDescription choose_device(const std::vector<DeviceDescription>& devices, const std::string& spec) {
    if (spec.empty()) {
        for (const auto& d : devices)
            if ((d.type & CL_DEVICE_TYPE_CPU) && d.platform_name.find("Portable Computing Language") != std::string::npos)
                return d;
        for (const auto& d : devices)
            if (d.type & CL_DEVICE_TYPE_CPU) return d;
        return devices.front();
    }
    if (const auto colon = spec.find(':'); colon != std::string::npos) {
        char* end = nullptr;
        const long p = std::strtol(spec.c_str(), &end, 10);
        const bool p_ok = end == spec.c_str() + colon;
        const long d = std::strtol(spec.c_str() + colon + 1, &end, 10);
        if (p_ok && *end == '\0') {
            for (const auto& desc : devices)
                if (desc.platform_index == p && desc.device_index == d) return desc;
            throw UsageError("--device " + spec + ": no such platform:device (see `phongcl info`)");
        }
    }
    for (const auto& d : devices)
        if (d.device_name.find(spec) != std::string::npos) return d;
    throw UsageError("--device " + spec + ": no device's name contains it (see `phongcl info`)");
}

ClRuntime::ClRuntime(const std::string& device_spec)
    : description_(choose_device(list_devices(), device_spec)),
      device_(device_at(description_.platform_index, description_.device_index)),
      context_(device_),
      queue_(context_, device_, CL_QUEUE_PROFILING_ENABLE) {}

cl::Program& ClRuntime::program(const std::string& file, const std::string& options) {
    std::lock_guard<std::mutex> lock(programs_mutex_);
    const auto key = std::make_pair(file, options);
    if (auto it = programs_.find(key); it != programs_.end()) return it->second;

    cl::Program program(context_, program_source(file));
    try {
        program.build(std::vector<cl::Device>{device_}, options.c_str());
    } catch (const cl::BuildError& e) {
        std::string log;
        for (const auto& [dev, text] : e.getBuildLog()) log += text;
        throw DeviceError("building kernels/" + file + " with options '" + options + "' failed:\n" + log);
    } catch (const cl::Error& e) {
        std::string log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device_);
        throw DeviceError("building kernels/" + file + " with options '" + options + "' failed (" +
                          e.what() + "):\n" + log);
    }
    ++programs_built_;
    return programs_.emplace(key, std::move(program)).first->second;
}

}  // namespace phongcl
