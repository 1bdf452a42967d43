// Benchmarks, the plain C++ peer: against the double reference on random G-buffers.
#include "bench/accuracy.h"
#include "bench/cpp_loop_shader.h"
#include "bench/synthetic.h"
#include "shading/reference_shader.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

using namespace phongcl;
using namespace phongcl::bench;

namespace {

// The synthetic G-buffer made harder: every 7th normal flipped away from the viewer, every
// 5th nearly perpendicular to the view (grazing), every 13th pixel background.
GBuffer hard_gbuffer(int width, int height, int materials, std::uint64_t seed) {
    GBuffer g = make_synthetic_gbuffer(width, height, materials, seed);
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
        if (i % 7 == 3) {
            g.normal_x[i] = -g.normal_x[i];
            g.normal_y[i] = -g.normal_y[i];
            g.normal_z[i] = -g.normal_z[i];
        } else if (i % 5 == 1) {
            g.normal_z[i] = 1e-3f;
        }
        if (i % 13 == 5) g.material[i] = PHONGCL_BACKGROUND;
    }
    return g;
}

struct Comparison {
    AccuracyMetrics metrics;
    std::size_t beyond_tolerance = 0;  // covered pixels with a channel further than the tolerance
    std::size_t beyond_one_lsb = 0;    // covered pixels whose 8-bit channel differs by more than 1
};

Comparison compare(const ShadedImage& test, const ShadedImage& reference, const GBuffer& g, double tolerance) {
    Comparison c;
    c.metrics = measure_accuracy(test, reference, g);
    for (std::size_t i = 0; i < g.pixel_count(); ++i) {
        if (!g.covered(i)) {
            REQUIRE(test.red[i] == reference.red[i]);
            continue;
        }
        const float t[3] = {test.red[i], test.green[i], test.blue[i]};
        const float r[3] = {reference.red[i], reference.green[i], reference.blue[i]};
        bool beyond = false, beyond_lsb = false;
        for (int ch = 0; ch < 3; ++ch) {
            REQUIRE(std::isfinite(t[ch]));
            beyond = beyond || std::abs(double(t[ch]) - double(r[ch])) > tolerance;
            beyond_lsb = beyond_lsb || std::abs(int(quantize_unorm8(t[ch])) - int(quantize_unorm8(r[ch]))) > 1;
        }
        c.beyond_tolerance += beyond;
        c.beyond_one_lsb += beyond_lsb;
    }
    return c;
}

}  // namespace

TEST_CASE("C++ loop: within 2^-16 of the double reference for up to 100 lights of every kind and model", "[bench]") {
    const double tolerance = std::ldexp(1.0, -16);
    const int materials = 6;
    std::uint64_t seed = 1000;
    for (LightKind kind : {LightKind::point, LightKind::directional, LightKind::spot}) {
        for (int lights : {1, 8, 100}) {
            for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn}) {
                for (bool local_viewer : {false, true}) {
                    for (bool whole_shininess : {true, false}) {
                        ++seed;
                        const GBuffer g = hard_gbuffer(48, 32, materials, seed);
                        ShadingInputs inputs = make_synthetic_inputs(kind, lights, materials, seed);
                        inputs.materials = make_synthetic_materials(materials, seed, whole_shininess);
                        inputs.light_model.specular_model = model;
                        inputs.light_model.local_viewer = local_viewer;
                        if (seed % 3 == 0) inputs.depth_cue = DepthCue{0.9f, 0.1f, 1.0f, 0.2f, {0.3f, 0.3f, 0.4f}};
                        ShadedImage test, reference;
                        CppLoopShader(2).shade(g, inputs, ShadeRequest{}, test);
                        ReferenceShader().shade(g, inputs, ShadeRequest{}, reference);
                        const Comparison c = compare(test, reference, g, tolerance);
                        INFO("seed " << seed << ", " << to_string(kind) << ", L = " << lights << ", "
                                     << (model == SpecularModel::phong ? "phong" : "blinn") << ", "
                                     << (local_viewer ? "local" : "infinite") << " viewer, shininess "
                                     << (whole_shininess ? "whole" : "half-integer") << ", max error "
                                     << c.metrics.max_abs_error);
                        if (kind == LightKind::spot) {
                            // At a cone's edge a float and a double can decide inside/outside
                            // differently, which is a jump, not a rounding error: allow it on
                            // at most 0.2% of the pixels.
                            CHECK(c.beyond_tolerance <= c.metrics.covered_pixels / 500);
                        } else {
                            CHECK(c.beyond_tolerance == 0);
                        }
                        // A channel within the tolerance of a rounding boundary may round the
                        // other way, by one step and rarely: about 2·2⁻¹⁶·255 of the channels.
                        CHECK(c.metrics.differing_8bit_share <= 0.005);
                        CHECK(c.beyond_one_lsb <= (kind == LightKind::spot ? c.metrics.covered_pixels / 500 : 0));
                    }
                }
            }
        }
    }
}

TEST_CASE("C++ loop: within 2^-12 of the double reference for 10,000 point lights", "[bench]") {
    const std::uint64_t seed = 77;
    const GBuffer g = hard_gbuffer(32, 16, 6, seed);
    const ShadingInputs inputs = make_synthetic_inputs(LightKind::point, 10000, 6, seed);
    ShadedImage test, reference;
    CppLoopShader(2).shade(g, inputs, ShadeRequest{}, test);
    ReferenceShader().shade(g, inputs, ShadeRequest{}, reference);
    const Comparison c = compare(test, reference, g, std::ldexp(1.0, -12));
    INFO("seed " << seed << ", max error " << c.metrics.max_abs_error);
    CHECK(c.beyond_tolerance == 0);
    CHECK(c.beyond_one_lsb == 0);
}
