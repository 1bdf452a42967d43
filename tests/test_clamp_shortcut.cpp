// Tests, shading: the clamp shortcut (PHONGCL_CLAMP_SHORTCUT, kernels/shade_phong.cl), which
// stops a work-item's light sums once every lit pixel has saturated: where the host plans it,
// where the sums stop, and that the image stays the dense kernel's bit for bit.
#include "shading/cl_shader.h"
#include "shading/kernel_plan.h"
#include "shading_test_support.h"
#include "support/test_runtime.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

using namespace phongcl;
using namespace phongcl::test;

namespace {

constexpr unsigned kCheck = PHONGCL_CLAMP_CHECK_LIGHTS;
constexpr const char* kShortcut = "PHONGCL_CLAMP_SHORTCUT";

bool defines(const std::string& options, const std::string& name) {
    const std::string padded = options + " ";
    return padded.find(" -D" + name + " ") != std::string::npos || padded.find(" -D" + name + "=") != std::string::npos;
}

std::string options_for(const ShadingInputs& inputs, ShadeRequest request = {}, ClShaderOptions options = {}) {
    return plan_shading_kernel(inputs, request, options, 64 * 1024).build_options;
}

Light directional(float diffuse) {
    Light light;
    light.position = {0, 0, 1, 0};
    light.diffuse = glm::vec3(diffuse);
    light.specular = glm::vec3(0.0f);
    return light;
}

// `count` white directional lights of `diffuse` each, facing a pixel whose normal is +z, on a
// material with kd = 1: the sum after n of them is n·diffuse, exactly when diffuse is 2^-k.
ShadingInputs head_on(int count, float diffuse) {
    ShadingInputs inputs = white_diffuse_inputs();
    for (int k = 0; k < count; ++k) inputs.lights.push_back(directional(diffuse));
    return inputs;
}

ClShaderOptions with_extra(const std::string& extra, LightCulling culling = LightCulling::off, double budget = 0.0) {
    ClShaderOptions o;
    o.extra_build_options = extra;
    o.culling = culling;
    o.error_budget = budget;
    return o;
}

bool bit_identical(const ShadedImage& a, const ShadedImage& b) {
    return a.red == b.red && a.green == b.green && a.blue == b.blue && a.unclamped_red == b.unclamped_red &&
           a.unclamped_green == b.unclamped_green && a.unclamped_blue == b.unclamped_blue && a.rgba8 == b.rgba8;
}

}  // namespace

