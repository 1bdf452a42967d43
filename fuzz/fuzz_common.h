// What the fuzz targets share: a private scratch folder for the inputs that must be files,
// and the one rule for what counts as a finding.
#pragma once

#include "errors.h"

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace phongcl::fuzz {

// A folder of this process's own, made once (libFuzzer runs one input at a time per process).
inline const std::filesystem::path& scratch_folder() {
    static const std::filesystem::path folder = [] {
        std::string pattern = (std::filesystem::temp_directory_path() / "phongcl-fuzz-XXXXXX").string();
        if (!mkdtemp(pattern.data())) std::abort();
        return std::filesystem::path(pattern);
    }();
    return folder;
}

inline void write_file(const std::filesystem::path& path, const char* data, std::size_t size) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(data, std::streamsize(size));
    if (!out) std::abort();
}

// Runs `read` on one input: the errors a bad input is expected to raise (InputError,
// UsageError) are the reader doing its job; anything else escapes, and libFuzzer reports the
// uncaught exception (or the crash, or the sanitizer's report) as a finding.
template <typename Read>
void expect_only_input_errors(Read&& read) {
    try {
        read();
    } catch (const InputError&) {
    } catch (const UsageError&) {
    }
}

}  // namespace phongcl::fuzz
