// Tests, shading: the half-precision G-buffer variant, its packing kernel and where it breaks.
#include "support/test_runtime.h"
#include "shading/cl_shader.h"
#include "shading/half_gbuffer_packer.h"
#include "shading/reference_shader.h"
#include "shading_conditioning.h"
#include "shading_test_support.h"

#include <catch2/catch.hpp>

#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace phongcl;
using namespace phongcl::test;

namespace {

// half's unit roundoff: round to nearest moves a value by at most 2^-11 of itself.
constexpr double kHalfRounding = 0x1p-11;

ClShaderOptions half_options() { return options_for_variant(KernelVariant::half_gbuffer); }

// glm's conversion rounds ties away from zero, vstore_half_rte to even; they differ only
// where x lies exactly halfway between two halves and glm picked the odd one.
bool glm_rounded_a_tie_up(float x, std::uint16_t glm_bits) {
    if (!std::isfinite(x) || (glm_bits & 1u) == 0 || (glm_bits & 0x7fffu) == 0) return false;
    const double above = glm::unpackHalf1x16(glm_bits);
    const double below = glm::unpackHalf1x16(std::uint16_t(glm_bits - 1u));  // one step toward zero
    return (above + below) / 2.0 == double(x);
}

// x rounded to the nearest half, ties to even, as its bit pattern.
std::uint16_t half_bits(float x) {
    const std::uint16_t bits = glm::packHalf1x16(x);
    return glm_rounded_a_tie_up(x, bits) ? std::uint16_t(bits - 1u) : bits;
}

float half_rounded(float x) { return glm::unpackHalf1x16(half_bits(x)); }

bool normal_usable(float x, float y, float z) {
    for (float c : {x, y, z})
        if (!(std::abs(c) <= PHONGCL_NORMAL_MAX)) return false;
    return std::max({std::abs(x), std::abs(y), std::abs(z)}) >= PHONGCL_NORMAL_MIN;
}

// What kernels/pack_half_gbuffer.cl stores for a normal, as floats: normalized with the
// same float operations (fma, correctly rounded sqrt and division), then rounded; (0,0,0)
// for a normal the usable-pixel rule rejects.
glm::vec3 packed_normal(float x, float y, float z) {
    if (!normal_usable(x, y, z)) return glm::vec3(0.0f);
    const float length = std::sqrt(std::fma(x, x, std::fma(y, y, z * z)));
    return glm::vec3(half_rounded(x / length), half_rounded(y / length), half_rounded(z / length));
}

// The G-buffer the half variant shades, rounded on the host.
GBuffer half_rounded(const GBuffer& g) {
    GBuffer out = g;
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
        out.pos_x[i] = half_rounded(g.pos_x[i]);
        out.pos_y[i] = half_rounded(g.pos_y[i]);
        out.pos_z[i] = half_rounded(g.pos_z[i]);
        const glm::vec3 n = packed_normal(g.normal_x[i], g.normal_y[i], g.normal_z[i]);
        out.normal_x[i] = n.x;
        out.normal_y[i] = n.y;
        out.normal_z[i] = n.z;
    }
    return out;
}

// The reference on the half-rounded G-buffer against the half variant on the float one.
ImageDifference against_rounded_reference(ClShader& kernel, const GBuffer& gbuffer, const ShadingInputs& inputs) {
    const GBuffer rounded = half_rounded(gbuffer);
    const ShadeRequest everything{true, true, true};
    ShadedImage reference, image;
    ReferenceShader().shade(rounded, inputs, everything, reference);
    kernel.shade(gbuffer, inputs, everything, image);
    const std::vector<std::uint8_t> skip = ill_conditioned_pixels(rounded, inputs, kTolerance / 2.0);
    return compare_images(reference, image, &skip);
}


double max_color_difference(const ShadedImage& a, const ShadedImage& b) {
    double worst = 0.0;
    for (std::size_t i = 0; i < a.pixel_count(); ++i)
        worst = std::max({worst, double(std::abs(a.red[i] - b.red[i])), double(std::abs(a.green[i] - b.green[i])),
                          double(std::abs(a.blue[i] - b.blue[i]))});
    return worst;
}

}  // namespace

