// phongcl_soak: the long soak (scripts/soak.sh; docs/robustness.md, "Soak"). Renders every
// committed scene over and over in this process, then as separate phongcl processes, and
// fails when the resident memory grows more than 5% after the warm-up or a descriptor or
// file is left behind.
#include "soak.h"

#include "temp_folder.h"

#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

bool report(const char* what, const phongcl::test::SoakFigures& figures) {
    std::printf("%s: %zu renders; RSS after the warm-up %.1f MiB, at the end %.1f MiB (%+.2f%%); "
                "descriptors %zu -> %zu; files left behind %zu\n",
                what, figures.renders, double(figures.rss_after_warm_up) / 1048576.0,
                double(figures.rss_at_end) / 1048576.0, 100.0 * figures.rss_growth(), figures.fds_after_warm_up,
                figures.fds_at_end, figures.leftover_files);
    if (figures.largest_child_rss != 0)
        std::printf("%s: children's peak RSS at most %.1f MiB, the last cycle's against the second's %+.2f%%\n",
                    what, double(figures.largest_child_rss) / 1048576.0, 100.0 * figures.child_rss_growth);
    if (!figures.failure.empty()) std::printf("%s: FAILED: %s\n", what, figures.failure.c_str());
    return figures.failure.empty() && figures.rss_growth() <= 0.05 && figures.child_rss_growth <= 0.05 &&
           figures.fds_at_end == figures.fds_after_warm_up && figures.leftover_files == 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: phongcl_soak RENDERS_IN_PROCESS PROCESSES\n");
        return 2;
    }
    const std::size_t renders = std::strtoull(argv[1], nullptr, 10), processes = std::strtoull(argv[2], nullptr, 10);
    const auto scenes = phongcl::test::soak_scenes();
    bool flat = true;
    {
        phongcl::testing::TempFolder folder;
        flat &= report("in one process", phongcl::test::soak_in_process(renders, scenes, folder.path));
    }
    {
        phongcl::testing::TempFolder folder;
        flat &= report("as processes", phongcl::test::soak_processes(processes, scenes, PHONGCL_CLI, folder.path));
    }
    std::printf("soak: %s\n", flat ? "flat" : "NOT FLAT");
    return flat ? 0 : 1;
}
