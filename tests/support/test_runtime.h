// Tests: the one OpenCL runtime every test shares, on the default device.
#pragma once

#include "cl/runtime.h"

namespace phongcl {

// Made on first use and kept for the test program's life, so programs one test builds are
// reused by the next (as the command line reuses them across a render). The library has no
// such global: only a program's main() or a test fixture decides the device.
inline ClRuntime& test_runtime() {
    static ClRuntime runtime;
    return runtime;
}

}  // namespace phongcl