TEST_CASE("The half-gbuffer kernel equals the reference shading the half-rounded G-buffer, for every light kind, "
          "both specular models and both viewers",
          "[kernel][half][slow]") {
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    ClShader kernel(test_runtime(), half_options());
    std::uint64_t case_seed = seed;
    for (int light_count : {1, 8, 100}) {
        ImageDifference total;
        int configuration = 0;
        for (LightKind kind : {LightKind::directional, LightKind::point, LightKind::spot, LightKind::mixed})
            for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn}) {
                RandomSceneSpec spec;
                spec.light_count = light_count;
                spec.kind = kind;
                spec.specular_model = model;
                spec.local_viewer = configuration % 2 == 1;
                spec.depth_cue = configuration % 3 == 0;
                spec.attenuation = configuration % 4 != 2;
                ++configuration;
                INFO(light_count << " " << light_kind_name(kind) << " lights, case seed " << case_seed);
                Rng rng(case_seed++);
                const GBuffer gbuffer = random_gbuffer(131, 93, rng, std::uint32_t(spec.shininess.size()));
                const ShadingInputs inputs = random_inputs(spec, rng);
                const ImageDifference diff = against_rounded_reference(kernel, gbuffer, inputs);
                CHECK(diff.non_finite == 0);
                CHECK(diff.max_color <= kTolerance);
                CHECK(diff.max_unclamped_relative <= kTolerance);
                CHECK(diff.rgba8_off_by_more == 0);
                total += diff;
            }
        INFO("pixels compared " << total.pixels << ", off by one LSB " << total.rgba8_off_by_one << ", skipped "
                                << total.skipped);
        CHECK(total.pixels > 0);
        CHECK(double(total.rgba8_off_by_one) <= 1e-4 * double(total.pixels));
        CHECK(double(total.skipped) <= 0.01 * double(total.pixels + total.skipped));
    }
}

TEST_CASE("Against the reference on the float G-buffer, the half-gbuffer kernel stays within the error half's "
          "rounding allows",
          "[kernel][half]") {
    // Bound, per colour channel, from u = 2^-11 (half's relative rounding) for a scene of
    // directional and point lights (no spots, no depth cue), materials with coefficients at
    // most 1 and shininess at most Q:
    // - A unit normal's components each move by at most u of themselves, so N moves by at
    //   most |dN| <= u and turns by about u.
    // - A position moves by |dp| <= u|p|: L toward a point light at distance d turns by up to
    //   u|p|/d <= u·r, r being the largest |p|/d of the scene; V = -p/|p| turns by up to u.
    // - N·L, a cosine between unit vectors, moves by at most the sum of their turns:
    //   u(1 + r). max(N·L, 0) is no steeper.
    // - R·V = cos(phi) with R the reflection of L: R turns by 2u + u·r, V by u, so phi moves by
    //   at most u(3 + r). |d cos^q(phi)/dphi| = q cos^(q-1) sin <= sqrt(q), so the highlight
    //   max(R·V, 0)^q moves by at most sqrt(Q)·u(3 + r): q amplifies the turn by sqrt(q), not q.
    // - Attenuation 1/(kc + kq d^2) changes by at most a factor 2·|dd|/d <= 2u·r of itself,
    //   scaling the light's whole term (its ambient, diffuse and specular colours).
    // So |error| <= sum over lights of
    //   att·(Id·u(1 + r) + Is·sqrt(Q)·u(3 + r)) + att·(Ia + Id + Is)·2u·r,
    // plus 1% for second-order terms and the float kernel's own 2^-16. The bound fails where
    // N·L crosses 0 (the highlight switches on), so pixels with |N·L| < 2u(1 + r) for some light
    // are left out, and so are the pixels float rounding alone makes ill-conditioned.
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    ClShader kernel(test_runtime(), half_options());
    std::uint64_t case_seed = seed;
    // Phong's R·V only: Blinn's H = normalize(L + V) turns by more as L nears -V.
    for (bool local_viewer : {false, true}) {
        INFO((local_viewer ? "local" : "infinite") << " viewer, case seed " << case_seed);
        Rng rng(case_seed++);
        const GBuffer gbuffer = random_gbuffer(131, 93, rng, 5);
        RandomSceneSpec spec;
        spec.light_count = 8;
        spec.kind = LightKind::directional;
        spec.local_viewer = local_viewer;
        ShadingInputs inputs = random_inputs(spec, rng);
        // Every other light becomes a point light 400 away, attenuated to about half there.
        for (std::size_t k = 1; k < inputs.lights.size(); k += 2) {
            Light& light = inputs.lights[k];
            light.position = glm::vec4(400.0f * glm::vec3(light.position), 1.0f);
            light.quadratic_attenuation = 1.0f / (400.0f * 400.0f);
        }
        double r = 0.0;
        // Float rounding's ill-conditioned pixels, on either G-buffer.
        std::vector<std::uint8_t> skip = ill_conditioned_pixels(gbuffer, inputs, kTolerance / 2.0);
        const std::vector<std::uint8_t> skip_rounded =
            ill_conditioned_pixels(half_rounded(gbuffer), inputs, kTolerance / 2.0);
        for (std::size_t i = 0; i < skip.size(); ++i) skip[i] |= skip_rounded[i];
        for (std::size_t i = 0; i < gbuffer.pixel_count(); ++i) {
            const glm::dvec3 p(gbuffer.pos_x[i], gbuffer.pos_y[i], gbuffer.pos_z[i]);
            for (const Light& light : inputs.lights)
                if (!light.is_directional())
                    r = std::max(r, glm::length(p) / glm::length(glm::dvec3(light.position) - p));
        }
        const double u = kHalfRounding;
        std::size_t switching = 0;
        for (std::size_t i = 0; i < gbuffer.pixel_count(); ++i) {
            const glm::dvec3 n =
                glm::normalize(glm::dvec3(gbuffer.normal_x[i], gbuffer.normal_y[i], gbuffer.normal_z[i]));
            const glm::dvec3 p(gbuffer.pos_x[i], gbuffer.pos_y[i], gbuffer.pos_z[i]);
            for (const Light& light : inputs.lights) {
                const glm::dvec3 l = light.is_directional() ? glm::normalize(glm::dvec3(light.position))
                                                            : glm::normalize(glm::dvec3(light.position) - p);
                if (std::abs(glm::dot(n, l)) < 2.0 * u * (1.0 + r) && gbuffer.covered(i) && !skip[i]) {
                    skip[i] = 1;
                    ++switching;
                }
            }
        }
        double q_max = 0.0;
        for (const Material& m : inputs.materials) q_max = std::max(q_max, double(m.shininess));
        double bound = 0.0;
        for (const Light& light : inputs.lights) {
            const double att = light.is_directional() ? 1.0 : 1.0 / double(light.constant_attenuation);
            const auto top = [](const glm::vec3& c) { return double(std::max({c.r, c.g, c.b})); };
            const double ia = top(light.ambient), id = top(light.diffuse), is = top(light.specular);
            bound += att * (id * u * (1.0 + r) + is * std::sqrt(q_max) * u * (3.0 + r));
            if (!light.is_directional()) bound += att * (ia + id + is) * 2.0 * u * r;
        }
        bound = 1.01 * bound + kTolerance;

        ShadedImage reference, image;
        ReferenceShader().shade(gbuffer, inputs, ShadeRequest{true, false, false}, reference);
        kernel.shade(gbuffer, inputs, ShadeRequest{true, false, false}, image);
        const ImageDifference diff = compare_images(reference, image, &skip);
        INFO("r " << r << ", bound " << bound << ", max error " << diff.max_color << ", left out " << diff.skipped
                  << " of " << gbuffer.pixel_count() << " (" << switching << " where N·L may cross 0)");
        CHECK(diff.non_finite == 0);
        CHECK(r < 0.5);
        CHECK(diff.max_color <= bound);
        CHECK(double(diff.skipped) <= 0.05 * double(gbuffer.pixel_count()));
    }
}

