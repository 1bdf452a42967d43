// Stage 4, shading: the scalar reference, the ground truth every kernel is tested against.
#pragma once

#include "shading/shader.h"

#include <glm/glm.hpp>

namespace phongcl {

// One pixel as the reference shades it, in double precision.
struct ReferencePixel {
    glm::dvec3 unclamped{0.0};  // the summed equation before the clamp
    glm::dvec3 color{0.0};      // clamped to [0,1], then depth-cued
};

// The equation evaluated for G-buffer pixel i, written to be checked line by line against
// the equation in the README's Shading section.
ReferencePixel shade_reference_pixel(const GBuffer& gbuffer, std::size_t i, const ShadingInputs& inputs);

// Plain C++ in double precision, one pixel after another on one thread: no SIMD, no tricks.
// Slow by design; it exists to be obviously right. Throws std::out_of_range for a material
// index the table does not have.
class ReferenceShader : public Shader {
public:
    std::string name() const override { return "reference"; }
    void shade(const GBuffer& gbuffer, const ShadingInputs& inputs, const ShadeRequest& request,
               ShadedImage& out) override;
};

}  // namespace phongcl
