// Stage 5, the image: image comparison through ImageBufAlgo::compare, the engine behind idiff.
#include "image/image_compare.h"

#include "errors.h"
#include "input_file.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace phongcl {

namespace {

// What one pixel of an image being compared holds: its channels as float, and the RGB copy
// the NaN count reads.
double compare_bytes_per_pixel(int channels) { return 4.0 * channels + 12.0; }

// OpenImageIO's error text has a line for each layer that saw the error (the PNG reader gives
// three); the user gets one line, `phongcl: FILE: REASON`.
std::string one_line(const std::string& text) {
    std::string line;
    for (std::size_t start = 0; start < text.size();) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string part = text.substr(start, end - start);
        while (!part.empty() && (part.back() == '\r' || part.back() == ' ')) part.pop_back();
        if (!part.empty()) line += (line.empty() ? "" : "; ") + part;
        start = end + 1;
    }
    return line;
}

// libpng prints its error to stderr itself before OpenImageIO reports it ("libpng error: IDAT:
// Read error: hit end of file"): OpenImageIO's handler returns, so libpng falls back to its
// default one, which prints; neither library has a setting to stop it. A truncated PNG, the
// usual damage, is found here first by walking its chunks, so libpng never reads it. Anything
// that is not a PNG, or whose damage is inside a chunk, is left to OpenImageIO.
void require_png_chunks_within_file(const std::filesystem::path& path) {
    std::error_code error;
    const std::uintmax_t file_bytes = std::filesystem::file_size(path, error);
    if (error) return;
    std::ifstream in(path, std::ios::binary);
    unsigned char signature[8];
    const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (!in.read(reinterpret_cast<char*>(signature), 8) || !std::equal(signature, signature + 8, png)) return;
    std::uintmax_t at = 8;
    std::string last = "the signature";
    while (true) {
        if (at == file_bytes)
            throw InputError(path.string(), "",
                             "the PNG file ends after " + last + ", before its IEND chunk (a truncated PNG file)");
        unsigned char header[8];
        if (file_bytes - at < 8 || !in.read(reinterpret_cast<char*>(header), 8))
            throw InputError(path.string(), "",
                             "the PNG file ends inside the chunk header after " + last + " (a truncated PNG file)");
        const std::uint32_t length = std::uint32_t(header[0]) << 24 | std::uint32_t(header[1]) << 16 |
                                     std::uint32_t(header[2]) << 8 | std::uint32_t(header[3]);
        std::string type(reinterpret_cast<const char*>(header + 4), 4);
        for (char& c : type)
            if (!std::isalpha(static_cast<unsigned char>(c))) c = '?';
        const std::uintmax_t left = file_bytes - at - 8;
        // 4 more bytes: the chunk's CRC.
        if (std::uintmax_t(length) + 4 > left)
            throw InputError(path.string(), "chunk " + type,
                             "its header claims " + std::to_string(length) + " bytes of data, but only " +
                                 std::to_string(left < 4 ? 0 : left - 4) +
                                 " are left in the file before its CRC (a damaged or truncated PNG file)");
        if (type == "IEND") return;
        at += 8 + std::uintmax_t(length) + 4;
        in.seekg(std::streamoff(at));
        last = "a chunk " + type;
    }
}

OIIO::ImageBuf read_or_throw(const std::filesystem::path& path) {
    const std::string file = path.string();
    require_regular_file(path, "image");
    require_png_chunks_within_file(path);
    // The header's size first: ImageBuf allocates whatever it claims (a 69-byte PNG claiming
    // 100000x100000 pixels asked for 120 GB), so the G-buffer reader's limit holds here too.
    {
        auto in = OIIO::ImageInput::open(file);
        if (!in) throw InputError(file, "", "cannot read image: " + one_line(OIIO::geterror()));
        const OIIO::ImageSpec& spec = in->spec();
        if (spec.nchannels < 3) throw InputError(file, "", "has fewer than 3 channels");
        // As the G-buffer reader does: a volume's height times depth could also overflow int.
        if (spec.depth > 1) throw InputError(file, "", "is a volume image; compare takes 2D images");
        require_image_size(file, "an image", "loading and comparing", spec.width, spec.height,
                           compare_bytes_per_pixel(spec.nchannels));
    }
    OIIO::ImageBuf image(file);
    if (!image.read(0, 0, true, OIIO::TypeDesc::FLOAT))
        throw InputError(file, "", "cannot read image: " + one_line(image.geterror()));
    if (image.nchannels() < 3) throw InputError(file, "", "has fewer than 3 channels");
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
