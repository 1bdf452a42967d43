// The image stage against every format OpenImageIO writes: each extension it lists for writing
// is written and read back, --hdr holds the sum before the clamp wherever the format stores
// float, and is refused, with the list, wherever it does not.
#include "errors.h"
#include "image/image_io.h"

#include "cli_runner.h"
#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using namespace phongcl;
using Catch::Matchers::Contains;

namespace {

// 64x48 (JPEG 2000 needs at least 32 pixels a side for its default resolution levels): a
// smooth gradient, so lossy formats have something they can hold; the unclamped sum goes up to 3.
ShadedImage gradient_image() {
    ShadedImage image;
    image.allocate(64, 48, ShadeRequest{true, true, true});
    for (std::size_t i = 0; i < image.pixel_count(); ++i) {
        const float x = float(i % 64) / 63.0f, y = float(i / 64) / 47.0f;
        image.red[i] = x;
        image.green[i] = y;
        image.blue[i] = 0.25f + 0.5f * x * y;
        image.unclamped_red[i] = 3.0f * x;
        image.unclamped_green[i] = 1.0f + y;
        image.unclamped_blue[i] = image.blue[i];
        image.rgba8[i] = pack_rgba8(image.red[i], image.green[i], image.blue[i]);
    }
    return image;
}

// Every extension of every format OpenImageIO can write, from its own lists.
std::map<std::string, std::string> writable_extensions() {
    std::set<std::string> writers;
    std::stringstream formats(OIIO::get_string_attribute("output_format_list"));
    for (std::string name; std::getline(formats, name, ',');) writers.insert(name);
    std::map<std::string, std::string> extensions;  // extension → format
    std::stringstream list(OIIO::get_string_attribute("extension_list"));
    for (std::string entry; std::getline(list, entry, ';');) {
        const auto colon = entry.find(':');
        const std::string format = entry.substr(0, colon);
        if (!writers.count(format)) continue;
        std::stringstream names(entry.substr(colon + 1));
        for (std::string ext; std::getline(names, ext, ',');) extensions["." + ext] = format;
    }
    return extensions;
}

// How far a format's reading may be from what was written, in [0, 1] units: lossless 8-bit
// formats hold round(255·c) exactly; the lossy ones, and GIF's palette of 256 colours, less.
float tolerance_of(const std::string& format) {
    if (format == "jpeg" || format == "webp" || format == "heif" || format == "jpeg2000") return 0.08f;
    if (format == "gif") return 0.1f;
    // OpenImageIO 2.4's RLA reads 3 of these 3,072 pixels one step off what it wrote (oiiotool
    // g.png -o g.rla shows the same).
    if (format == "rla") return 1.0f / 255.0f + 1e-6f;
    return 0.5f / 255.0f + 1e-6f;
}

float largest_difference(const RgbImage& back, const ShadedImage& image, bool hdr, bool eight_bit) {
    float largest = 0.0f;
    for (std::size_t i = 0; i < image.pixel_count(); ++i) {
        const float expected[3] = {hdr ? image.unclamped_red[i] : image.red[i],
                                   hdr ? image.unclamped_green[i] : image.green[i],
                                   hdr ? image.unclamped_blue[i] : image.blue[i]};
        for (int c = 0; c < 3; ++c) {
            // 8-bit files hold round(255·c): compare with that, not with c.
            const float want = eight_bit ? std::round(255.0f * expected[c]) / 255.0f : expected[c];
            largest = std::max(largest, std::abs(back.rgb[3 * i + std::size_t(c)] - want));
        }
    }
    return largest;
}

}  // namespace

