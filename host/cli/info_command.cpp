// phongcl info: the OpenCL devices this machine offers.
#include "cli/commands.h"

#include "cl/runtime.h"

#include <cstdio>
#include <vector>

namespace phongcl {

int run_info(const CliOptions& options) {
    const std::vector<DeviceDescription> devices = list_devices();
    const DeviceDescription chosen = choose_device(devices, options.device);
    for (const DeviceDescription& d : devices) {
        const bool used = d.platform_index == chosen.platform_index && d.device_index == chosen.device_index;
        std::printf("%c %d:%d  %s  |  %s  |  %s  |  %u compute units\n", used ? '*' : ' ', d.platform_index,
                    d.device_index, d.platform_name.c_str(), d.device_name.c_str(), d.version.c_str(),
                    d.compute_units);
    }
    return 0;
}

}  // namespace phongcl
