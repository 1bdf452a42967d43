// libFuzzer target: the scene reader (JSON), from text, as load_scene reads a file's content.
#include "fuzz/fuzz_common.h"
#include "scene/scene.h"

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    // Relative mesh paths are anchored at the source's folder: the repository's scenes, so the
    // seeds' meshes exist and their checks run.
    phongcl::fuzz::expect_only_input_errors(
        [&] { (void)phongcl::parse_scene(text, std::filesystem::path(PHONGCL_SCENE_DIR) / "fuzz.json"); });
    return 0;
}
