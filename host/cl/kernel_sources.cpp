// OpenCL runtime: kernel sources, embedded at build time or read from an override folder.
#include "cl/kernel_sources.h"

#include "errors.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace phongcl {

std::string kernel_source(const std::string& name) {
    if (const char* dir = std::getenv("PHONGCL_KERNEL_DIR"); dir && *dir) {
        const std::string path = std::string(dir) + "/" + name;
        std::ifstream in(path, std::ios::binary);
        if (!in) throw DeviceError(path + ": cannot read kernel source (PHONGCL_KERNEL_DIR is set)");
        std::ostringstream text;
        text << in.rdbuf();
        return text.str();
    }
    for (const EmbeddedKernel& k : embedded_kernels())
        if (name == k.name) return k.text;
    throw DeviceError("no kernel named " + name + " was embedded at build time");
}

std::string program_source(const std::string& name) {
    // The #line directives keep the build log's line numbers true to each file.
    return "#line 1 \"phongcl_shared.h\"\n" + kernel_source("phongcl_shared.h") + "\n#line 1 \"lanes.cl\"\n" +
           kernel_source("lanes.cl") + "\n#line 1 \"" + name + "\"\n" + kernel_source(name);
}

}  // namespace phongcl