TEST_CASE("The clamp shortcut is planned only where it keeps the image and can fire", "[clamp-shortcut][kernel]") {
    // 2K lights of 1/K each saturate the kd = 1 material twice over.
    ShadingInputs bright = head_on(int(2 * kCheck), 1.0f / float(kCheck));
    CHECK(defines(options_for(bright), kShortcut));

    SECTION("not when the unclamped sum is written, which it would cut short") {
        CHECK_FALSE(defines(options_for(bright, ShadeRequest{true, true, true}), kShortcut));
        CHECK(defines(options_for(bright, ShadeRequest{true, false, true}), kShortcut));
    }
    SECTION("not without a check point: PHONGCL_CLAMP_CHECK_LIGHTS lights or fewer") {
        CHECK_FALSE(defines(options_for(head_on(int(kCheck), 1.0f)), kShortcut));
        CHECK(defines(options_for(head_on(int(kCheck) + 1, 1.0f)), kShortcut));
    }
    SECTION("not where no material can reach 1 in all three channels, and only just where one can") {
        // 2K lights of 1/(4K): at most a half in every channel, however the pixel faces them.
        CHECK_FALSE(defines(options_for(head_on(int(2 * kCheck), 0.25f / float(kCheck))), kShortcut));
        ShadingInputs blue_short = bright;
        blue_short.materials[0].diffuse = glm::vec3(1.0f, 1.0f, 0.25f);  // blue reaches a half
        CHECK_FALSE(defines(options_for(blue_short), kShortcut));
        blue_short.materials[0].emission = glm::vec3(0.0f, 0.0f, 0.5f);  // and now 1
        CHECK(defines(options_for(blue_short), kShortcut));
        // Positional lights without a constant term can reach the 2^64 cap at the surface.
        ShadingInputs dim_points = head_on(0, 0.0f);
        for (unsigned k = 0; k <= kCheck; ++k) {
            Light point = directional(1e-6f);
            point.position = {0, 0, 1, 1};
            point.constant_attenuation = 0.0f;
            point.quadratic_attenuation = 1.0f;
            dim_points.lights.push_back(point);
        }
        CHECK(defines(options_for(dim_points), kShortcut));
        for (Light& l : dim_points.lights) l.constant_attenuation = 1e7f;  // att <= 1e-7 everywhere
        CHECK_FALSE(defines(options_for(dim_points), kShortcut));
    }
    SECTION("not where a sum could overflow to Inf, where 0 times it is NaN") {
        ShadingInputs huge = bright;
        huge.lights.back().diffuse = glm::vec3(1e38f);
        CHECK_FALSE(defines(options_for(huge), kShortcut));
        huge.lights.back().diffuse = glm::vec3(1e36f);  // finite with room to spare
        CHECK(defines(options_for(huge), kShortcut));
    }
    SECTION("not in the unspecialized program, which stays one program whatever the lights") {
        ClShaderOptions generic;
        generic.specialize = false;
        CHECK_FALSE(defines(options_for(bright, {}, generic), kShortcut));
    }
    SECTION("not when the options turn it off") {
        ClShaderOptions off;
        off.clamp_shortcut = false;
        CHECK_FALSE(defines(options_for(bright, {}, off), kShortcut));
    }
}

