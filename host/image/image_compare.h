// Stage 5, the image: how far apart two images are, as OpenImageIO's idiff measures it.
#pragma once

#include <filesystem>

namespace phongcl {

struct ImageDifference {
    double max_error = 0;       // largest absolute difference of any channel
    double mean_error = 0;      // mean absolute difference over all channels
    double rms_error = 0;
    double psnr = 0;            // dB; infinite for identical images
    long long failing_pixels = 0;  // pixels with a channel differing by more than the threshold
    long long pixels = 0;
    int max_x = 0, max_y = 0;   // where the largest difference is
    long long nan_pixels = 0;   // pixels with a NaN channel in either image, counted as failing
    int first_nan_x = 0, first_nan_y = 0;
};

// Compares the RGB channels of two image files of the same size. Throws InputError naming
// the file that cannot be read, or both when their sizes differ.
ImageDifference compare_images(const std::filesystem::path& a, const std::filesystem::path& b,
                               double fail_threshold);

}  // namespace phongcl
