// Tests, scenes: the lecture's rows (scenes/lecture/) rendered, and read back at the pixels whose
// values are worked out by hand from the equation.
//
// The layout (scripts/make_lecture_scenes.py): five unit spheres at x = -5, -2.5, 0, 2.5, 5 under
// an orthographic camera of 0.02 units per pixel, so sphere k's center falls on the center of
// pixel (62 + 125 k, 62). Its tessellation has a multiple of 4 segments, which puts a vertex at
// the sphere's nearest point and so exactly on that pixel: the normal there is the vertex's,
// exactly (0, 0, 1) = V, with no interpolation error, so even q = 500 is exact. Each expected
// value below is the equation with the scene's numbers, and each rendered byte must be within
// one 8-bit step of 255 times it; both the OpenCL kernels (method phong) and the double
// reference are checked.
#include "support/test_runtime.h"
#include "render/renderer.h"
#include "scene/scene.h"

#include <catch2/catch.hpp>
#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace {

using namespace phongcl;

const std::string kLectureDir = std::string(PHONGCL_SCENE_DIR) + "/lecture/";

constexpr int kCenterRow = 62;
constexpr int kSphereSpacingPixels = 125;  // 2.5 units at 0.02 units per pixel

int center_column(int k) { return 62 + kSphereSpacingPixels * k; }

// N.L at a center pixel under the key light (-1, 1, 2, 0) of the diffuse and ambient rows.
const double kKeyNDotL = 2 / std::sqrt(6.0);

Scene lecture_scene(const std::string& name) { return load_scene(kLectureDir + name); }

const char* method_name(ShadingMethod method) {
    return method == ShadingMethod::phong ? "phong (OpenCL kernels)" : "reference (scalar double)";
}

Frame render(const Scene& scene, ShadingMethod method) {
    RenderOptions options;
    options.method = method;
    ShadeRequest request;
    request.color = true;
    request.unclamped = true;
    request.rgba8 = true;
    return render_scene(test_runtime(), scene, options, request);
}

std::size_t index(const ShadedImage& image, int x, int y) { return std::size_t(y) * std::size_t(image.width) + std::size_t(x); }

glm::ivec3 rgb8(const ShadedImage& image, int x, int y) {
    const std::uint32_t p = image.rgba8[index(image, x, y)];
    return {int(p & 0xFFu), int(p >> 8 & 0xFFu), int(p >> 16 & 0xFFu)};
}

glm::dvec3 unclamped(const ShadedImage& image, std::size_t i) {
    return {image.unclamped_red[i], image.unclamped_green[i], image.unclamped_blue[i]};
}

// The rendered byte against the hand value, clamped to [0, 1] as the equation ends.
void check_within_one_step(const ShadedImage& image, int x, int y, const glm::dvec3& expected) {
    const glm::ivec3 got = rgb8(image, x, y);
    for (int c = 0; c < 3; ++c) {
        const double want = 255.0 * std::clamp(expected[c], 0.0, 1.0);
        INFO("pixel (" << x << ", " << y << ") channel " << "RGB"[c] << ": rendered " << got[c] << ", by hand 255 * "
                       << expected[c] << " = " << want);
        CHECK(std::abs(got[c] - want) <= 1.0);
    }
}

void check_within_one_step(const ShadedImage& image, int x, int y, double expected) {
    check_within_one_step(image, x, y, glm::dvec3(expected));
}

// The brightest 8-bit red value in sphere k's 125 x 125 square, and where it is.
struct Brightest {
    int value = -1;
    int x = 0, y = 0;
};

Brightest brightest_in_square(const ShadedImage& image, int k) {
    Brightest best;
    for (int y = 0; y < kSphereSpacingPixels; ++y)
        for (int x = kSphereSpacingPixels * k; x < kSphereSpacingPixels * (k + 1); ++x)
            if (rgb8(image, x, y).r > best.value) best = {rgb8(image, x, y).r, x, y};
    return best;
}

}  // namespace