// The shortcut forced on beside the unclamped output (which the host never plans together)
// writes the sum as it was where the work-item stopped, so the unclamped planes show where each
// work-item's sums stopped, and the colour planes must still be the dense ones.
TEST_CASE("The sums stop at the first check where every lit pixel has all three channels at 1", "[clamp-shortcut][opencl]") {
    const float nan = std::nanf("");
    const std::uint32_t kSaturating = 0, kBlueJustShort = 1, kBlueHalf = 2, kDim = 3;
    const glm::vec3 pixel(0.0f, 0.0f, -5.0f), facing(0.0f, 0.0f, 1.0f);
    // Five work-items of 16 pixels.
    std::vector<Sample> samples;
    auto item = [&](std::uint32_t material, int odd_lane = -1, std::uint32_t odd_material = 0) {
        for (int lane = 0; lane < 16; ++lane)
            samples.push_back({pixel, facing, lane == odd_lane ? odd_material : material});
    };
    item(kSaturating);                    // stops
    item(kSaturating, 9, kBlueJustShort); // one lane's blue is 1 - 2^-24 at the check: goes on
    item(kSaturating);                    // stops: its unlit lanes (below) do not count
    for (int lane = 8; lane < 16; ++lane) {
        Sample& s = samples[32 + std::size_t(lane)];
        if (lane < 12) s.material = PHONGCL_BACKGROUND;
        else s.normal_view = lane < 14 ? glm::vec3(0.0f) : glm::vec3(nan);  // unusable: emission and ambient only
    }
    item(kSaturating, 3, kBlueHalf);      // one lane saturates red and green only: goes on
    item(kDim);                           // a half at the check: goes on
    const GBuffer g = gbuffer_of(samples);

    const float share = 1.0f / float(kCheck);
    // The four materials, from material 0's coefficient of 1 (kd, or ks for highlights).
    auto lane_inputs = [&](ShadingInputs inputs, glm::vec3 Material::*coefficient = &Material::diffuse) {
        Material just_short = inputs.materials[0], half_blue = just_short, dim = just_short;
        (just_short.*coefficient).b = 1.0f - 0x1p-24f;
        (half_blue.*coefficient).b = 0.5f;
        dim.*coefficient = glm::vec3(0.5f);
        inputs.materials = {inputs.materials[0], just_short, half_blue, dim};
        return inputs;
    };

    struct Scenario {
        const char* name;
        ShadingInputs inputs;
        unsigned stop;  // the light count at which the saturating work-items stop
        float partial;  // their unclamped value there
        bool gray_highlights = false;
    };
    std::vector<Scenario> scenarios;
    {
        // K directional lights reach exactly 1; then point and spot lights (later loops) above
        // the pixels, which the stopped work-items never sum.
        ShadingInputs inputs = lane_inputs(head_on(int(kCheck), share));
        for (int k = 0; k < 6; ++k) {
            Light l = directional(share);
            l.position = {0.1f * float(k), 0.0f, -3.0f, 1.0f};
            if (k >= 3) {
                l.spot_cutoff = 60.0f;
                l.spot_direction = {0, 0, -1};
            }
            inputs.lights.push_back(l);
        }
        scenarios.push_back({"a check between loops, later loops skipped", inputs, kCheck, 1.0f});
        // 2.5 K directional lights of 1/(2K): a half at the first check, exactly 1 at the second.
        scenarios.push_back({"a check inside the loop", lane_inputs(head_on(int(5 * kCheck / 2), share / 2.0f)),
                             2 * kCheck, 1.0f});
        // Highlights only, from white lights: the kernel sums one channel of them
        // (PHONGCL_GRAY_SPECULAR), and the check must read it for all three. Head-on, L·M = 1
        // and s^32 = 1 exactly.
        ShadingInputs highlights = head_on(0, 0.0f);
        highlights.materials[0].diffuse = glm::vec3(0.0f);
        highlights.materials[0].specular = glm::vec3(1.0f);
        highlights.materials[0].shininess = 32.0f;
        for (unsigned k = 0; k < 3 * kCheck / 2; ++k) {
            Light l = directional(0.0f);
            l.specular = glm::vec3(share);
            highlights.lights.push_back(l);
        }
        scenarios.push_back({"highlights of white lights", lane_inputs(highlights, &Material::specular), kCheck, 1.0f,
                             true});
    }

    for (const Scenario& scenario : scenarios)
        for (LightCulling culling : {LightCulling::off, LightCulling::always}) {
            INFO(scenario.name << ", stopping at " << scenario.stop << " lights"
                               << (culling == LightCulling::always ? ", light lists" : ", dense"));
            const ShadeRequest everything{true, true, true};
            ClShader forced(test_runtime(), with_extra(std::string("-D") + kShortcut, culling));
            ClShader plain(test_runtime(), with_extra("", culling));
            ShadedImage stopped, dense;
            forced.shade(g, scenario.inputs, everything, stopped);
            plain.shade(g, scenario.inputs, everything, dense);
            REQUIRE_FALSE(defines(plain.last_build_options(), kShortcut));
            if (scenario.gray_highlights) REQUIRE(defines(forced.last_build_options(), "PHONGCL_GRAY_SPECULAR"));
            if (culling == LightCulling::always) REQUIRE(forced.last_culling().culled);
            CHECK(stopped.red == dense.red);
            CHECK(stopped.green == dense.green);
            CHECK(stopped.blue == dense.blue);
            CHECK(stopped.rgba8 == dense.rgba8);
            for (std::size_t i = 0; i < g.pixel_count(); ++i) {
                INFO("pixel " << i << " (work-item " << i / 16 << ")");
                const std::size_t work_item = i / 16;
                const bool lit = g.material[i] != PHONGCL_BACKGROUND &&
                                 glm::vec3(g.normal_x[i], g.normal_y[i], g.normal_z[i]) == facing;
                const bool stops = work_item == 0 || work_item == 2;
                if (stops && lit) {
                    CHECK(stopped.unclamped_red[i] == scenario.partial);
                    CHECK(stopped.unclamped_green[i] == scenario.partial);
                    CHECK(stopped.unclamped_blue[i] == scenario.partial);
                    CHECK(dense.unclamped_red[i] > scenario.partial);  // the lights after the stop add
                } else {
                    CHECK(stopped.unclamped_red[i] == dense.unclamped_red[i]);
                    CHECK(stopped.unclamped_green[i] == dense.unclamped_green[i]);
                    CHECK(stopped.unclamped_blue[i] == dense.unclamped_blue[i]);
                }
            }
            // Work-items 1 and 3 went on past the check although 15 of their lanes were at 1.
            CHECK(dense.unclamped_red[16] > scenario.partial);
            CHECK(dense.unclamped_blue[16 + 9] > 1.0f);
        }
}

