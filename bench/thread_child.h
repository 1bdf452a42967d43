// Benchmarks, fewer threads: this program run again with PoCL limited to N threads, for the scaling part.
//
// PoCL reads POCL_MAX_PTHREAD_COUNT once, when the OpenCL platform is first used in a process,
// so a process that already measured with every thread cannot measure with one: it runs
// itself again as a child with the variable set and reads back the results file the child
// wrote. (PoCL's on-disk kernel cache does not key on the variable, and needs not: the
// compiled kernels are the same; only the number of worker threads differs.)
#pragma once

#include "bench/csv_writer.h"

#include <filesystem>
#include <string>
#include <vector>

namespace phongcl::bench {

// Runs this executable (/proc/self/exe) with `arguments` and POCL_MAX_PTHREAD_COUNT=threads
// added to the environment, waits for it, and reads `results_file`, which the arguments must
// tell it to write. Throws std::runtime_error when it cannot start or exits non-zero, and
// std::invalid_argument when the file is not a results file.
CsvContents run_thread_child(int threads, const std::vector<std::string>& arguments,
                             const std::filesystem::path& results_file);

}  // namespace phongcl::bench
