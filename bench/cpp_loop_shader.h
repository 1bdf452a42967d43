// Benchmarks, the plain C++ peer: the lighting equation as a C++ user would write it for speed.
//
// The benchmark's question is what the OpenCL kernels buy over a competent C++ loop, so this
// is that loop: structure of arrays, float, std::thread over rows, compiled -O3 -march=native
// (plus -fno-math-errno, without which a std::sqrt keeps GCC from vectorizing the loop it is
// in; no -ffast-math), denormals flushed to zero as the kernels flush them, and shaped so GCC
// vectorizes it, with no intrinsics in the arithmetic and nothing a reader could not write in
// an afternoon. It evaluates the same equation as the kernels and the reference (emission,
// global and per-light ambient, point/directional/spot lights, Phong or Blinn, local or
// infinite viewer, per-channel clamp, depth cue, background), so its accuracy is charted too.
#pragma once

#include "shading/shader.h"

namespace phongcl::bench {

// How it is laid out, and why:
// - The pixel loop is innermost and the light loop outside it. Pixels are the long, uniform
//   dimension with contiguous planes, so the vectorizer maps pixels to SIMD lanes and each
//   light's parameters become loop-invariant broadcasts; with the light loop inside, the
//   vector dimension would be L (1 for the cheapest case) and every pixel a reduction.
// - A row is cut into chunks of 256 pixels whose scratch planes (per-light terms and the
//   ambient, diffuse and specular sums) stay in the L1 cache while every light passes over them.
// - The light's choices (positional, spot, local viewer, Blinn) are template parameters, so
//   each pixel loop is branch-free.
// - Each light's work is a few short loops rather than one: a call such as std::pow stops
//   GCC from vectorizing the loop it is in, so the power gets a loop of its own. For whole
//   exponents (every material's shininess, a spot's exponent) the power is exact repeated
//   squaring, which vectorizes; otherwise it is std::pow, one call per pixel and light.
// - Per light, only light-side sums are accumulated (Σ att·spot·Ia, Σ att·spot·Id·max(N·L,0),
//   Σ att·spot·f·Is·(R·V)^q); the material colors multiply them once per pixel at the end,
//   which the distributive law allows and which saves six multiplies per pixel and light.
class CppLoopShader : public Shader {
public:
    // `threads` workers take rows from a shared counter; 0 means one per hardware thread.
    explicit CppLoopShader(int threads = 0);

    std::string name() const override { return "cpp_loop"; }
    int threads() const { return threads_; }

    void shade(const GBuffer& gbuffer, const ShadingInputs& inputs, const ShadeRequest& request,
               ShadedImage& out) override;

private:
    int threads_;
};

}  // namespace phongcl::bench