TEST_CASE("The diffuse row is kd times N.L at each sphere's center", "[lecture]") {
    const auto method = GENERATE(ShadingMethod::phong, ShadingMethod::reference);
    INFO(method_name(method));
    const Frame frame = render(lecture_scene("01_diffuse.json"), method);
    // I = Ip kd N.L, Ip = 1, N.L = 2 / sqrt(6) (N = (0, 0, 1), L = (-1, 1, 2) / sqrt(6)).
    const double expected[] = {1 * 0.4 * kKeyNDotL, 1 * 0.55 * kKeyNDotL, 1 * 0.7 * kKeyNDotL,
                               1 * 0.85 * kKeyNDotL, 1 * 1.0 * kKeyNDotL};
    for (int k = 0; k < 5; ++k) check_within_one_step(frame.image, center_column(k), kCenterRow, expected[k]);
}

TEST_CASE("The specular row peaks at Ia ka + Ip kd N.L + Ip ks where R = V, the highlight narrowing as q grows",
          "[lecture]") {
    const auto method = GENERATE(ShadingMethod::phong, ShadingMethod::reference);
    INFO(method_name(method));
    const Frame frame = render(lecture_scene("02_specular.json"), method);
    const double qs[] = {1, 8, 32, 128, 500};
    // The peak: N = (-0.48, 0.36, 0.8) bisects L = (-0.768, 0.576, 0.28) and V = (0, 0, 1), so
    // R = V and N.L = 0.8; it is 24 pixels left of and 18 above the center, on a vertex of the
    // turned sphere (see the generator). Ia = Ip = 1, ka = 0.1, kd = 0.45, ks = 0.5.
    const int peak_dx = -24, peak_row = kCenterRow - 18;
    int previous_bright_pixels = 125 * 125 + 1;
    for (int k = 0; k < 5; ++k) {
        const double q = qs[k];
        INFO("q = " << q);
        const int peak_column = center_column(k) + peak_dx;
        check_within_one_step(frame.image, peak_column, peak_row, 1 * 0.1 + 1 * 0.45 * 0.8 + 1 * 0.5 * std::pow(1.0, q));
        // The center: N = V = (0, 0, 1), N.L = 0.28, R = 2 (N.L) N - L = (0.768, -0.576, 0.28), R.V = 0.28.
        // The sphere is turned, so this normal is interpolated; at 64 segments it is within 3e-5.
        check_within_one_step(frame.image, center_column(k), kCenterRow,
                              1 * 0.1 + 1 * 0.45 * 0.28 + 1 * 0.5 * std::pow(0.28, q));

        // Where the highlight is narrow the R = V pixel is the brightest; at q = 1 it is so broad
        // that the diffuse term pulls the brightest point toward L, past the peak's value.
        const Brightest brightest = brightest_in_square(frame.image, k);
        const int peak_value = rgb8(frame.image, peak_column, peak_row).r;
        if (q >= 8) {
            CHECK(std::abs(brightest.value - 255.0 * 0.96) <= 1.0);
        } else {
            CHECK(brightest.value > peak_value + 1);
            CHECK(brightest.x < peak_column);  // toward L, which points left and up
            CHECK(brightest.y < peak_row);
        }

        // The highlight narrows: fewer pixels get more than the brightest diffuse term (0.1 + 0.45).
        int bright_pixels = 0;
        for (int y = 0; y < 125; ++y)
            for (int x = kSphereSpacingPixels * k; x < kSphereSpacingPixels * (k + 1); ++x)
                bright_pixels += rgb8(frame.image, x, y).r > 255 * (0.1 + 0.45) + 1;
        CHECK(bright_pixels > 0);
        CHECK(bright_pixels < previous_bright_pixels);
        previous_bright_pixels = bright_pixels;
    }
}

