// The phongcl command-line program: parses the subcommand and hands over to the library.
#include "cl/runtime.h"

#include <cstdio>
#include <exception>

int main() {
    try {
        auto devices = phongcl::list_devices();
        for (auto& d : devices) std::printf("%d:%d %s\n", d.platform_index, d.device_index, d.device_name.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "phongcl: %s\n", e.what());
        return 1;
    }
}