namespace {

float uniform(Rng& rng, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }

glm::vec3 random_direction(Rng& rng) {
    for (;;) {
        const glm::vec3 v(uniform(rng, -1.0f, 1.0f), uniform(rng, -1.0f, 1.0f), uniform(rng, -1.0f, 1.0f));
        const float length = glm::length(v);
        if (length > 0.1f && length <= 1.0f) return v / length;
    }
}

// A sphere of radius 2 four units ahead filling most of the frame, materials in bands of
// rows, the corners background, and a pixel in 100 with a random normal (of any direction and
// length, as on a silhouette).
GBuffer sphere_gbuffer(int width, int height, Rng& rng, std::uint32_t material_count) {
    GBuffer g(width, height);
    const glm::vec3 center(0.0f, 0.0f, -4.0f);
    std::uniform_int_distribution<int> hundred(0, 99);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float u = 2.2f * (x + 0.5f) / width - 1.1f, v = 1.1f - 2.2f * (y + 0.5f) / height;
            if (u * u + v * v >= 1.0f) continue;
            glm::vec3 n(u, v, std::sqrt(1.0f - u * u - v * v));
            const glm::vec3 p = center + 2.0f * n;
            if (hundred(rng) == 0) n = 3.0f * glm::vec3(uniform(rng, -1.0f, 1.0f), uniform(rng, -1.0f, 1.0f), uniform(rng, -1.0f, 1.0f));
            g.set(std::size_t(y) * width + x, p, n, std::uint32_t(y / 8) % material_count);
        }
    return g;
}

// random_inputs' 48 mixed lights, colours and materials, with the lights moved in front of the
// sphere and brightened so that much of it saturates and the rest does not.
ShadingInputs bright_inputs(Rng& rng, SpecularModel model, bool local_viewer, bool gray_specular) {
    RandomSceneSpec spec;
    spec.light_count = 48;
    spec.specular_model = model;
    spec.local_viewer = local_viewer;
    spec.depth_cue = true;
    spec.shininess = {1.0f, 32.0f, 300.0f};
    ShadingInputs inputs = random_inputs(spec, rng);
    const float bright = 5.0f;  // a fifth to four fifths of the work-items stop (seeds 1-3 measured)
    const glm::vec3 center(0.0f, 0.0f, -4.0f);
    for (Material& m : inputs.materials) m.diffuse = 0.3f + 0.7f * m.diffuse;  // no channel that never saturates
    for (Light& l : inputs.lights) {
        glm::vec3 toward = random_direction(rng);
        toward.z = std::fabs(toward.z) + 0.5f;
        toward = glm::normalize(toward);
        if (l.is_directional()) l.position = glm::vec4(toward, 0.0f);
        else l.position = glm::vec4(center + uniform(rng, 2.5f, 6.0f) * toward, 1.0f);
        if (l.is_spot()) l.spot_direction = glm::normalize(center + 1.5f * random_direction(rng) - glm::vec3(l.position));
        l.diffuse *= bright;
        l.specular = gray_specular ? glm::vec3(bright * l.specular.r) : bright * l.specular;
    }
    return inputs;
}