TEST_CASE("The highlight of a colored sphere under a white light has the light's color", "[lecture]") {
    const auto method = GENERATE(ShadingMethod::phong, ShadingMethod::reference);
    INFO(method_name(method));
    const Frame frame = render(lecture_scene("02_specular_color.json"), method);
    const ShadedImage& image = frame.image;
    // Spheres: red matte, then red, green, blue and yellow plastic (ks = 1, q = 32), peak as in
    // the specular row: N.L = 0.8, R.V = 1. No ambient.
    const int peak_row = kCenterRow - 18;
    auto peak_column = [](int k) { return center_column(k) - 24; };
    check_within_one_step(image, peak_column(0), peak_row, glm::dvec3(0.7 * 0.8, 0.08 * 0.8, 0.06 * 0.8));
    const glm::dvec3 diffuse[] = {{0.7, 0.08, 0.06}, {0.1, 0.6, 0.15}, {0.1, 0.2, 0.75}, {0.75, 0.6, 0.05}};
    for (int k = 1; k < 5; ++k) {
        const glm::dvec3 expected = diffuse[k - 1] * 0.8 + glm::dvec3(1 * 1 * std::pow(1.0, 32));
        check_within_one_step(image, peak_column(k), peak_row, expected);
        const glm::ivec3 peak = rgb8(image, peak_column(k), peak_row);
        CHECK(peak.r == peak.g);  // white: the light's color, whatever the diffuse color
        CHECK(peak.g == peak.b);
    }
    // Before the clamp, what the red plastic adds to its diffuse term kd Id N.L (N.L from the
    // pixel's own interpolated normal) is the highlight Is ks (R.V)^q, with white Is and ks:
    // the same in every channel at every pixel, and 1 at the peak.
    const glm::vec3 l = glm::normalize(glm::vec3(-0.768f, 0.576f, 0.28f));
    int highlight_pixels = 0;
    for (int y = 0; y < 125; ++y)
        for (int x = kSphereSpacingPixels; x < 2 * kSphereSpacingPixels; ++x) {
            const std::size_t i = index(image, x, y);
            if (!frame.gbuffer.covered(i)) continue;
            const glm::vec3 n = glm::normalize(
                glm::vec3(frame.gbuffer.normal_x[i], frame.gbuffer.normal_y[i], frame.gbuffer.normal_z[i]));
            const glm::dvec3 highlight = unclamped(image, i) - diffuse[0] * double(std::max(glm::dot(n, l), 0.0f));
            INFO("pixel (" << x << ", " << y << ")");
            REQUIRE(std::abs(highlight.r - highlight.g) <= 1e-5);
            REQUIRE(std::abs(highlight.r - highlight.b) <= 1e-5);
            highlight_pixels += highlight.r > 0.01;
        }
    CHECK(highlight_pixels > 100);
    const glm::dvec3 at_peak = unclamped(image, index(image, peak_column(1), peak_row)) - diffuse[0] * 0.8;
    CHECK(at_peak.g == Approx(1 * 1 * std::pow(1.0, 32)).margin(1e-5));
}

TEST_CASE("Light attenuation divides by kc + kl d + kq d^2 at each light distance", "[lecture]") {
    const auto method = GENERATE(ShadingMethod::phong, ShadingMethod::reference);
    INFO(method_name(method));
    const Frame frame = render(lecture_scene("03_attenuation.json"), method);
    // Row r (top to bottom) uses (kc, kl, kq)[r]; sphere k's light stands d[k] in front of its
    // nearest point, so at the center N.L = 1 and the spot factor is 1 (exponent 0).
    // I = A ka + att Ip kd N.L, A = Ip = 1, ka = 0.1, kd = 0.9.
    const double d[] = {1, 1.375, 1.75, 2.125, 2.5};
    const double coefficients[3][3] = {{0, 0, 1}, {0.25, 0.25, 0.5}, {0, 1, 0}};
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 5; ++k) {
            const double kc = coefficients[r][0], kl = coefficients[r][1], kq = coefficients[r][2];
            INFO("kc = " << kc << ", kl = " << kl << ", kq = " << kq << ", d = " << d[k]);
            const double att = 1 / (kc + kl * d[k] + kq * d[k] * d[k]);
            check_within_one_step(frame.image, center_column(k), kCenterRow + 125 * r, 1 * 0.1 + att * 1 * 0.9 * 1);
        }
}

