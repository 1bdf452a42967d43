// phongcl compare: how two images differ.
#include "cli/commands.h"

#include "cli/error_report.h"
#include "image/image_compare.h"

#include <cstdio>

namespace phongcl {

int run_compare(const CliOptions& options) {
    const ImageDifference d = compare_images(options.input, options.second_input, options.fail_threshold);
    std::printf("max error   %.6g at (%d, %d)\n", d.max_error, d.max_x, d.max_y);
    std::printf("mean error  %.6g\n", d.mean_error);
    std::printf("RMS error   %.6g\n", d.rms_error);
    std::printf("PSNR        %.2f dB\n", d.psnr);
    if (d.nan_pixels > 0)
        std::printf("NaN pixels  %lld, the first at (%d, %d)\n", d.nan_pixels, d.first_nan_x, d.first_nan_y);
    std::printf("pixels over %.6g: %lld of %lld\n", options.fail_threshold, d.failing_pixels, d.pixels);
    return d.failing_pixels == 0 ? 0 : kExitDifferent;
}

}  // namespace phongcl
