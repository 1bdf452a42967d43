// Test support: runs the phongcl program and captures what it prints and how it exits.
#pragma once

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace phongcl::test {

struct CliResult {
    int exit_code = -1;
    std::string output;  // stdout and stderr together
};

// `arguments` is appended to the program's path as shell words; stderr joins stdout.
inline CliResult run_cli(const std::string& arguments) {
    const std::string command = std::string("'") + PHONGCL_CLI + "' " + arguments + " 2>&1";
    CliResult result;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return result;
    std::array<char, 4096> chunk{};
    while (std::fgets(chunk.data(), int(chunk.size()), pipe)) result.output += chunk.data();
    const int status = ::pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

}  // namespace phongcl::test
