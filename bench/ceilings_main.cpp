// Benchmarks, machine ceilings: prints this machine's measured FMA peak and memory bandwidth.
//
// usage: phongcl_bench_ceilings [--device D] [--repetitions N]
#include "bench/ceilings.h"
#include "bench/machine.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

namespace {

void print_ceiling(const char* what, const char* unit, const phongcl::bench::Ceiling& c) {
    std::printf("%-18s %8.1f %s   (median of %zu runs, %.3f ms each; min–max %.3f–%.3f ms)\n", what, c.rate, unit,
                c.seconds.count, c.seconds.median * 1e3, c.seconds.min * 1e3, c.seconds.max * 1e3);
}

}  // namespace

int main(int argc, char** argv) {
    using namespace phongcl::bench;
    std::string device;
    CeilingOptions options;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--device" && i + 1 < argc) {
            device = argv[++i];
        } else if (arg == "--repetitions" && i + 1 < argc) {
            options.repetitions = std::atoi(argv[++i]);
            if (options.repetitions < 1) {
                std::cerr << "phongcl_bench_ceilings: --repetitions wants a whole number >= 1\n";
                return 2;
            }
        } else {
            std::cerr << "usage: phongcl_bench_ceilings [--device D] [--repetitions N]\n";
            return arg == "--help" ? 0 : 2;
        }
    }
    try {
        phongcl::ClRuntime runtime(device);
        const Ceilings ceilings = measure_ceilings(runtime, options);
        for (const auto& [key, value] : header_entries(describe_machine(runtime, ceilings)))
            std::printf("%-24s %s\n", key.c_str(), value.c_str());
        print_ceiling("FMA peak (float16)", "GFLOP/s", ceilings.fma);
        print_ceiling("copy bandwidth", "GB/s   ", ceilings.copy);
    } catch (const std::exception& e) {
        std::cerr << "phongcl_bench_ceilings: " << e.what() << '\n';
        return 1;
    }
    return 0;
}
