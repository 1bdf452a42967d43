// Soak, the short version: tens of renders in this process and a handful of phongcl processes,
// with this process's resident memory and open descriptors flat after a warm-up.
// scripts/soak.sh runs the long version (1,000 and 200) with the same code: docs/robustness.md.
#include "soak.h"

#include "temp_folder.h"

#include <catch2/catch.hpp>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

namespace fs = std::filesystem;
using namespace phongcl;

namespace {

// A few scenes of different kinds: one light, spotlights, the default scene's primitives, a mesh.
std::vector<fs::path> short_soak_scenes() {
    const fs::path scenes = PHONGCL_SCENE_DIR;
    return {scenes / "lecture" / "01_diffuse.json", scenes / "lecture" / "07_spotlights.json",
            scenes / "default.json", scenes / "teapot.json"};
}

void require_flat(const test::SoakFigures& figures) {
    INFO("renders " << figures.renders << ", RSS " << figures.rss_after_warm_up << " -> " << figures.rss_at_end
                    << " bytes, descriptors " << figures.fds_after_warm_up << " -> " << figures.fds_at_end);
    REQUIRE(figures.failure.empty());
    REQUIRE(figures.fds_at_end == figures.fds_after_warm_up);
    REQUIRE(figures.leftover_files == 0);  // no temporary left beside the images
#if defined(__SANITIZE_ADDRESS__)
    // AddressSanitizer keeps freed memory in quarantine (256 MiB by default), so the resident
    // size grows by design; LeakSanitizer finds what a growing RSS would only hint at.
    REQUIRE(__lsan_do_recoverable_leak_check() == 0);
#else
    REQUIRE(figures.rss_at_end <= figures.rss_after_warm_up * 1.05);
#endif
}

}  // namespace

TEST_CASE("Soak: 60 renders in one process keep its memory and descriptors flat after the warm-up", "[soak]") {
    testing::TempFolder folder;
    // 4 scenes × 3 methods, twice, warm up; three more cycles follow.
    const test::SoakFigures figures = test::soak_in_process(60, short_soak_scenes(), folder.path);
    REQUIRE(figures.renders == 60);
    require_flat(figures);
}

TEST_CASE("Soak: 12 phongcl processes leave no descriptor, memory or file behind in the one that runs them", "[soak]") {
    testing::TempFolder folder;
    const test::SoakFigures figures = test::soak_processes(12, short_soak_scenes(), PHONGCL_CLI, folder.path);
    REQUIRE(figures.renders == 12);
    require_flat(figures);
    // The same scene and method render in the same memory in the second cycle and the last.
    INFO("largest child RSS " << figures.largest_child_rss << " bytes");
    REQUIRE(figures.child_rss_growth <= 0.05);
}
