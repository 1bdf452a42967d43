// Test support: many renders in a row, in this process or as separate phongcl processes.
#include "soak.h"

#include "image/image_io.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "support/test_runtime.h"

#include <fcntl.h>
#include <malloc.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <exception>
#include <fstream>
#include <set>

extern char** environ;

namespace fs = std::filesystem;

namespace phongcl::test {
namespace {

// Small enough that a render takes a few milliseconds, large enough to cover several tiles.
constexpr int kWidth = 96, kHeight = 64;

const ShadingMethod kMethods[] = {ShadingMethod::phong, ShadingMethod::gouraud, ShadingMethod::flat};

std::vector<fs::path> sorted_json_files(const fs::path& folder) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(folder))
        if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

std::size_t count_leftovers(const fs::path& folder, const std::set<fs::path>& written) {
    std::size_t leftovers = 0;
    for (const auto& entry : fs::directory_iterator(folder)) leftovers += written.count(entry.path()) == 0;
    return leftovers;
}

}  // namespace

std::vector<fs::path> soak_scenes() {
    std::vector<fs::path> scenes = sorted_json_files(fs::path(PHONGCL_SCENE_DIR) / "lecture");
    for (const fs::path& scene : sorted_json_files(PHONGCL_SCENE_DIR)) scenes.push_back(scene);
    return scenes;
}

std::size_t resident_bytes() {
    // glibc keeps freed memory in its arenas, one per thread that allocates (the worker pool's,
    // PoCL's), and how much it holds at a given moment varies from render to render by several
    // MiB; handing the free pages back first measures the memory in use, not the free lists.
    ::malloc_trim(0);
    std::ifstream statm("/proc/self/statm");
    std::size_t pages = 0, resident = 0;
    statm >> pages >> resident;
    return resident * std::size_t(::sysconf(_SC_PAGESIZE));
}

std::size_t open_descriptors() {
    std::size_t count = 0;
    for (auto it = fs::directory_iterator("/proc/self/fd"); it != fs::directory_iterator(); ++it) ++count;
    return count - 1;  // the iterator's own descriptor of /proc/self/fd
}

SoakFigures soak_in_process(std::size_t renders, const std::vector<fs::path>& scene_files, const fs::path& output_folder) {
    // Scenes are loaded once (their meshes with them), as a program rendering frames would.
    std::vector<Scene> scenes;
    for (const fs::path& file : scene_files) {
        scenes.push_back(load_scene(file));
        scenes.back().image.width = kWidth;
        scenes.back().image.height = kHeight;
    }
    // The warm-up is two cycles: the first builds the kernel programs, and the resident size
    // settles during the second (the worker threads' and PoCL's allocations reaching their
    // working size; 1,200 renders measured: +6% from the first cycle's end, +0.2% from the
    // second's).
    const std::size_t warm_up = 2 * scenes.size() * std::size(kMethods);
    SoakFigures figures;
    std::set<fs::path> written;
    for (std::size_t i = 0; i < renders && figures.failure.empty(); ++i) {
        const Scene& scene = scenes[i % scenes.size()];
        RenderOptions options;
        options.method = kMethods[(i / scenes.size()) % std::size(kMethods)];
        const fs::path output = output_folder / (i % 2 == 0 ? "soak.png" : "soak.exr");
        try {
            const Frame frame = render_scene(test_runtime(), scene, options, request_for(output, false));
            write_image(output, frame.image);
            written.insert(output);
        } catch (const std::exception& error) {
            figures.failure = "render " + std::to_string(i) + ": " + error.what();
        }
        ++figures.renders;
        if (figures.renders == warm_up) {
            figures.rss_after_warm_up = resident_bytes();
            figures.fds_after_warm_up = open_descriptors();
        }
    }
    figures.rss_at_end = resident_bytes();
    figures.fds_at_end = open_descriptors();
    figures.leftover_files = count_leftovers(output_folder, written);
    return figures;
}

SoakFigures soak_processes(std::size_t processes, const std::vector<fs::path>& scenes, const fs::path& phongcl,
                           const fs::path& output_folder) {
    SoakFigures figures;
    std::vector<std::size_t> child_rss(processes, 0);
    std::set<fs::path> written;
    posix_spawn_file_actions_t quiet;
    posix_spawn_file_actions_init(&quiet);
    posix_spawn_file_actions_addopen(&quiet, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    for (std::size_t i = 0; i < processes && figures.failure.empty(); ++i) {
        const fs::path output = output_folder / (i % 2 == 0 ? "soak.png" : "soak.exr");
        std::vector<std::string> words = {phongcl.string(), "render", scenes[i % scenes.size()].string(), "-o",
                                          output.string(), "--width", std::to_string(kWidth), "--height",
                                          std::to_string(kHeight)};
        std::vector<char*> argv;
        for (std::string& word : words) argv.push_back(word.data());
        argv.push_back(nullptr);
        pid_t child = 0;
        int status = 0;
        rusage usage{};
        if (posix_spawn(&child, argv[0], &quiet, nullptr, argv.data(), environ) != 0 ||
            ::wait4(child, &status, 0, &usage) != child || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
            figures.failure = "process " + std::to_string(i) + ": phongcl render " + words[2] + " did not exit 0";
        } else {
            written.insert(output);
        }
        ++figures.renders;
        child_rss[i] = std::size_t(usage.ru_maxrss) * 1024;  // ru_maxrss is in KiB
        figures.largest_child_rss = std::max(figures.largest_child_rss, child_rss[i]);
        if (figures.renders == scenes.size()) {
            figures.rss_after_warm_up = resident_bytes();
            figures.fds_after_warm_up = open_descriptors();
        }
    }
    posix_spawn_file_actions_destroy(&quiet);
    // The same scene in the cycle after the warm-up and in the last whole cycle.
    const std::size_t cycles = figures.renders / scenes.size();
    if (cycles >= 3 && figures.failure.empty()) {
        const std::size_t last = (cycles - 1) * scenes.size(), early = scenes.size();
        for (std::size_t k = 0; k < scenes.size(); ++k)
            figures.child_rss_growth = std::max(
                figures.child_rss_growth, double(child_rss[last + k]) / double(child_rss[early + k]) - 1.0);
    }
    figures.rss_at_end = resident_bytes();
    figures.fds_at_end = open_descriptors();
    figures.leftover_files = count_leftovers(output_folder, written);
    return figures;
}

}  // namespace phongcl::test
