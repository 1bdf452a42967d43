// Stage 4, shading: the one interface every way of evaluating the lighting equation offers.
#pragma once

#include "gbuffer/gbuffer.h"
#include "shading/shaded_image.h"
#include "shading/shading_inputs.h"

#include <memory>
#include <string>

namespace phongcl {

// Shades every pixel of a G-buffer. A G-buffer of one row serves as a list of points, which
// is how Gouraud and flat shading light their vertices and faces with the same code.
class Shader {
public:
    virtual ~Shader() = default;
    virtual std::string name() const = 0;
    // Fills the outputs `request` asks for; `out` is resized to the G-buffer.
    virtual void shade(const GBuffer& gbuffer, const ShadingInputs& inputs, const ShadeRequest& request,
                       ShadedImage& out) = 0;
    // The planes shade() needs for `inputs`: a caller rasterizing for this shader alone may
    // store only these (gbuffer/gbuffer.h says what a G-buffer without some means).
    virtual GBufferPlanes gbuffer_planes(const ShadingInputs& inputs) const {
        (void)inputs;
        return GBufferPlanes::all();
    }
};

}  // namespace phongcl