TEST_CASE("Depth cueing leaves s0 = sb + z0 (sf - sb) of each sphere's color at depth z0", "[lecture]") {
    const auto method = GENERATE(ShadingMethod::phong, ShadingMethod::reference);
    INFO(method_name(method));
    const Frame frame = render(lecture_scene("04_depth_cue.json"), method);
    // I = Ip kd N.L = 1 * 0.9 * 1 at every center (the light is directional along the view
    // axis), then C' = s0 I + (1 - s0) * 0 with zf = 1, zb = 0, sf = 1, sb = 0.1.
    const double expected[] = {0.9 * (0.1 + 0.9 * 1), 0.9 * (0.1 + 0.9 * 0.77), 0.9 * (0.1 + 0.9 * 0.55),
                               0.9 * (0.1 + 0.9 * 0.32), 0.9 * (0.1 + 0.9 * 0.09)};
    for (int k = 0; k < 5; ++k) check_within_one_step(frame.image, center_column(k), kCenterRow, expected[k]);
}

TEST_CASE("Ambient light adds Ia ka to the diffuse term, and alone shades a flat disk of Ia ka", "[lecture]") {
    const auto method = GENERATE(ShadingMethod::phong, ShadingMethod::reference);
    INFO(method_name(method));
    const double kas[] = {0, 0.15, 0.3, 0.45, 0.6};
    SECTION("with the diffuse term: Ia ka + Ip kd N.L, Ia = Ip = 1, kd = 0.4") {
        const Frame frame = render(lecture_scene("05_ambient.json"), method);
        const double expected[] = {1 * 0 + 1 * 0.4 * kKeyNDotL, 1 * 0.15 + 1 * 0.4 * kKeyNDotL,
                                   1 * 0.3 + 1 * 0.4 * kKeyNDotL, 1 * 0.45 + 1 * 0.4 * kKeyNDotL,
                                   1 * 0.6 + 1 * 0.4 * kKeyNDotL};
        for (int k = 0; k < 5; ++k) check_within_one_step(frame.image, center_column(k), kCenterRow, expected[k]);
    }
    SECTION("alone: every pixel of sphere k is Ia ka") {
        const Frame frame = render(lecture_scene("05_ambient_only.json"), method);
        for (int k = 0; k < 5; ++k) {
            check_within_one_step(frame.image, center_column(k), kCenterRow, 1 * kas[k]);
            int covered = 0, off = 0;
            for (int y = 0; y < 125; ++y)
                for (int x = kSphereSpacingPixels * k; x < kSphereSpacingPixels * (k + 1); ++x) {
                    const std::size_t i = index(frame.image, x, y);
                    if (!frame.gbuffer.covered(i)) continue;
                    ++covered;
                    off += std::abs(frame.image.red[i] - kas[k]) > 1e-6;
                }
            CHECK(covered > 7500);  // a disk of radius 50 pixels: about 7850
            CHECK(off == 0);
        }
    }
}

TEST_CASE("Several lights saturate each channel on its own: a red light cannot raise green", "[lecture]") {
    const auto method = GENERATE(ShadingMethod::phong, ShadingMethod::reference);
    INFO(method_name(method));
    Scene scene = lecture_scene("06_saturation.json");
    const Frame frame = render(scene, method);
    // At a center: white 0.6 from the front (N.L = 1), white 0.6 from above (N.L = 0.8), red 0.8
    // from the left (N.L = 0.8); each channel sums its own lights, then clamps to [0, 1].
    const glm::dvec3 kd[] = {{0.5, 0.5, 0.5}, {0.75, 0.75, 0.75}, {1, 1, 1}, {0, 0.9, 0.9}, {1, 0.6, 0.2}};
    for (int k = 0; k < 5; ++k) {
        const glm::dvec3 expected(kd[k].r * (0.6 * 1 + 0.6 * 0.8 + 0.8 * 0.8), kd[k].g * (0.6 * 1 + 0.6 * 0.8),
                                  kd[k].b * (0.6 * 1 + 0.6 * 0.8));
        check_within_one_step(frame.image, center_column(k), kCenterRow, expected);
    }
    // The 0.75 gray sphere: red saturates (1.29 before the clamp), green stays 0.81.
    CHECK(rgb8(frame.image, center_column(1), kCenterRow).r == 255);
    CHECK(rgb8(frame.image, center_column(1), kCenterRow).g < 255);

    // Without the red light, green and blue are the same at every pixel; red is not.
    scene.lights.pop_back();
    const Frame without_red = render(scene, method);
    int red_differs = 0;
    for (std::size_t i = 0; i < frame.image.pixel_count(); ++i) {
        INFO("pixel " << i);
        REQUIRE(frame.image.green[i] == Approx(without_red.image.green[i]).margin(1e-6));
        REQUIRE(frame.image.blue[i] == Approx(without_red.image.blue[i]).margin(1e-6));
        red_differs += std::abs(frame.image.red[i] - without_red.image.red[i]) > 0.01f;
    }
    CHECK(red_differs > 10000);
}