TEST_CASE("The half-gbuffer kernel really shades half values: it differs from the float kernel by more than float "
          "rounding",
          "[kernel][half]") {
    // The exact kernel stays within 2^-16 of the reference, so a difference above 2^-12
    // between the two kernels can only come from the half G-buffer.
    const std::uint64_t seed = random_seed();
    INFO(replay_hint(seed));
    Rng rng(seed);
    RandomSceneSpec spec;
    const GBuffer gbuffer = random_gbuffer(64, 64, rng, std::uint32_t(spec.shininess.size()));
    const ShadingInputs inputs = random_inputs(spec, rng);
    ClShader exact(test_runtime()), half(test_runtime(), half_options());
    ShadedImage float_image, half_image;
    exact.shade(gbuffer, inputs, ShadeRequest{}, float_image);
    half.shade(gbuffer, inputs, ShadeRequest{}, half_image);
    const double difference = max_color_difference(float_image, half_image);
    INFO("largest difference " << difference);
    CHECK(difference > 0x1p-12);
    CHECK(half.name() == "opencl-half-gbuffer");
    CHECK(half.last_build_options().find("-DPHONGCL_HALF_GBUFFER") != std::string::npos);
    CHECK(exact.last_build_options().find("-DPHONGCL_HALF_GBUFFER") == std::string::npos);
    CHECK(half.last_kernel_seconds() > 0.0);
    CHECK(half.last_packing_seconds() > 0.0);
    CHECK(exact.last_packing_seconds() == 0.0);
    CHECK(kernel_variant_from_name("half-gbuffer") == KernelVariant::half_gbuffer);
}

