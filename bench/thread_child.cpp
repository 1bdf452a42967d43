// Benchmarks, fewer threads: posix_spawn of /proc/self/exe with one more environment variable.
#include "bench/thread_child.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <spawn.h>
#include <sys/wait.h>

extern char** environ;

namespace phongcl::bench {

namespace {

constexpr const char* kThreadVariable = "POCL_MAX_PTHREAD_COUNT";

}  // namespace

CsvContents run_thread_child(int threads, const std::vector<std::string>& arguments,
                             const std::filesystem::path& results_file) {
    const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
    std::vector<std::string> words{self};
    words.insert(words.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);

    // This process's environment, without any value of the variable it sets.
    const std::string prefix = std::string(kThreadVariable) + "=";
    std::vector<std::string> environment;
    for (char** e = environ; *e; ++e)
        if (std::strncmp(*e, prefix.c_str(), prefix.size()) != 0) environment.emplace_back(*e);
    environment.push_back(prefix + std::to_string(threads));
    std::vector<char*> envp;
    for (std::string& e : environment) envp.push_back(e.data());
    envp.push_back(nullptr);

    std::filesystem::remove(results_file);
    pid_t child = 0;
    const int spawned = posix_spawn(&child, self.c_str(), nullptr, nullptr, argv.data(), envp.data());
    if (spawned != 0)
        throw std::runtime_error("cannot start " + self + " with " + prefix + std::to_string(threads) + ": " +
                                 std::strerror(spawned));
    int status = 0;
    while (waitpid(child, &status, 0) < 0)
        if (errno != EINTR) throw std::runtime_error(std::string("waiting for the child: ") + std::strerror(errno));
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw std::runtime_error("the run with " + prefix + std::to_string(threads) + " failed (" +
                                 (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                                    : std::string("killed by a signal")) +
                                 ")");
    std::ifstream in(results_file);
    if (!in) throw std::runtime_error("the run with " + prefix + std::to_string(threads) + " wrote no " +
                                      results_file.string());
    return read_csv(in, results_file.string());
}

}  // namespace phongcl::bench
