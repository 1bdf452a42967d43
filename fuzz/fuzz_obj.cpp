// libFuzzer target: the OBJ reader and the MTL reader behind it.
//
// An input is an OBJ file, optionally followed by a line `#%%MTL%%` and the content of a
// material library; that part is written next to the OBJ as `m.mtl`, which the OBJ may name
// with `mtllib m.mtl` (an input without the line leaves no m.mtl, so `mtllib` finds none).
#include "fuzz/fuzz_common.h"
#include "scene/obj_loader.h"

#include <string>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    const std::string_view separator = "\n#%%MTL%%\n";
    const auto& folder = phongcl::fuzz::scratch_folder();
    const auto obj = folder / "input.obj";
    const auto mtl = folder / "m.mtl";
    const auto split = input.find(separator);
    const std::string_view obj_part = split == std::string_view::npos ? input : input.substr(0, split);
    phongcl::fuzz::write_file(obj, obj_part.data(), obj_part.size());
    std::error_code ignored;
    if (split == std::string_view::npos) {
        std::filesystem::remove(mtl, ignored);
    } else {
        const std::string_view mtl_part = input.substr(split + separator.size());
        phongcl::fuzz::write_file(mtl, mtl_part.data(), mtl_part.size());
    }
    phongcl::fuzz::expect_only_input_errors([&] { (void)phongcl::load_obj(obj); });
    return 0;
}