// The share of covered pixels whose unclamped sum is >= 1 in every channel.
double saturated_share(const GBuffer& g, const ShadedImage& image) {
    std::size_t covered = 0, saturated = 0;
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
        if (g.material[i] == PHONGCL_BACKGROUND) continue;
        ++covered;
        saturated += image.unclamped_red[i] >= 1.0f && image.unclamped_green[i] >= 1.0f && image.unclamped_blue[i] >= 1.0f;
    }
    return double(saturated) / double(covered);
}

// The share of work-items with a lit pixel whose sums stopped early: some pixel's unclamped
// sum differs from the dense one (the lights after the stop add to it).
double stopped_share(const GBuffer& g, const ShadedImage& dense, const ShadedImage& stopped) {
    std::size_t items = 0, stopped_items = 0;
    for (std::size_t first = 0; first < g.pixel_count(); first += 16) {
        bool covered = false, differs = false;
        for (std::size_t i = first; i < std::min(first + 16, g.pixel_count()); ++i) {
            covered |= g.material[i] != PHONGCL_BACKGROUND;
            differs |= dense.unclamped_red[i] != stopped.unclamped_red[i] ||
                       dense.unclamped_green[i] != stopped.unclamped_green[i] ||
                       dense.unclamped_blue[i] != stopped.unclamped_blue[i];
        }
        items += covered;
        stopped_items += differs;
    }
    return double(stopped_items) / double(items);
}

}  // namespace

namespace {

struct BitForBitCase {
    KernelVariant variant;
    SpecularModel model;
    bool local_viewer, gray_specular;
};

// One case of the bit-for-bit check: where the sums stop on a bright sphere (some work-items
// stop, some do not), then the image with the shortcut against the same shader without it,
// dense and with light lists at E = 0 and E > 0.
void check_bit_for_bit(const BitForBitCase& c, Rng& rng) {
    const ShadeRequest clamped{true, false, true};
    INFO(kernel_variant_name(c.variant) << (c.model == SpecularModel::blinn ? ", Blinn" : ", Phong")
                                        << (c.local_viewer ? ", local viewer" : "")
                                        << (c.gray_specular ? ", gray highlights" : ""));
    const ShadingInputs inputs = bright_inputs(rng, c.model, c.local_viewer, c.gray_specular);
    const GBuffer g = sphere_gbuffer(97, 61, rng, std::uint32_t(inputs.materials.size()));  // 97: items straddle rows
    {
        // Where the sums stopped: the shortcut forced on beside the unclamped output.
        ClShaderOptions dense = options_for_variant(c.variant), forced = dense;
        forced.extra_build_options = std::string("-D") + kShortcut;
        ClShader probe(test_runtime(), dense), stopping(test_runtime(), forced);
        ShadedImage sums, stopped_sums;
        const ShadeRequest unclamped{false, true, false};
        probe.shade(g, inputs, unclamped, sums);
        stopping.shade(g, inputs, unclamped, stopped_sums);
        const double share = stopped_share(g, sums, stopped_sums);
        INFO("saturated pixels " << saturated_share(g, sums) << ", work-items stopped " << share);
        // Both kinds, so that the comparisons below see stopped sums and whole ones: at least
        // seven of the frame's 370 work-items each way (a random scene's share runs from
        // about 0.09 up; 0.1 here failed under seed 6732615754471163723).
        CHECK(share > 0.02);
        CHECK(share < 0.98);
    }
    // Dense, then light lists at E = 0 and E > 0, each against the same shader with the
    // option taken back out.
    const std::pair<LightCulling, double> modes[] = {
        {LightCulling::off, 0.0}, {LightCulling::always, 0.0}, {LightCulling::always, 1.0 / 255.0}};
    for (const auto& [culling, budget] : modes) {
        INFO((culling == LightCulling::off ? "dense" : "light lists") << ", E = " << budget);
        ClShaderOptions with = with_extra("", culling, budget), without = with;
        without.clamp_shortcut = false;
        with.variant = without.variant = c.variant;
        ClShader shortcut(test_runtime(), with), full(test_runtime(), without);
        ShadedImage a, b;
        shortcut.shade(g, inputs, clamped, a);
        full.shade(g, inputs, clamped, b);
        REQUIRE(defines(shortcut.last_build_options(), kShortcut));
        REQUIRE_FALSE(defines(full.last_build_options(), kShortcut));
        if (culling == LightCulling::always) {
            REQUIRE(shortcut.last_culling().culled);
            CHECK(shortcut.last_culling().mean_kept_fraction == full.last_culling().mean_kept_fraction);
        }
        CHECK(bit_identical(a, b));
    }
}

}  // namespace