TEST_CASE("A spotlight lights its cone by cos(theta)^exponent and nothing outside it", "[lecture]") {
    const auto method = GENERATE(ShadingMethod::phong, ShadingMethod::reference);
    INFO(method_name(method));
    const Frame frame = render(lecture_scene("07_spotlights.json"), method);
    // Spot k hangs 2 in front of the wall (kd = 0.9) over pixel column 62 + 125 k; a wall point
    // r from its foot has cos(theta) = 2 / sqrt(r^2 + 4) for N.L and for the spot's -L.S.
    // r = 0.6 (30 pixels right) is 16.7 degrees off the axis, r = 1 (50 pixels) 26.6 degrees.
    const double cutoff[] = {10, 20, 30, 30, 30};
    const double exponent[] = {0, 0, 0, 8, 64};
    const double rs[] = {0, 0.6, 1.0};
    const int offsets[] = {0, 30, 50};
    for (int k = 0; k < 5; ++k)
        for (int s = 0; s < 3; ++s) {
            const double cos_theta = 2 / std::sqrt(rs[s] * rs[s] + 4);
            const bool inside = std::acos(cos_theta) < glm::radians(cutoff[k]);
            INFO("spot " << k << " (cutoff " << cutoff[k] << ", exponent " << exponent[k] << "), r = " << rs[s]);
            const double expected = inside ? 0.9 * cos_theta * std::pow(cos_theta, exponent[k]) : 0.0;
            check_within_one_step(frame.image, center_column(k) + offsets[s], kCenterRow, expected);
        }
}

TEST_CASE("A directional light lights every sphere alike, a positional one each from where it stands", "[lecture]") {
    const auto method = GENERATE(ShadingMethod::phong, ShadingMethod::reference);
    INFO(method_name(method));
    const Frame directional = render(lecture_scene("07_directional.json"), method);
    const Frame positional = render(lecture_scene("07_positional.json"), method);
    const double xs[] = {-5, -2.5, 0, 2.5, 5};
    for (int k = 0; k < 5; ++k) {
        INFO("sphere at x = " << xs[k]);
        // w = 0: L = (0, 0, 1) everywhere, N.L = 1 at each center. kd = 0.9.
        check_within_one_step(directional.image, center_column(k), kCenterRow, 0.9 * 1);
        // w = 1 at (0, 0, 3): from the center (x, 0, 1), L = (-x, 0, 2) / sqrt(x^2 + 4).
        check_within_one_step(positional.image, center_column(k), kCenterRow, 0.9 * 2 / std::sqrt(xs[k] * xs[k] + 4));
    }
    // Under the directional light the spheres are copies of each other, pixel for pixel.
    for (int y = 0; y < 125; ++y)
        for (int x = 0; x < kSphereSpacingPixels; ++x)
            for (int k = 1; k < 5; ++k) {
                INFO("pixel (" << x << ", " << y << ") of sphere " << k);
                REQUIRE(rgb8(directional.image, x + kSphereSpacingPixels * k, y) == rgb8(directional.image, x, y));
            }
}