TEST_CASE("On hostile G-buffers the half-gbuffer kernel gives finite outputs in range, and the reference's on the "
          "half-rounded G-buffer",
          "[kernel][half]") {
    ClShader kernel(test_runtime(), half_options());
    for_each_hostile_case([&](const GBuffer& gbuffer, const ShadingInputs& inputs) {
        ShadedImage image;
        kernel.shade(gbuffer, inputs, ShadeRequest{true, true, true}, image);
        CHECK(all_finite(image));
        CHECK(colors_in_range(image));
        const ImageDifference diff = against_rounded_reference(kernel, gbuffer, inputs);
        CHECK(diff.max_color <= kTolerance);
        CHECK(diff.rgba8_off_by_more == 0);
    });
}

TEST_CASE("Positions beyond half's range make the pixel unusable: emission and global ambient only", "[kernel][half]") {
    // 65504 is the largest half; round to nearest sends 65520 and above to Inf. The float
    // kernel lights all of these, up to PHONGCL_POSITION_MAX = 2^60.
    ShadingInputs inputs;
    inputs.light_model.ambient = glm::vec3(0.25f, 0.5f, 0.125f);
    Material m;
    m.ambient = glm::vec3(0.5f);
    m.diffuse = glm::vec3(0.75f);
    m.specular = glm::vec3(0.5f);
    m.shininess = 8.0f;
    m.emission = glm::vec3(0.0625f, 0.03125f, 0.125f);
    inputs.materials.push_back(m);
    Light sun;
    sun.position = glm::vec4(glm::normalize(glm::vec3(0.3f, 0.4f, 1.0f)), 0.0f);
    sun.ambient = glm::vec3(0.1f);
    inputs.lights.push_back(sun);
    Light lamp;
    lamp.position = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    lamp.diffuse = glm::vec3(0.3f);
    inputs.lights.push_back(lamp);
    inputs.far = 1e7f;

    const glm::vec3 facing(0.0f, 0.0f, 1.0f);
    const std::vector<Sample> beyond = {{{70000.0f, 0.0f, -1.0f}, facing},
                                        {{0.0f, -65520.0f, -1.0f}, facing},
                                        {{0.0f, 0.0f, -1e6f}, facing},
                                        {{1e15f, 1.0f, -1.0f}, facing}};
    const std::vector<Sample> within = {{{65504.0f, 0.0f, -1.0f}, facing}, {{0.0f, 65519.0f, -1.0f}, facing},
                                        {{0.0f, 0.0f, -60000.0f}, facing}};
    std::vector<Sample> samples = beyond;
    samples.insert(samples.end(), within.begin(), within.end());
    const GBuffer gbuffer = gbuffer_of(samples);

    ClShader half(test_runtime(), half_options()), exact(test_runtime());
    ShadedImage half_image, float_image;
    const ShadeRequest everything{true, true, true};
    half.shade(gbuffer, inputs, everything, half_image);
    exact.shade(gbuffer, inputs, everything, float_image);
    CHECK(all_finite(half_image));
    const glm::vec3 unusable = m.emission + m.ambient * inputs.light_model.ambient;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        INFO("pixel " << i << " at (" << samples[i].pos_view.x << ", " << samples[i].pos_view.y << ", "
                      << samples[i].pos_view.z << ")");
        const glm::vec3 half_color(half_image.red[i], half_image.green[i], half_image.blue[i]);
        const glm::vec3 float_color(float_image.red[i], float_image.green[i], float_image.blue[i]);
        // The float kernel lights every one: the sun's ambient is there at least.
        CHECK(glm::length(float_color - unusable) > 0.05f);
        if (i < beyond.size()) {
            CHECK(glm::length(half_color - unusable) <= 0x1p-20f);
            CHECK(half_image.rgba8[i] == pack_rgba8(unusable.r, unusable.g, unusable.b));
        } else {
            CHECK(glm::length(half_color - unusable) > 0.05f);
        }
    }
}