TEST_CASE("With the clamp shortcut the image is the dense image bit for bit", "[clamp-shortcut][opencl]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    Rng rng(seed);
    const ShadeRequest clamped{true, false, true};
    check_bit_for_bit({KernelVariant::exact, SpecularModel::phong, false, false}, rng);
    // G-buffers full of NaN, Inf, zeros and denormals: the unusable lanes must not hold a
    // work-item back, nor change.
    const ShadingInputs inputs = bright_inputs(rng, SpecularModel::phong, false, false);
    const GBuffer g = hostile_gbuffer(97, 61, rng, std::uint32_t(inputs.materials.size()));
    ClShaderOptions without;
    without.clamp_shortcut = false;
    ClShader shortcut(test_runtime(), ClShaderOptions{}), full(test_runtime(), without);
    ShadedImage a, b;
    shortcut.shade(g, inputs, clamped, a);
    full.shade(g, inputs, clamped, b);
    REQUIRE(defines(shortcut.last_build_options(), kShortcut));
    CHECK(bit_identical(a, b));
}

TEST_CASE("Where a sum overflows after the check, the shortcut would change the image: the host leaves it out",
          "[clamp-shortcut][opencl]") {
    // Emission 1 saturates every channel from the start; after the first check two lights of
    // diffuse 3e38 take the diffuse sum to Inf, and kd = 0 times Inf is NaN, which the dense
    // kernel's clamp makes 0 (the double reference gives 1).
    ShadingInputs inputs = head_on(int(kCheck), 0.0f);
    inputs.materials[0].diffuse = glm::vec3(0.0f);
    inputs.materials[0].emission = glm::vec3(1.0f);
    for (int k = 0; k < 2; ++k) inputs.lights.push_back(directional(3e38f));
    const GBuffer g = gbuffer_of(std::vector<Sample>(16, Sample{{0, 0, -5}, {0, 0, 1}, 0}));
    ClShader planned(test_runtime(), with_extra("")), forced(test_runtime(), with_extra(std::string("-D") + kShortcut));
    ShadedImage a, b;
    planned.shade(g, inputs, ShadeRequest{}, a);
    forced.shade(g, inputs, ShadeRequest{}, b);
    CHECK_FALSE(defines(planned.last_build_options(), kShortcut));
    CHECK(b.red[0] == 1.0f);  // stopped at the check, before the overflow
    CHECK(a.red != b.red);
}

// The other variants, Blinn, the local viewer and gray highlights: each builds six programs,
// so the sweep runs with the slow set.
TEST_CASE("With the clamp shortcut the image is the dense image bit for bit in every variant",
          "[clamp-shortcut][opencl][slow]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    Rng rng(seed);
    const BitForBitCase cases[] = {
        {KernelVariant::exact, SpecularModel::blinn, true, true},
        {KernelVariant::fast_math, SpecularModel::phong, false, true},
        {KernelVariant::power_exp2_log2, SpecularModel::phong, true, false},
    };
    for (const BitForBitCase& c : cases) check_bit_for_bit(c, rng);
}
