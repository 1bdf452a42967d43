// Test support: many renders in a row, in this process or as separate phongcl processes, with
// the memory and file descriptors they hold measured after a warm-up and at the end.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace phongcl::test {

// The scenes a soak cycles through: every committed scene (the lecture's rows, the default
// scene, the many-light scene, the mesh scenes), rendered small so each render is quick.
std::vector<std::filesystem::path> soak_scenes();

struct SoakFigures {
    std::size_t renders = 0;
    std::size_t rss_after_warm_up = 0;  // bytes resident once every scene and method ran once
    std::size_t rss_at_end = 0;
    std::size_t fds_after_warm_up = 0;  // entries of /proc/self/fd
    std::size_t fds_at_end = 0;
    // Separate processes: the largest ratio, over the scenes, of a child's peak RSS in the last
    // whole cycle to the same scene's child in the cycle after the warm-up, less one.
    double child_rss_growth = 0.0;
    std::size_t largest_child_rss = 0;
    std::size_t leftover_files = 0;     // files in the output folder other than the images written
    std::string failure;                // the first render that failed, empty when none did

    double rss_growth() const { return double(rss_at_end) / double(rss_after_warm_up) - 1.0; }
};

std::size_t resident_bytes();    // /proc/self/statm, after malloc_trim
std::size_t open_descriptors();  // /proc/self/fd

// `renders` renders through render_scene and write_image (PNG and EXR by turns), cycling
// through the scenes, each with the methods phong, gouraud and flat; the first two cycles
// (every scene with every method, twice) are the warm-up: the first builds every kernel
// program the runtime keeps. `renders` must be more than two cycles.
SoakFigures soak_in_process(std::size_t renders, const std::vector<std::filesystem::path>& scenes,
                            const std::filesystem::path& output_folder);

// `processes` runs of `phongcl render` (the program at `phongcl`), cycling through the scenes;
// the figures are this process's, which spawns and
// waits for them, and the children's peak RSS from wait4. The first cycle is the warm-up (it
// fills PoCL's kernel cache on disk); child_rss_growth needs at least three cycles.
SoakFigures soak_processes(std::size_t processes, const std::vector<std::filesystem::path>& scenes,
                           const std::filesystem::path& phongcl, const std::filesystem::path& output_folder);

}  // namespace phongcl::test