TEST_CASE("Objects that share a color material differ exactly by their colors", "[lecture]") {
    const auto method = GENERATE(ShadingMethod::phong, ShadingMethod::reference);
    INFO(method_name(method));
    const Frame frame = render(lecture_scene("08_color_material.json"), method);
    const ShadedImage& image = frame.image;
    // color replaces ka and kd: I = color (A + Id N.L) + Is ks (R.V)^q with A = 0.1, Id = 0.8,
    // Is = 1, ks = 0.3, q = 16; at a center N.L = R.V = 2 / sqrt(6).
    const glm::dvec3 colors[] = {{1, 1, 1}, {0.9, 0.15, 0.1}, {0.2, 0.7, 0.25}, {0.15, 0.3, 0.9}, {0, 0, 0}};
    for (int k = 0; k < 5; ++k) {
        const glm::dvec3 expected = colors[k] * (0.1 + 0.8 * kKeyNDotL) + glm::dvec3(1 * 0.3 * std::pow(kKeyNDotL, 16));
        check_within_one_step(image, center_column(k), kCenterRow, expected);
    }
    // Everywhere, before the clamp: sphere k = black + color_k (white - black), the white sphere
    // (color 1) giving D + S and the black one (color 0) the shared highlight S alone.
    int covered = 0;
    for (int y = 0; y < 125; ++y)
        for (int x = 0; x < kSphereSpacingPixels; ++x) {
            if (!frame.gbuffer.covered(index(image, x, y))) continue;
            ++covered;
            const glm::dvec3 white = unclamped(image, index(image, x, y));
            const glm::dvec3 black = unclamped(image, index(image, x + 4 * kSphereSpacingPixels, y));
            for (int k = 1; k < 4; ++k) {
                const glm::dvec3 got = unclamped(image, index(image, x + k * kSphereSpacingPixels, y));
                const glm::dvec3 expected = black + colors[k] * (white - black);
                INFO("pixel (" << x << ", " << y << ") of sphere " << k);
                REQUIRE(got.r == Approx(expected.r).margin(1e-5));
                REQUIRE(got.g == Approx(expected.g).margin(1e-5));
                REQUIRE(got.b == Approx(expected.b).margin(1e-5));
            }
        }
    CHECK(covered > 7500);
}

TEST_CASE("A sphere above a floor casts no shadow: the floor under it is lit like the rest", "[lecture]") {
    const auto method = GENERATE(ShadingMethod::phong, ShadingMethod::reference);
    INFO(method_name(method));
    const Frame frame = render(lecture_scene("09_no_shadows.json"), method);
    // The light is straight above (directional, (0, 1, 0)), so every floor point has N.L = 1:
    // I = A ka + Id kd N.L = 0.15 * 0.6 + 1 * 0.6 * 1, the same under the sphere as anywhere.
    const double expected = 0.15 * 0.6 + 1 * 0.6 * 1;
    const glm::mat4 world_from_view = glm::inverse(frame.camera.view_from_world);
    int floor_pixels = 0, under_sphere = 0;
    for (int y = 0; y < frame.image.height; ++y)
        for (int x = 0; x < frame.image.width; ++x) {
            const std::size_t i = index(frame.image, x, y);
            if (!frame.gbuffer.covered(i)) continue;
            const glm::vec3 pos_world = world_from_view * glm::vec4(frame.gbuffer.pos_x[i], frame.gbuffer.pos_y[i],
                                                                    frame.gbuffer.pos_z[i], 1.0f);
            if (std::abs(pos_world.y) > 1e-3f) continue;  // the sphere: its lowest point is 0.6 up
            ++floor_pixels;
            // Directly below the sphere (radius 1 at x = z = 0), where a shadow would fall.
            const bool below = pos_world.x * pos_world.x + pos_world.z * pos_world.z < 1.0f;
            under_sphere += below;
            INFO("pixel (" << x << ", " << y << ") at world (" << pos_world.x << ", " << pos_world.z << ")");
            REQUIRE(frame.image.red[i] == Approx(expected).margin(1e-6));
            REQUIRE(frame.image.green[i] == Approx(expected).margin(1e-6));
            REQUIRE(frame.image.blue[i] == Approx(expected).margin(1e-6));
            if (below) check_within_one_step(frame.image, x, y, expected);
        }
    CHECK(floor_pixels > 50000);  // 57,500 at 400 x 260
    CHECK(under_sphere > 3000);   // 3,800 where a shadow would fall
}
