// Stage 5, the image: image comparison through ImageBufAlgo::compare, the engine behind idiff.
#include "image/image_compare.h"

#include "errors.h"
#include "input_file.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cmath>
#include <string>
#include <vector>

namespace phongcl {

namespace {

OIIO::ImageBuf read_or_throw(const std::filesystem::path& path) {
    require_regular_file(path, "image");
    OIIO::ImageBuf image(path.string());
    if (!image.read(0, 0, true, OIIO::TypeDesc::FLOAT))
        throw InputError(path.string(), "", "cannot read image: " + image.geterror());
    if (image.nchannels() < 3) throw InputError(path.string(), "", "has fewer than 3 channels");
    return image;
}

}  // namespace

ImageDifference compare_images(const std::filesystem::path& a, const std::filesystem::path& b,
                               double fail_threshold) {
    const OIIO::ImageBuf image_a = read_or_throw(a);
    const OIIO::ImageBuf image_b = read_or_throw(b);
    if (image_a.spec().width != image_b.spec().width || image_a.spec().height != image_b.spec().height)
        throw InputError(a.string() + " and " + b.string(), "",
                         "sizes differ (" + std::to_string(image_a.spec().width) + "x" +
                             std::to_string(image_a.spec().height) + " against " +
                             std::to_string(image_b.spec().width) + "x" +
                             std::to_string(image_b.spec().height) + ")");

    // RGB only: an 8-bit file carries an alpha of 1 that a float file may not have.
    OIIO::ROI rgb = image_a.roi();
    rgb.chbegin = 0;
    rgb.chend = 3;
    const auto result = OIIO::ImageBufAlgo::compare(image_a, image_b, float(fail_threshold),
                                                    float(fail_threshold), rgb);
    // result.error is set whenever a pixel fails the threshold, so it says nothing about
    // whether the comparison itself worked: the reads above already checked that.

    ImageDifference diff;
    diff.max_error = result.maxerror;
    diff.mean_error = result.meanerror;
    diff.rms_error = result.rms_error;
    diff.psnr = result.PSNR;
    // ImageBufAlgo::compare skips a NaN (|a − b| > t is false for it), so an image of NaN would
    // pass against anything: every pixel with a NaN channel in either image counts as failing.
    std::vector<float> pixels_a(std::size_t(rgb.npixels()) * 3), pixels_b(pixels_a.size());
    image_a.get_pixels(rgb, OIIO::TypeDesc::FLOAT, pixels_a.data());
    image_b.get_pixels(rgb, OIIO::TypeDesc::FLOAT, pixels_b.data());
    for (std::size_t p = 0; p < pixels_a.size() / 3; ++p) {
        bool nan = false;
        for (std::size_t c = 0; c < 3; ++c)
            nan = nan || std::isnan(pixels_a[3 * p + c]) || std::isnan(pixels_b[3 * p + c]);
        if (nan && diff.nan_pixels++ == 0) {
            diff.first_nan_x = int(p % std::size_t(rgb.width())) + rgb.xbegin;
            diff.first_nan_y = int(p / std::size_t(rgb.width())) + rgb.ybegin;
        }
    }
    diff.failing_pixels = (long long)result.nfail + diff.nan_pixels;
    diff.pixels = (long long)image_a.spec().width * image_a.spec().height;
    diff.max_x = result.maxx;
    diff.max_y = result.maxy;
    return diff;
}

}  // namespace phongcl
