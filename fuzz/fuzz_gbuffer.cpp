// libFuzzer target: the G-buffer reader (OpenEXR through OpenImageIO), from a file.
#include "fuzz/fuzz_common.h"
#include "gbuffer/gbuffer_exr.h"

#include <OpenImageIO/imageio.h>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    // One thread: a report then names the reader's own stack, and runs are reproducible.
    OIIO::attribute("threads", 1);
    OIIO::attribute("exr_threads", 1);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = phongcl::fuzz::scratch_folder() / "input.exr";
    phongcl::fuzz::write_file(path, reinterpret_cast<const char*>(data), size);
    phongcl::fuzz::expect_only_input_errors([&] { (void)phongcl::load_gbuffer_exr(path); });
    return 0;
}
