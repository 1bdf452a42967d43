// The image stage: files written whole or not at all, in the format the extension names.
#include "errors.h"
#include "image/image_compare.h"
#include "image/image_io.h"

#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <filesystem>

namespace fs = std::filesystem;
using namespace phongcl;

namespace {

// A 3x2 image whose pixel i has red i/5, green 1 − i/5, blue 0.5, in every output.
ShadedImage gradient_image() {
    ShadedImage image;
    image.allocate(3, 2, ShadeRequest{true, true, true});
    for (std::size_t i = 0; i < image.pixel_count(); ++i) {
        image.red[i] = float(i) / 5.0f;
        image.green[i] = 1.0f - float(i) / 5.0f;
        image.blue[i] = 0.5f;
        image.unclamped_red[i] = 2.0f * image.red[i];
        image.unclamped_green[i] = image.green[i];
        image.unclamped_blue[i] = 0.5f;
        image.rgba8[i] = pack_rgba8(image.red[i], image.green[i], image.blue[i]);
    }
    return image;
}

}  // namespace

TEST_CASE("an 8-bit PNG holds round(255·c) of the clamped color", "[image]") {
    const phongcl::testing::TempFolder folder;
    const fs::path& dir = folder.path;
    write_image(dir / "g.png", gradient_image());
    const RgbImage back = read_rgb_image(dir / "g.png");
    REQUIRE(back.width == 3);
    REQUIRE(back.height == 2);
    // Pixel 1: red 0.2 → 51, green 0.8 → 204, blue 0.5 → 128 (127.5 rounds up).
    CHECK(back.rgb[3] * 255.0f == Approx(51.0f));
    CHECK(back.rgb[4] * 255.0f == Approx(204.0f));
    CHECK(back.rgb[5] * 255.0f == Approx(128.0f));
}

TEST_CASE("an EXR holds the float color, or the unclamped sum with hdr", "[image]") {
    const phongcl::testing::TempFolder folder;
    const fs::path& dir = folder.path;
    write_image(dir / "g.exr", gradient_image());
    write_image(dir / "h.exr", gradient_image(), true);
    const RgbImage color = read_rgb_image(dir / "g.exr");
    const RgbImage hdr = read_rgb_image(dir / "h.exr");
    CHECK(color.rgb[3 * 5 + 0] == 1.0f);  // pixel 5: red 5/5
    CHECK(hdr.rgb[3 * 5 + 0] == 2.0f);
    CHECK(color.rgb[3 * 2 + 1] == Approx(0.6f));
}

TEST_CASE("a write to an unwritable path fails with the file's name and leaves nothing", "[image]") {
    const phongcl::testing::TempFolder folder;
    const fs::path& dir = folder.path;
    const fs::path target = dir / "missing_folder" / "out.png";
    try {
        write_image(target, gradient_image());
        FAIL("write_image should have thrown");
    } catch (const InputError& e) {
        CHECK(e.file() == target.string());
    }
    CHECK_FALSE(fs::exists(target));
    CHECK(fs::is_empty(dir));
}

TEST_CASE("a failed write leaves neither the target nor a temporary file", "[image]") {
    const phongcl::testing::TempFolder folder;
    const fs::path& dir = folder.path;
    // A folder where the image should go: the final rename cannot replace it.
    fs::create_directories(dir / "out.png" / "occupied");
    CHECK_THROWS_AS(write_image(dir / "out.png", gradient_image()), InputError);
    std::size_t entries = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        ++entries;
        CHECK(entry.path().filename() == "out.png");
    }
    CHECK(entries == 1);
}

TEST_CASE("an extension no format writes is refused before any shading", "[image]") {
    CHECK_THROWS_AS(encoding_for("out.nosuchformat"), InputError);
    CHECK_THROWS_AS(encoding_for("out"), InputError);
    CHECK(encoding_for("a.PNG") == ImageEncoding::unorm8);
    CHECK(encoding_for("a.exr") == ImageEncoding::float32);
}

TEST_CASE("compare measures the largest difference and counts pixels past the threshold", "[image]") {
    const phongcl::testing::TempFolder folder;
    const fs::path& dir = folder.path;
    ShadedImage a = gradient_image();
    ShadedImage b = gradient_image();
    b.red[4] += 0.25f;
    write_image(dir / "a.exr", a);
    write_image(dir / "b.exr", b);
    const ImageDifference same = compare_images(dir / "a.exr", dir / "a.exr", 1.0 / 255);
    CHECK(same.max_error == 0.0);
    CHECK(same.failing_pixels == 0);
    const ImageDifference d = compare_images(dir / "a.exr", dir / "b.exr", 1.0 / 255);
    CHECK(d.max_error == Approx(0.25));
    CHECK(d.failing_pixels == 1);
    CHECK(d.max_x == 1);
    CHECK(d.max_y == 1);
}