TEST_CASE("The packing kernel rounds to the nearest half as glm does, ties to even, and stores unit normals",
          "[kernel][half]") {
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<float> values = {0.0f, -0.0f, 1.0f, -1.0f, 0x1p-24f, -0x1p-24f, 0x1p-25f, 0x1.8p-25f, 0x1p-14f,
                                 0x1.ff8p-15f, 3.0f * 0x1p-24f, 0x1.4p-20f, 65504.0f, -65504.0f, 65519.0f, 65520.0f,
                                 -65520.0f, 65536.0f, 1e30f, inf, -inf, std::numeric_limits<float>::denorm_min(),
                                 std::numeric_limits<float>::min(), std::numeric_limits<float>::max(),
                                 // ties: 1 + 2^-11 lies halfway between 1 and 1 + 2^-10
                                 1.0f + 0x1p-11f, 1.0f + 3.0f * 0x1p-11f, -(2.0f + 0x1p-10f), 0x1.002p-14f,
                                 std::numeric_limits<float>::quiet_NaN()};
    Rng rng(20261213);
    std::uniform_real_distribution<float> mantissa(1.0f, 2.0f);
    std::uniform_int_distribution<int> exponent(-30, 17);
    while (values.size() < 4000) {
        const float x = std::ldexp(mantissa(rng), exponent(rng));
        values.push_back(values.size() % 2 ? x : -x);
    }
    GBuffer g(int(values.size()), 1);
    for (std::size_t i = 0; i < values.size(); ++i) {
        g.pos_x[i] = values[i];
        g.pos_y[i] = values[values.size() - 1 - i];
        g.pos_z[i] = -values[i];
        // Normals of every length the usable-pixel rule allows, and some it does not.
        const float length = std::ldexp(mantissa(rng), exponent(rng) * 3 - 5);
        g.normal_x[i] = length * (mantissa(rng) - 1.5f);
        g.normal_y[i] = length * (mantissa(rng) - 1.5f);
        g.normal_z[i] = i % 97 == 0 ? std::numeric_limits<float>::quiet_NaN() : length * (mantissa(rng) - 1.5f);
    }
    HalfGBufferPacker packer(test_runtime());
    packer.pack(g);
    CHECK(packer.last_seconds() > 0.0);

    std::size_t ties = 0, compared = 0;
    const AlignedVector<float>* positions[] = {&g.pos_x, &g.pos_y, &g.pos_z};
    for (int plane = 0; plane < 3; ++plane) {
        const std::vector<std::uint16_t> bits = packer.read_plane(plane);
        for (std::size_t i = 0; i < values.size(); ++i) {
            const float x = (*positions[plane])[i];
            const std::uint16_t glm_bits = glm::packHalf1x16(x);
            INFO("plane " << plane << ", value " << x << " (" << std::hexfloat << x << std::defaultfloat
                          << "), kernel " << bits[i] << ", glm " << glm_bits);
            ++compared;
            if (glm_rounded_a_tie_up(x, glm_bits)) {
                ++ties;
                REQUIRE(bits[i] == glm_bits - 1u);
            } else {
                REQUIRE(bits[i] == glm_bits);
            }
        }
    }
    CHECK(compared == 3 * values.size());
    CHECK(ties >= 3);  // the three listed ties at least
    const std::uint16_t nan_bits = glm::packHalf1x16(std::numeric_limits<float>::quiet_NaN());
    CHECK(((nan_bits & 0x7c00u) == 0x7c00u && (nan_bits & 0x03ffu) != 0));  // glm's NaN is a NaN

    const std::vector<std::uint16_t> nx = packer.read_plane(3), ny = packer.read_plane(4), nz = packer.read_plane(5);
    std::size_t unusable = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
        const glm::vec3 expected = packed_normal(g.normal_x[i], g.normal_y[i], g.normal_z[i]);
        INFO("normal " << i << " (" << g.normal_x[i] << ", " << g.normal_y[i] << ", " << g.normal_z[i] << ")");
        REQUIRE(nx[i] == half_bits(expected.x));
        REQUIRE(ny[i] == half_bits(expected.y));
        REQUIRE(nz[i] == half_bits(expected.z));
        const glm::vec3 stored(glm::unpackHalf1x16(nx[i]), glm::unpackHalf1x16(ny[i]), glm::unpackHalf1x16(nz[i]));
        if (expected == glm::vec3(0.0f)) {
            ++unusable;
        } else {
            CHECK(std::abs(glm::length(stored) - 1.0f) <= 3.0f * float(kHalfRounding));
        }
    }
    CHECK(unusable > values.size() / 97);  // the NaN ones and lengths beyond 2^40 or below 2^-40
    CHECK(unusable < values.size() * 3 / 4);
}

TEST_CASE("The packer keeps its device buffers while the pixel count stays the same", "[kernel][half]") {
    HalfGBufferPacker packer(test_runtime());
    const GBuffer small(32, 8), large(64, 8);
    packer.pack(small);
    const cl::Buffer first = packer.planes()[0];  // held, so no new buffer can take its handle
    packer.pack(small);
    CHECK(packer.planes()[0]() == first());
    packer.pack(large);
    CHECK(packer.planes()[0]() != first());
    CHECK(packer.read_plane(0).size() == large.pixel_count());
}
