// Stage 4, shading: running the planned kernel over the G-buffer, zero-copy.
#include "shading/cl_shader.h"

#include "errors.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace phongcl {

namespace {

cl_float4 to_cl(const glm::vec4& v) { return cl_float4{{v.x, v.y, v.z, v.w}}; }

// Wraps a plane in place: PoCL's device is the host, so USE_HOST_PTR on 64-byte aligned
// memory means no copy in either direction. The kernel stores 64 bytes at a time with
// aligned stores, so the alignment AlignedVector gives is a precondition, checked here.
template <class T>
cl::Buffer wrap_plane(cl::Context& context, cl_mem_flags access, const AlignedVector<T>& plane) {
    if (reinterpret_cast<std::uintptr_t>(plane.data()) % AlignedAllocator<T>::alignment != 0)
        throw InternalError("ClShader: G-buffer and image planes must be 64-byte aligned");
    return cl::Buffer(context, access | CL_MEM_USE_HOST_PTR, plane.size() * sizeof(T),
                      const_cast<T*>(plane.data()));
}

template <class T>
cl::Buffer wrap_output(cl::Context& context, AlignedVector<T>& plane) {
    if (plane.empty()) return cl::Buffer();  // not requested: the kernel receives NULL and never writes
    return wrap_plane(context, CL_MEM_WRITE_ONLY, plane);
}

}  // namespace

ClShader::ClShader(ClRuntime& runtime, ClShaderOptions options) : runtime_(runtime), options_(std::move(options)) {}

void ClShader::shade(const GBuffer& gbuffer, const ShadingInputs& inputs, const ShadeRequest& request,
                     ShadedImage& out) {
    out.allocate(gbuffer.width, gbuffer.height, request);
    last_kernel_seconds_ = 0.0;
    last_packing_seconds_ = 0.0;
    const std::size_t pixels = gbuffer.pixel_count();
    if (pixels > std::numeric_limits<cl_uint>::max() - 64)
        throw std::invalid_argument("ClShader: a G-buffer of more than 2^32 - 64 pixels is not supported");

    const std::size_t max_constant = runtime_.device().getInfo<CL_DEVICE_MAX_CONSTANT_BUFFER_SIZE>();
    const KernelPlan plan = plan_shading_kernel(inputs, request, options_, max_constant);
    last_build_options_ = plan.build_options;
    cl::Program& program = runtime_.program(plan.file, plan.build_options);
    if (pixels == 0) return;

    cl::Context& context = runtime_.context();
    cl::CommandQueue& queue = runtime_.queue();
    cl::Kernel kernel(program, plan.kernel_name.c_str());

    // Lights and materials are small and prepared here, so they are copied.
    cl::Buffer lights(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, plan.lights.size() * sizeof(PhongclLight),
                      const_cast<PhongclLight*>(plan.lights.data()));
    cl::Buffer materials(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                         plan.materials.size() * sizeof(PhongclMaterial),
                         const_cast<PhongclMaterial*>(plan.materials.data()));
    cl::Buffer power_tables(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, plan.power_tables.size() * sizeof(float),
                            const_cast<float*>(plan.power_tables.data()));
    std::vector<cl::Buffer> inputs_wrapped = {
        wrap_plane(context, CL_MEM_READ_ONLY, gbuffer.pos_x),    wrap_plane(context, CL_MEM_READ_ONLY, gbuffer.pos_y),
        wrap_plane(context, CL_MEM_READ_ONLY, gbuffer.pos_z),    wrap_plane(context, CL_MEM_READ_ONLY, gbuffer.normal_x),
        wrap_plane(context, CL_MEM_READ_ONLY, gbuffer.normal_y), wrap_plane(context, CL_MEM_READ_ONLY, gbuffer.normal_z),
        wrap_plane(context, CL_MEM_READ_ONLY, gbuffer.material)};
    std::vector<cl::Buffer> outputs = {wrap_output(context, out.red),           wrap_output(context, out.green),
                                       wrap_output(context, out.blue),          wrap_output(context, out.unclamped_red),
                                       wrap_output(context, out.unclamped_green), wrap_output(context, out.unclamped_blue),
                                       wrap_output(context, out.rgba8)};

    // The half variant shades from half copies of the six planes; the float ones, wrapped and
    // checked above, are what the packing kernel reads.
    if (plan.half_gbuffer) {
        if (!packer_) packer_ = std::make_unique<HalfGBufferPacker>(runtime_);
        packer_->pack(gbuffer);
        std::copy(packer_->planes().begin(), packer_->planes().end(), inputs_wrapped.begin());
    }

    cl_uint arg = 0;
    for (cl::Buffer& b : inputs_wrapped) kernel.setArg(arg++, b);
    kernel.setArg(arg++, cl_uint(pixels));
    kernel.setArg(arg++, lights);
    kernel.setArg(arg++, plan.directional_count);
    kernel.setArg(arg++, plan.point_count);
    kernel.setArg(arg++, plan.spot_count);
    kernel.setArg(arg++, materials);
    kernel.setArg(arg++, cl_uint(plan.materials.size()));
    kernel.setArg(arg++, to_cl(plan.global_ambient));
    kernel.setArg(arg++, to_cl(plan.folded_ambient));
    kernel.setArg(arg++, to_cl(plan.background));
    kernel.setArg(arg++, to_cl(plan.depth_cue));
    kernel.setArg(arg++, to_cl(plan.depth_cue_color));
    kernel.setArg(arg++, plan.far_distance);
    for (cl::Buffer& b : outputs) kernel.setArg(arg++, b);
    if (plan.kernel_name == "shade_phong") kernel.setArg(arg++, power_tables);  // the baseline has no table

    const std::size_t group = options_.work_group_size ? options_.work_group_size : kDefaultWorkGroupSize;
    const std::size_t items = (pixels + plan.pixels_per_item - 1) / plan.pixels_per_item;
    const std::size_t global = (items + group - 1) / group * group;
    cl::Event done;
    queue.enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(global), cl::NDRange(group), nullptr, &done);
    // Mapping is what makes the kernel's writes visible to the host under the OpenCL memory
    // model; with USE_HOST_PTR on PoCL it returns the host pointer and copies nothing.
    for (cl::Buffer& b : outputs) {
        if (b() == nullptr) continue;
        void* mapped = queue.enqueueMapBuffer(b, CL_TRUE, CL_MAP_READ, 0, b.getInfo<CL_MEM_SIZE>());
        queue.enqueueUnmapMemObject(b, mapped);
    }
    queue.finish();
    const cl_ulong start = done.getProfilingInfo<CL_PROFILING_COMMAND_START>();
    const cl_ulong end = done.getProfilingInfo<CL_PROFILING_COMMAND_END>();
    last_kernel_seconds_ = double(end - start) * 1e-9;
    if (plan.half_gbuffer) last_packing_seconds_ = packer_->last_seconds();
}

}  // namespace phongcl