TEST_CASE("Every extension OpenImageIO lists for writing is written and read back, or refused with the reason",
          "[image][formats]") {
    const phongcl::testing::TempFolder folder;
    const ShadedImage image = gradient_image();
    const auto extensions = writable_extensions();
    REQUIRE(extensions.size() > 30);  // OpenImageIO 2.4 lists 51 for its 21 writers
    const std::vector<std::string> float_extensions = float_format_extensions();
    std::size_t written = 0, as_float = 0;
    for (const auto& [ext, format] : extensions) {
        INFO(ext << " (" << format << ")");
        const fs::path path = folder.path / ("out" + ext);
        if (format == "null" || format == "term" || format == "zfile") {
            // Not an image file: nothing written, the terminal, one depth channel.
            CHECK_THROWS_WITH(encoding_for(path), Contains(path.string()) && Contains("not an image file"));
            continue;
        }
        if (!OIIO::ImageOutput::create(path.string())) {
            // Listed among the format's extensions, but its writer takes no such file (.pfm,
            // .dib, .j2c in OpenImageIO 2.4).
            OIIO::geterror();
            CHECK_THROWS_WITH(encoding_for(path), Contains("plugin reads '" + ext + "' files but has no writer"));
            continue;
        }
        const bool stores_float = std::any_of(float_extensions.begin(), float_extensions.end(), [&](const std::string& e) {
            return OIIO::ImageOutput::create("x" + e)->format_name() == format;
        });
        for (bool hdr : {false, true}) {
            INFO("hdr " << hdr);
            if (hdr && !stores_float) {
                CHECK_THROWS_WITH(write_image(path, image, true), Contains(path.string()) && Contains("--hdr") &&
                                                                    Contains(".exr, .hdr, .tif"));
                continue;
            }
            write_image(path, image, hdr);
            const RgbImage back = read_rgb_image(path);
            REQUIRE(back.width == 64);
            REQUIRE(back.height == 48);
            const bool eight_bit = encoding_for(path, hdr) == ImageEncoding::unorm8;
            // Radiance HDR's shared exponent keeps 8 bits of mantissa: within 1% of the largest channel.
            const float tolerance = !eight_bit ? (format == "hdr" ? 0.012f * (hdr ? 3.0f : 1.0f) : 1e-6f)
                                               : tolerance_of(format);
            CHECK(largest_difference(back, image, hdr, eight_bit) <= tolerance);
            // RGB in every format: the engine's alpha is always opaque. (GIF's and ICO's readers
            // give RGBA whatever the file holds.)
            auto in = OIIO::ImageInput::open(path.string());
            REQUIRE(in);
            CHECK(in->spec().nchannels == (format == "gif" || format == "ico" ? 4 : 3));
            ++written;
            as_float += eight_bit ? 0 : 1;
        }
    }
    CHECK(written > 40);
    CHECK(as_float >= 12);  // EXR, HDR and every float format with --hdr
}

TEST_CASE("--hdr works for TIFF and is refused for PNG with the list of float formats; PPM holds PNG's pixels",
          "[image][formats][cli]") {
    const phongcl::testing::TempFolder folder;
    const std::string scene = (fs::path(PHONGCL_SCENE_DIR) / "lecture" / "06_saturation.json").string();
    auto run = [&](const std::string& out, const std::string& options) {
        return phongcl::test::run_cli("render '" + scene + "' -o '" + (folder.path / out).string() + "' " + options);
    };
    auto result = run("sum.tif", "--hdr");
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    auto in = OIIO::ImageInput::open((folder.path / "sum.tif").string());
    REQUIRE(in);
    CHECK(in->spec().format == OIIO::TypeDesc::FLOAT);
    // The saturation row sums past 1: the file keeps it.
    const RgbImage sum = read_rgb_image(folder.path / "sum.tif");
    CHECK(*std::max_element(sum.rgb.begin(), sum.rgb.end()) > 1.5f);

    result = run("sum.png", "--hdr");
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Contains("sum.png") && Contains(".exr, .hdr, .tif, .dpx, .fits, .rla"));
    CHECK_FALSE(fs::exists(folder.path / "sum.png"));

    result = run("row.ppm", "");
    CHECK(result.exit_code == 0);
    CHECK_THAT(result.output, !Contains("note"));
    const RgbImage ppm = read_rgb_image(folder.path / "row.ppm");
    result = run("row.png", "");
    REQUIRE(result.exit_code == 0);
    CHECK(read_rgb_image(folder.path / "row.png").rgb == ppm.rgb);
}
