// Stage 4, shading: the OpenCL kernels behind the Shader interface.
#pragma once

#include "cl/runtime.h"
#include "shading/kernel_plan.h"
#include "shading/shader.h"

namespace phongcl {

// Shades on the OpenCL device with the kernel variant its options name, compiled for what
// each scene uses (see plan_shading_kernel). The G-buffer and the image are wrapped with
// CL_MEM_USE_HOST_PTR, so on PoCL's CPU device the kernel reads and writes them in place.
class ClShader : public Shader {
public:
    explicit ClShader(ClRuntime& runtime = default_runtime(), ClShaderOptions options = {});

    std::string name() const override { return "opencl-" + kernel_variant_name(options_.variant); }
    void shade(const GBuffer& gbuffer, const ShadingInputs& inputs, const ShadeRequest& request,
               ShadedImage& out) override;

    const ClShaderOptions& options() const { return options_; }
    // The build options of the program the last shade() ran.
    const std::string& last_build_options() const { return last_build_options_; }
    // The device time of the last shade()'s kernel, from its profiling events (0 when the
    // G-buffer was empty). Excludes building, buffer setup and synchronization.
    double last_kernel_seconds() const { return last_kernel_seconds_; }

private:
    ClRuntime& runtime_;
    ClShaderOptions options_;
    std::string last_build_options_;
    double last_kernel_seconds_ = 0.0;
};

}  // namespace phongcl
