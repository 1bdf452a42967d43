// Stage 4, shading: packing a G-buffer's positions and normals to half on the device.
#include "shading/half_gbuffer_packer.h"

#include "errors.h"
#include "kernels/phongcl_shared.h"

namespace phongcl {

namespace {

constexpr std::size_t kPixelsPerItem = PHONGCL_PIXELS_PER_ITEM;
constexpr std::size_t kWorkGroupSize = PHONGCL_WORK_GROUP_SIZE;

}  // namespace

void HalfGBufferPacker::pack(const GBuffer& gbuffer) {
    const std::size_t pixels = gbuffer.pixel_count();
    if (pixels == 0) throw InternalError("HalfGBufferPacker: the G-buffer is empty");
    cl::Context& context = runtime_.context();
    if (pixels != pixels_) {
        for (cl::Buffer& b : planes_) b = cl::Buffer(context, CL_MEM_READ_WRITE, pixels * sizeof(cl_half));
        pixels_ = pixels;
    }
    // The host repeats the normalization bit for bit only when division and sqrt are
    // correctly rounded; denormals are kept, so no value is flushed before it is rounded.
    cl::Program& program =
        runtime_.program("pack_half_gbuffer.cl", "-cl-std=CL1.2 -cl-fp32-correctly-rounded-divide-sqrt");
    cl::Kernel kernel(program, "pack_half_gbuffer");
    // Read in place, as ClShader wraps the planes (see wrap_plane there).
    const AlignedVector<float>* inputs[kPlanes] = {&gbuffer.pos_x,    &gbuffer.pos_y,    &gbuffer.pos_z,
                                                   &gbuffer.normal_x, &gbuffer.normal_y, &gbuffer.normal_z};
    cl_uint arg = 0;
    std::vector<cl::Buffer> wrapped;
    for (const AlignedVector<float>* plane : inputs) {
        wrapped.emplace_back(context, CL_MEM_READ_ONLY | CL_MEM_USE_HOST_PTR, pixels * sizeof(float),
                             const_cast<float*>(plane->data()));
        kernel.setArg(arg++, wrapped.back());
    }
    kernel.setArg(arg++, cl_uint(pixels));
    for (cl::Buffer& b : planes_) kernel.setArg(arg++, b);
    const std::size_t items = (pixels + kPixelsPerItem - 1) / kPixelsPerItem;
    const std::size_t global = (items + kWorkGroupSize - 1) / kWorkGroupSize * kWorkGroupSize;
    runtime_.queue().enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(global), cl::NDRange(kWorkGroupSize),
                                          nullptr, &done_);
}

double HalfGBufferPacker::last_seconds() {
    if (done_() == nullptr) return 0.0;
    done_.wait();
    const cl_ulong start = done_.getProfilingInfo<CL_PROFILING_COMMAND_START>();
    const cl_ulong end = done_.getProfilingInfo<CL_PROFILING_COMMAND_END>();
    return double(end - start) * 1e-9;
}

std::vector<std::uint16_t> HalfGBufferPacker::read_plane(int plane) {
    std::vector<std::uint16_t> bits(pixels_);
    if (pixels_ != 0)
        runtime_.queue().enqueueReadBuffer(planes_.at(std::size_t(plane)), CL_TRUE, 0, pixels_ * sizeof(cl_half),
                                           bits.data());
    return bits;
}

}  // namespace phongcl
