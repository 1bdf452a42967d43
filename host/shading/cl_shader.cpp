// Stage 4, shading: running the planned kernel over the G-buffer, zero-copy.
#include "shading/cl_shader.h"

#include "errors.h"
#include "kernels/phongcl_shared.h"
#include "shading/culling_outlook.h"
#include "support/worker_pool.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <thread>
#include <limits>
#include <stdexcept>

namespace phongcl {

namespace {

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

// A plane the G-buffer does not hold: the kernel, built without it, receives NULL.
template <class T>
cl::Buffer wrap_held_plane(cl::Context& context, bool held, const AlignedVector<T>& plane) {
    return held ? wrap_plane(context, CL_MEM_READ_ONLY, plane) : cl::Buffer();
}

template <class T>
cl::Buffer wrap_output(cl::Context& context, AlignedVector<T>& plane) {
    if (plane.empty()) return cl::Buffer();  // not requested: the kernel receives NULL and never writes
    return wrap_plane(context, CL_MEM_WRITE_ONLY, plane);
}

// The one argument list of every shading kernel, by the indices of phongcl_shared.h's
// PhongclShadingArgument (kernels/lanes.cl declares the same list).
void set_shading_arguments(cl::Kernel& kernel, std::vector<cl::Buffer>& gbuffer_planes, cl::Buffer& lights,
                           cl::Buffer& materials, cl::Buffer& power_tables,
                           const PhongclShadingParameters& parameters, std::vector<cl::Buffer>& outputs,
                           cl::Buffer& tile_ranges, cl::Buffer& tile_lights, cl::Buffer& tile_midpoints) {
    for (cl_uint k = 0; k < 7; ++k) kernel.setArg(PHONGCL_ARG_POS_X + k, gbuffer_planes[k]);
    kernel.setArg(PHONGCL_ARG_LIGHTS, lights);
    kernel.setArg(PHONGCL_ARG_MATERIALS, materials);
    kernel.setArg(PHONGCL_ARG_POWER_TABLES, power_tables);
    kernel.setArg(PHONGCL_ARG_PARAMETERS, sizeof(parameters), &parameters);
    for (cl_uint k = 0; k < 7; ++k) kernel.setArg(PHONGCL_ARG_OUT_R + k, outputs[k]);
    kernel.setArg(PHONGCL_ARG_TILE_RANGES, tile_ranges);
    kernel.setArg(PHONGCL_ARG_TILE_LIGHTS, tile_lights);
    kernel.setArg(PHONGCL_ARG_TILE_MIDPOINTS, tile_midpoints);
}

// Culling pays only with many positional lights, and only when something can be cut: a
// budget, or spot cones (at E = 0 a point light is dropped only behind every surface).
constexpr cl_uint kMinCulledLights = 16;
// The tiles keep more than this share of the lights: the dense kernel, with no list reads.
// Binning costs about what a few lights' shading does plus a bound per kept light and tile,
// so keeping half the lights or more does not pay.
constexpr double kDenseAboveKeptFraction = 0.5;

// With E = 0 only spot cones cut, and the bounds cost about what a few lights do: worth it
// when the cones are narrow, covering on average at most this share of all directions
// ((1 − cos cutoff)/2: a quarter at 60 degrees).
constexpr double kMostCoveredByExactCones = 0.25;

// bound_tiles's work-items per group: one tile each, so a 1080p frame's 8,160 tiles are
// 510 groups, plenty to share among the device's threads.
constexpr std::size_t kTileBoundsGroup = 16;

bool should_cull(const KernelPlan& plan, const ClShaderOptions& options) {
    if (!plan.specializable || options.culling == LightCulling::off) return false;
    if (options.culling == LightCulling::always) return true;
    const cl_uint positional = plan.point_count + plan.spot_count;
    if (positional < kMinCulledLights) return false;
    if (options.error_budget > 0.0) return true;
    if (plan.spot_count < kMinCulledLights) return false;
    double covered = 0.0;
    for (cl_uint k = plan.directional_count + plan.point_count; k < plan.lights.size(); ++k)
        covered += (1.0 - std::max(-1.0, double(plan.lights[k].spot.s[3]))) / 2.0;
    return covered / double(plan.spot_count) <= kMostCoveredByExactCones;
}

template <class T>
cl::Buffer copy_to_device(cl::Context& context, const std::vector<T>& data) {
    return cl::Buffer(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, data.size() * sizeof(T),
                      const_cast<T*>(data.data()));
}

}  // namespace

ClShader::ClShader(ClRuntime& runtime, ClShaderOptions options) : runtime_(runtime), options_(std::move(options)) {
    if (!(options_.error_budget >= 0.0) || !std::isfinite(options_.error_budget))
        throw InternalError("ClShader: the error budget must be finite and >= 0");
}

ClShader::~ClShader() = default;

double ClShader::power_error_of(PowerApproximation power, float shininess) {
    // A scan of 2^16 + 1 points per shininess: once per shader, not once per frame.
    const auto key = std::make_pair(int(power), shininess);
    const auto known = power_errors_.find(key);
    if (known != power_errors_.end()) return known->second;
    return power_errors_[key] = largest_power_error(power, shininess);
}

GBufferPlanes ClShader::gbuffer_planes(const ShadingInputs& inputs) const {
    return gbuffer_planes_for(inputs, options_);
}

bool ClShader::TileBoundsSource::operator==(const TileBoundsSource& other) const {
    return gbuffer == other.gbuffer && width == other.width && height == other.height &&
           program_options == other.program_options && tile_size == other.tile_size &&
           materials.size() == other.materials.size() &&
           std::memcmp(materials.data(), other.materials.data(), materials.size() * sizeof(PhongclMaterial)) == 0;
}

void ClShader::shade(const GBuffer& gbuffer, const ShadingInputs& inputs, const ShadeRequest& request,
                     ShadedImage& out) {
    out.allocate(gbuffer.width, gbuffer.height, request);
    last_kernel_seconds_ = 0.0;
    last_packing_seconds_ = 0.0;
    last_culling_ = CullingReport{};
    last_tile_bounds_.clear();
    if (!request.same_gbuffer) kept_tile_bounds_ = KeptTileBounds{};  // its G-buffer may have changed
    const std::size_t pixels = gbuffer.pixel_count();
    if (pixels > std::numeric_limits<cl_uint>::max() - 64)
        throw InternalError("ClShader: a G-buffer of more than 2^32 - 64 pixels is not supported");

    const std::size_t max_constant = runtime_.device().getInfo<CL_DEVICE_MAX_CONSTANT_BUFFER_SIZE>();
    KernelPlan plan = plan_shading_kernel(inputs, request, options_, max_constant);
    if (!gbuffer.planes.holds(plan.planes))
        throw InternalError("ClShader: the G-buffer lacks planes this scene's kernel reads (" +
                            std::string(gbuffer.planes.positions ? "" : "positions ") +
                            (gbuffer.planes.material ? "" : "material") + ")");
    if (!gbuffer.sized()) throw InternalError("ClShader: a G-buffer plane does not have one value per pixel");
    // The kernel reads what the G-buffer holds: a held plane keeps its meaning (a held
    // position still decides whether a pixel is usable), so only planes the rasterizer left
    // out are skipped. A complete G-buffer for such a scene costs only the bytes.
    plan.build_options += gbuffer_plane_build_options(gbuffer.planes);
    bool try_culling = should_cull(plan, options_);
    if (try_culling && !gbuffer.planes.positions)
        throw InternalError("ClShader: light culling's bounds read positions the G-buffer does not hold");
    const std::string list_options = plan.build_options + " -DPHONGCL_LIGHT_LISTS";
    // What a tile's dropped lights add at a lit pixel lies in a range of width W, the sum of
    // their bounds' widths; the kernel adds its middle there (PHONGCL_DROPPED_MIDPOINT), which
    // leaves an error of at most W/2, so lights may be dropped while W stays within twice the
    // budget. At E = 0 only lights that add exactly nothing go, and nothing is added.
    const double dropped_limit = 2.0 * options_.error_budget;
    const bool add_midpoints = options_.error_budget > 0.0;
    const std::string culled_options = list_options + (add_midpoints ? " -DPHONGCL_DROPPED_MIDPOINT" : "");
    last_build_options_ = try_culling ? list_options : plan.build_options;
    runtime_.program(plan.file, last_build_options_);
    CullingModel model;
    model.local_viewer = inputs.light_model.local_viewer;
    model.blinn = inputs.light_model.specular_model == SpecularModel::blinn;
    model.point_ambient_in_loop = plan.point_ambient_in_loop;
    const LightArray array{&plan.lights, plan.directional_count, plan.point_count, plan.spot_count};
    const std::size_t light_count = std::size_t(plan.directional_count) + plan.point_count + plan.spot_count;
    if (gbuffer.first_row < 0 || gbuffer.first_row + gbuffer.height > gbuffer.full_frame_height())
        throw InternalError("ClShader: a band's rows must lie inside its frame");
    if (pixels == 0) {
        // An empty band of a split frame (more processes than blocks of rows) shades nothing,
        // but the frame's decisions count over every band: it adds its zeros where the others
        // add their counts, with no device work.
        if (try_culling && options_.culling == LightCulling::automatic && options_.count_bands &&
            !(outlook_of_frame(CullingOutlook{}, light_count, options_.count_bands).least_kept_fraction >
              kDenseAboveKeptFraction))
            cull_lights(array, {}, make_tile_grid(std::max(1, gbuffer.width), 0, options_.tile_size), model,
                        dropped_limit, nullptr, kDenseAboveKeptFraction, nullptr, options_.count_bands);
        return;
    }

    cl::Context& context = runtime_.context();
    cl::CommandQueue& queue = runtime_.queue();

    // Lights and materials are small and prepared here, so they are copied.
    cl::Buffer lights(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, plan.lights.size() * sizeof(PhongclLight),
                      const_cast<PhongclLight*>(plan.lights.data()));
    cl::Buffer materials(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                         plan.materials.size() * sizeof(PhongclMaterial),
                         const_cast<PhongclMaterial*>(plan.materials.data()));
    cl::Buffer power_tables(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, plan.power_tables.size() * sizeof(float),
                            const_cast<float*>(plan.power_tables.data()));
    const bool positions = gbuffer.planes.positions;
    std::vector<cl::Buffer> inputs_wrapped = {
        wrap_held_plane(context, positions, gbuffer.pos_x),      wrap_held_plane(context, positions, gbuffer.pos_y),
        wrap_held_plane(context, positions, gbuffer.pos_z),      wrap_plane(context, CL_MEM_READ_ONLY, gbuffer.normal_x),
        wrap_plane(context, CL_MEM_READ_ONLY, gbuffer.normal_y), wrap_plane(context, CL_MEM_READ_ONLY, gbuffer.normal_z),
        // Without a material plane the kernel (PHONGCL_COVERAGE_MASK) reads coverage bytes here.
        gbuffer.planes.material ? wrap_plane(context, CL_MEM_READ_ONLY, gbuffer.material)
                                : wrap_plane(context, CL_MEM_READ_ONLY, gbuffer.coverage)};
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

    PhongclShadingParameters parameters = plan.parameters;
    parameters.sizes.s[0] = cl_uint(pixels);

    const std::size_t group = options_.work_group_size ? options_.work_group_size : kDefaultWorkGroupSize;
    const std::size_t items = (pixels + plan.pixels_per_item - 1) / plan.pixels_per_item;
    const std::size_t global = (items + group - 1) / group * group;

    // What the kernel reads of the lists: these placeholders (a kernel argument cannot be
    // empty), or the culling's.
    const std::vector<cl_uint4> no_ranges = {cl_uint4{{0, 0, 0, 0}}};
    const std::vector<cl_uint> no_lists = {0};
    const std::vector<cl_float4> no_midpoints = {cl_float4{{0, 0, 0, 0}}};
    const std::vector<cl_uint4>* shaded_ranges = &no_ranges;
    const std::vector<cl_uint>* shaded_lists = &no_lists;
    const std::vector<cl_float4>* shaded_midpoints = &no_midpoints;
    bool culled = false;
    const auto binning_start = std::chrono::steady_clock::now();
    if (try_culling && options_.culling == LightCulling::automatic) {
        // Before any bound: a few pixels tell whether every tile must keep most lights anyway
        // (over the whole frame when this is a band of it).
        const CullingOutlook outlook = outlook_of_frame(
            look_ahead(gbuffer, array, plan.materials, model, dropped_limit), light_count, options_.count_bands);
        last_culling_.tried = true;
        last_culling_.sampled_pixels = outlook.sampled_pixels;
        last_culling_.least_kept_fraction = outlook.least_kept_fraction;
        if (outlook.least_kept_fraction > kDenseAboveKeptFraction) {
            try_culling = false;
            last_culling_.looked_ahead_only = true;
            last_culling_.mean_kept = double(plan.lights.size());
            last_culling_.mean_kept_fraction = 1.0;
            last_culling_.binning_seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - binning_start).count();
        }
    }
    if (try_culling) {
        model.power = power_approximation_of(options_.variant);
        if (model.power != PowerApproximation::exact)
            for (const PhongclMaterial& m : plan.materials)
                model.power_error = std::max(model.power_error, power_error_of(model.power, m.specular.s[3]));
        const TileGrid grid = make_tile_grid(gbuffer.width, gbuffer.height, options_.tile_size);
        // The bounds kernel lives in the shading program, so it reads the planes as the
        // shading does (half ones included) under the same options.
        // One record a tile where each work-item lies in one tile's row (bound_tiles), else
        // one a work-item, merged here. Kept between frames: fresh pages cost a tenth of the
        // bounds kernel. The bounds themselves are kept too when the caller says the
        // G-buffer is the last call's and nothing else they read changed.
        TileBoundsSource source{&gbuffer, gbuffer.width, gbuffer.height, list_options, grid.tile_size, plan.materials};
        const bool keep_tile_bounds = request.same_gbuffer && source == kept_tile_bounds_.source;
        last_culling_.tile_bounds_kept = keep_tile_bounds;
        last_culling_.tile_bounds_seconds = 0.0;
        if (!culling_pool_) culling_pool_ = std::make_unique<WorkerPool>(int(std::thread::hardware_concurrency()) - 1);
        if (!keep_tile_bounds) {
            kept_tile_bounds_ = KeptTileBounds{};  // until the new ones are made
            const bool whole_tiles = options_.tile_records == TileRecords::whole_tiles && tiles_are_whole_items(grid);
            const std::size_t records = whole_tiles ? grid.tile_count() : items;
            if (item_records_.size() < records) item_records_.resize(records);
            cl::Buffer bounds_buffer = wrap_output(context, item_records_);
            cl::Kernel bounds(runtime_.program(plan.file, list_options), whole_tiles ? "bound_tiles" : "bound_work_items");
            for (cl_uint k = 0; k < 7; ++k) bounds.setArg(PHONGCL_BOUNDS_ARG_POS_X + k, inputs_wrapped[k]);
            bounds.setArg(PHONGCL_BOUNDS_ARG_MATERIALS, materials);
            bounds.setArg(PHONGCL_BOUNDS_ARG_PARAMETERS, sizeof(parameters), &parameters);
            bounds.setArg(PHONGCL_BOUNDS_ARG_OUT, bounds_buffer);
            std::size_t bounds_global = global, bounds_group = group;
            if (whole_tiles) {
                const cl_uint4 tile_grid{{cl_uint(grid.width), cl_uint(grid.height), grid.tile_size, grid.tiles_x}};
                bounds.setArg(PHONGCL_BOUNDS_ARG_TILE_GRID, tile_grid);
                bounds.setArg(PHONGCL_BOUNDS_ARG_TILE_COUNT, cl_uint(grid.tile_count()));
                bounds_group = kTileBoundsGroup;
                bounds_global = (grid.tile_count() + bounds_group - 1) / bounds_group * bounds_group;
            }
            cl::Event bounded;
            queue.enqueueNDRangeKernel(bounds, cl::NullRange, cl::NDRange(bounds_global), cl::NDRange(bounds_group), nullptr,
                                       &bounded);
            void* mapped =
                queue.enqueueMapBuffer(bounds_buffer, CL_TRUE, CL_MAP_READ, 0, records * sizeof(PhongclItemBounds));
            queue.enqueueUnmapMemObject(bounds_buffer, mapped);
            queue.finish();
            last_culling_.tile_bounds_seconds = double(bounded.getProfilingInfo<CL_PROFILING_COMMAND_END>() -
                                                       bounded.getProfilingInfo<CL_PROFILING_COMMAND_START>()) * 1e-9;

            last_tile_bounds_ = whole_tiles ? tile_bounds_of_records(item_records_.data(), grid)
                                            : merge_item_bounds(item_records_.data(), items, grid, culling_pool_.get());
            kept_tile_bounds_ = KeptTileBounds{std::move(source), last_tile_bounds_};
        } else {
            last_tile_bounds_ = kept_tile_bounds_.bounds;
        }
        const std::vector<TileBounds>& tiles = last_tile_bounds_;
        const double give_up = options_.culling == LightCulling::automatic ? kDenseAboveKeptFraction : 1.0;
        if (options_.binning == CullingBinning::device && !bounder_) bounder_ = std::make_unique<ClLightBounder>(runtime_, culling_pool_.get());
        if (bounder_) bounder_->reset_total();
        TileLightLists& lists = culling_lists_;
        cull_lights(array, tiles, grid, model, dropped_limit, culling_pool_.get(), give_up,
                    options_.binning == CullingBinning::device ? bounder_.get() : nullptr, options_.count_bands,
                    culling_scratch_, lists);

        culled = !lists.gave_up && (options_.culling == LightCulling::always ||
                                    lists.frame_mean_kept_fraction <= kDenseAboveKeptFraction);
        if (culled) {
            shaded_ranges = &lists.ranges;
            shaded_lists = &lists.indices;
            if (add_midpoints) shaded_midpoints = &lists.dropped_midpoint;
            parameters.tiles = cl_uint4{{cl_uint(grid.width), grid.tile_size, grid.tile_size, grid.tiles_x}};
        }
        last_culling_.tried = true;
        if (options_.binning == CullingBinning::device) last_culling_.light_bounds_seconds = bounder_->total_kernel_seconds();
        last_culling_.culled = culled;
        // Given up: every light is shaded at every pixel.
        last_culling_.mean_kept = lists.gave_up ? double(plan.point_count + plan.spot_count + plan.directional_count)
                                                : lists.mean_kept;
        last_culling_.mean_kept_fraction = lists.gave_up ? 1.0 : lists.mean_kept_fraction;
        last_culling_.largest_dropped_bound = 0.5 * lists.largest_dropped_bound;
        last_culling_.lit_tiles = lists.lit_tiles;
        last_culling_.binning_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - binning_start).count();
    }
    last_build_options_ = culled ? culled_options : plan.build_options;
    cl::Kernel kernel(runtime_.program(plan.file, last_build_options_), plan.kernel_name.c_str());
    cl::Buffer tile_ranges = copy_to_device(context, *shaded_ranges);
    cl::Buffer tile_lights = copy_to_device(context, *shaded_lists);
    cl::Buffer tile_midpoints = copy_to_device(context, *shaded_midpoints);
    set_shading_arguments(kernel, inputs_wrapped, lights, materials, power_tables, parameters, outputs, tile_ranges,
                          tile_lights, tile_midpoints);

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
