// Stage 4, shading: packing a bounding pass for kernels/bound_tile_lights.cl and running it.
#include "shading/cl_light_bounder.h"

#include "errors.h"
#include "support/worker_pool.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

namespace phongcl {

namespace {

constexpr std::size_t kBlock = 16;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

float up(double v) {
    const float f = float(v);
    return double(f) < v ? std::nextafter(f, kInfinity) : f;
}
float down(double v) {
    const float f = float(v);
    return double(f) > v ? std::nextafter(f, -kInfinity) : f;
}

phongcl_float4 f4(float x, float y, float z, float w) { return phongcl_float4{{x, y, z, w}}; }

// A cone's cosine and sine rounded outward, after widening by 1e-6 rad for the rounding of
// its axis to float (about 6e-8 rad), and the constant of its offset bound about the tile's
// center as the kernel holds it (bound_tile_lights.cl): K = a·c − min U·P, with
// the float a and c the kernel multiplies, so that a·p_L = a·(p_L − c) + a·c exactly.
void pack_cone(const Cone& cone, double chord, double offset_min, const phongcl_float4& center,
               phongcl_float4& axis_cos, phongcl_float4& more) {
    constexpr double kAxisSlack = 1e-6;
    const double c = cone.cos * std::cos(kAxisSlack) - cone.sin * std::sin(kAxisSlack);
    const double s = cone.sin * std::cos(kAxisSlack) + cone.cos * std::sin(kAxisSlack);
    const bool full = cone.full || s < 0.0 || c <= -1.0;
    axis_cos = f4(float(cone.axis.x), float(cone.axis.y), float(cone.axis.z), full ? -1.0f : down(c));
    const float chord_f = up(chord + 1e-6);
    const glm::dvec3 a(axis_cos.s[0], axis_cos.s[1], axis_cos.s[2]), m(center.s[0], center.s[1], center.s[2]);
    const double k = glm::dot(a, m) - offset_min;
    more = f4(full ? 0.0f : up(s), chord_f, up(k + 1e-12 * std::abs(k)), full ? 1.0f : 0.0f);
}

}  // namespace

PhongclCullTile pack_cull_tile(const PreparedTile& t) {
    PhongclCullTile p{};
    if (!t.lit) return p;
    // The center rounds by up to an ulp of its largest coordinate: the radius covers it.
    const double center_error = 4.0 * double(std::numeric_limits<float>::epsilon()) *
                                std::max({std::abs(t.center.x), std::abs(t.center.y), std::abs(t.center.z)});
    p.lo = f4(down(t.lo.x), down(t.lo.y), down(t.lo.z), 1.0f);
    p.hi = f4(up(t.hi.x), up(t.hi.y), up(t.hi.z), up(t.radius * (1.0 + 1e-6) + center_error));
    p.center = f4(float(t.center.x), float(t.center.y), float(t.center.z), up(t.offset_slack));
    pack_cone(t.normals, t.normal_chord, t.plane_offset_min, p.center, p.normals, p.normals_more);
    pack_cone(t.mirrors, t.mirror_chord, t.mirror_offset_min, p.center, p.mirrors, p.mirrors_more);
    p.ka = f4(up(t.ka.x), up(t.ka.y), up(t.ka.z), float(t.whole_shininess));
    p.kd = f4(up(t.kd.x), up(t.kd.y), up(t.kd.z), t.spread ? 1.0f : 0.0f);
    p.ks = f4(up(t.ks.x), up(t.ks.y), up(t.ks.z), 0.0f);
    // The lower bound's constant, as K above: a·p_L − max N·P = a·(p_L − c) + (a·c − max N·P).
    const glm::dvec3 a(p.normals.s[0], p.normals.s[1], p.normals.s[2]), m(p.center.s[0], p.center.s[1], p.center.s[2]);
    const double k_low = glm::dot(a, m) - t.plane_offset_max;
    p.kd_min = f4(down(t.kd_min.x), down(t.kd_min.y), down(t.kd_min.z),
                  t.normals.full ? -kInfinity : down(k_low - 1e-12 * std::abs(k_low)));
    return p;
}

namespace {

// A light as one lane of a block, field by field in PhongclLightBlock's order: packed once per
// frame (BoundingPass::same_lights), then copied into every block of every set it is in (a
// coarse tile's survivors repeat most lights across sets: 135 sets of about 3,000 each for
// the bunny among 4,096 lights).
constexpr std::size_t kLightFields = sizeof(PhongclLightBlock) / sizeof(phongcl_float16);
static_assert(sizeof(PhongclLightBlock) == kLightFields * sizeof(phongcl_float16), "a block is float16 fields only");
using LightLane = std::array<float, kLightFields>;
// The lane's order is the block's: field f of lane j is float 16 f + j of the block.
constexpr std::size_t field_offset(std::size_t f) { return f * sizeof(phongcl_float16); }
static_assert(offsetof(PhongclLightBlock, x) == field_offset(0) && offsetof(PhongclLightBlock, y) == field_offset(1) &&
                  offsetof(PhongclLightBlock, z) == field_offset(2) &&
                  offsetof(PhongclLightBlock, distance) == field_offset(3) &&
                  offsetof(PhongclLightBlock, kc) == field_offset(4) && offsetof(PhongclLightBlock, kl) == field_offset(5) &&
                  offsetof(PhongclLightBlock, kq) == field_offset(6) &&
                  offsetof(PhongclLightBlock, spot_x) == field_offset(7) &&
                  offsetof(PhongclLightBlock, spot_y) == field_offset(8) &&
                  offsetof(PhongclLightBlock, spot_z) == field_offset(9) &&
                  offsetof(PhongclLightBlock, spot_cos) == field_offset(10) &&
                  offsetof(PhongclLightBlock, spot_exponent) == field_offset(11) &&
                  offsetof(PhongclLightBlock, ambient_r) == field_offset(12) &&
                  offsetof(PhongclLightBlock, ambient_g) == field_offset(13) &&
                  offsetof(PhongclLightBlock, ambient_b) == field_offset(14) &&
                  offsetof(PhongclLightBlock, diffuse_r) == field_offset(15) &&
                  offsetof(PhongclLightBlock, diffuse_g) == field_offset(16) &&
                  offsetof(PhongclLightBlock, diffuse_b) == field_offset(17) &&
                  offsetof(PhongclLightBlock, specular_r) == field_offset(18) &&
                  offsetof(PhongclLightBlock, specular_g) == field_offset(19) &&
                  offsetof(PhongclLightBlock, specular_b) == field_offset(20),
              "lane_of's order is PhongclLightBlock's");

// A lane past a set's end: zero colours, so a zero bound.
LightLane empty_lane() {
    LightLane lane{};
    lane[4] = 1.0f;    // kc
    lane[11] = -1.0f;  // spot_exponent: a point light
    return lane;
}

LightLane lane_of(const PhongclLight& l, LightLoop kind, const CullingModel& model) {
    if (kind == LightLoop::directional) throw InternalError("ClLightBounder: directional lights are bounded on the host");
    const bool spot = kind == LightLoop::spot;
    const bool ambient = spot || model.point_ambient_in_loop;
    const double x = l.position.s[0], y = l.position.s[1], z = l.position.s[2];
    return {l.position.s[0],
            l.position.s[1],
            l.position.s[2],
            up(std::sqrt(x * x + y * y + z * z)),
            l.attenuation.s[0],
            l.attenuation.s[1],
            l.attenuation.s[2],
            spot ? l.spot.s[0] : 0.0f,
            spot ? l.spot.s[1] : 0.0f,
            spot ? l.spot.s[2] : 0.0f,
            spot ? l.spot.s[3] : 0.0f,
            spot ? float(std::min(std::floor(double(l.attenuation.s[3])), 1024.0)) : -1.0f,
            ambient ? l.ambient.s[0] : 0.0f,
            ambient ? l.ambient.s[1] : 0.0f,
            ambient ? l.ambient.s[2] : 0.0f,
            l.diffuse.s[0],
            l.diffuse.s[1],
            l.diffuse.s[2],
            l.specular.s[0],
            l.specular.s[1],
            l.specular.s[2]};
}

template <class T>
cl::Buffer wrap_input(cl::Context& context, AlignedVector<T>& v) {
    return cl::Buffer(context, CL_MEM_READ_ONLY | CL_MEM_USE_HOST_PTR, v.size() * sizeof(T), v.data());
}

}  // namespace

const float* ClLightBounder::bound(const BoundingPass& pass, const LightArray& lights, const CullingModel& model) {
    const std::vector<PhongclLight>& all = *lights.lights;
    auto run = [&](std::size_t count, const WorkerPool::Work& work) { run_chunks(pool_, count, work); };
    constexpr std::size_t kChunk = 64;  // lights, blocks or tiles per task
    auto chunks = [](std::size_t n) { return (n + kChunk - 1) / kChunk; };

    // Each light a set names, as a lane, once; a frame's later pass adds only the lights that
    // no pass before it named (the fine pass's are the coarse pass's survivors).
    if (!pass.same_lights || lane_of_light_.size() != all.size()) {
        lane_of_light_.assign(all.size(), -1);
        lanes_.clear();
    }
    const std::size_t packed = lanes_.size();
    for (const std::vector<cl_uint>& set : pass.sets)
        for (cl_uint index : set)
            if (lane_of_light_[index] < 0) {
                lane_of_light_[index] = int(lanes_.size());
                lanes_.push_back(index);
            }
    packed_lanes_.resize(lanes_.size());
    run(chunks(lanes_.size() - packed), [&](std::size_t chunk, int) {
        for (std::size_t k = packed + chunk * kChunk; k < std::min(lanes_.size(), packed + (chunk + 1) * kChunk); ++k)
            packed_lanes_[k] = lane_of(all[lanes_[k]], lights.kind_of(lanes_[k]), model);
    });

    // Every set's lights, 16 to a block, lane by lane.
    std::vector<std::size_t> first_block(pass.sets.size() + 1, 0);
    for (std::size_t s = 0; s < pass.sets.size(); ++s)
        first_block[s + 1] = first_block[s] + (pass.sets[s].size() + kBlock - 1) / kBlock;
    blocks_.resize(first_block.back());
    const LightLane empty = empty_lane();
    run(chunks(blocks_.size()), [&](std::size_t chunk, int) {
        for (std::size_t k = chunk * kChunk; k < std::min(blocks_.size(), (chunk + 1) * kChunk); ++k) {
            const std::size_t s = std::size_t(std::upper_bound(first_block.begin(), first_block.end(), k) -
                                              first_block.begin()) - 1;
            const std::vector<cl_uint>& set = pass.sets[s];
            const std::size_t start = (k - first_block[s]) * kBlock;
            // Transposed in a plain array, then copied whole: the block is its fields' floats
            // in this order (static_asserts above).
            float staged[kLightFields][kBlock];
            for (std::size_t j = 0; j < kBlock; ++j) {
                const LightLane& lane =
                    start + j < set.size() ? packed_lanes_[std::size_t(lane_of_light_[set[start + j]])] : empty;
                for (std::size_t f = 0; f < kLightFields; ++f) staged[f][j] = lane[f];
            }
            std::memcpy(&blocks_[k], staged, sizeof staged);
        }
    });

    // Every tile a pair names (most passes name most of them).
    const std::vector<PreparedTile>& prepared = *pass.tiles;
    tiles_.resize(prepared.size());
    named_tiles_.assign(prepared.size(), 0);
    pairs_.resize(pass.blocks.size());
    for (std::size_t k = 0; k < pass.blocks.size(); ++k) {
        const cl_uint4 block = pass.blocks[k];
        named_tiles_[block.s[0]] = 1;
        pairs_[k] = block;
        pairs_[k].s[3] = cl_uint(first_block[block.s[1]] + block.s[2]);
    }
    run(chunks(prepared.size()), [&](std::size_t chunk, int) {
        for (std::size_t t = chunk * kChunk; t < std::min(prepared.size(), (chunk + 1) * kChunk); ++t)
            if (named_tiles_[t]) tiles_[t] = pack_cull_tile(prepared[t]);
    });
    last_kernel_seconds_ = 0.0;
    if (out_.size() < pairs_.size()) out_.resize(pairs_.size());
    if (pairs_.empty()) return reinterpret_cast<const float*>(out_.data());

    cl::Context& context = runtime_.context();
    cl::CommandQueue& queue = runtime_.queue();
    // The host's arrays themselves, kept between passes and frames: a copy of each into fresh
    // pages cost more than the packing (the bunny's fine pass packs 34 MB of blocks).
    cl::Buffer tiles = wrap_input(context, tiles_), blocks = wrap_input(context, blocks_),
               pairs = wrap_input(context, pairs_);
    cl::Buffer out(context, CL_MEM_WRITE_ONLY | CL_MEM_USE_HOST_PTR, pairs_.size() * sizeof(PhongclBlockBounds),
                   out_.data());
    cl::Kernel kernel(runtime_.program("bound_tile_lights.cl", "-cl-std=CL1.2"), "bound_tile_lights");
    kernel.setArg(0, tiles);
    kernel.setArg(1, blocks);
    kernel.setArg(2, pairs);
    kernel.setArg(3, cl_uint(pairs_.size()));
    kernel.setArg(4, cl_int(model.blinn ? 1 : 0));
    kernel.setArg(5, up(model.power != PowerApproximation::exact ? model.power_error : 0.0));
    kernel.setArg(6, out);
    kernel.setArg(7, cl_int(pass.summaries ? 1 : 0));
    constexpr std::size_t kGroup = 16;
    const std::size_t global = (pairs_.size() + kGroup - 1) / kGroup * kGroup;
    cl::Event done;
    queue.enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(global), cl::NDRange(kGroup), nullptr, &done);
    void* mapped = queue.enqueueMapBuffer(out, CL_TRUE, CL_MAP_READ, 0, pairs_.size() * sizeof(PhongclBlockBounds));
    queue.enqueueUnmapMemObject(out, mapped);
    queue.finish();
    last_kernel_seconds_ = double(done.getProfilingInfo<CL_PROFILING_COMMAND_END>() -
                                  done.getProfilingInfo<CL_PROFILING_COMMAND_START>()) * 1e-9;
    total_kernel_seconds_ += last_kernel_seconds_;
    return reinterpret_cast<const float*>(out_.data());
}

}  // namespace phongcl
