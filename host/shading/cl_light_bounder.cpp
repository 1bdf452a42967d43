// Stage 4, shading: packing a bounding pass for kernels/bound_tile_lights.cl and running it.
#include "shading/cl_light_bounder.h"

#include "errors.h"

#include <algorithm>
#include <cmath>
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

const float* ClLightBounder::bound(const BoundingPass& pass, const LightArray& lights, const CullingModel& model) {
    const std::vector<PhongclLight>& all = *lights.lights;
    // Every set's lights, 16 to a block, lane by lane.
    blocks_.clear();
    std::vector<std::size_t> first_block(pass.sets.size(), 0);
    for (std::size_t s = 0; s < pass.sets.size(); ++s) {
        first_block[s] = blocks_.size();
        const std::vector<cl_uint>& set = pass.sets[s];
        for (std::size_t start = 0; start < set.size(); start += kBlock) {
            PhongclLightBlock b{};
            for (std::size_t j = 0; j < kBlock; ++j) {
                b.kc.s[j] = 1.0f;
                b.spot_exponent.s[j] = -1.0f;
                if (start + j >= set.size()) continue;  // zero colours: a zero bound
                const cl_uint index = set[start + j];
                const LightLoop kind = lights.kind_of(index);
                if (kind == LightLoop::directional)
                    throw InternalError("ClLightBounder: directional lights are bounded on the host");
                const PhongclLight& l = all[index];
                b.x.s[j] = l.position.s[0];
                b.y.s[j] = l.position.s[1];
                b.z.s[j] = l.position.s[2];
                b.distance.s[j] = up(std::sqrt(double(l.position.s[0]) * l.position.s[0] +
                                               double(l.position.s[1]) * l.position.s[1] +
                                               double(l.position.s[2]) * l.position.s[2]));
                b.kc.s[j] = l.attenuation.s[0];
                b.kl.s[j] = l.attenuation.s[1];
                b.kq.s[j] = l.attenuation.s[2];
                const bool spot = kind == LightLoop::spot;
                if (spot) {
                    b.spot_x.s[j] = l.spot.s[0];
                    b.spot_y.s[j] = l.spot.s[1];
                    b.spot_z.s[j] = l.spot.s[2];
                    b.spot_cos.s[j] = l.spot.s[3];
                    b.spot_exponent.s[j] = float(std::min(std::floor(double(l.attenuation.s[3])), 1024.0));
                }
                const bool ambient = spot || model.point_ambient_in_loop;
                b.ambient_r.s[j] = ambient ? l.ambient.s[0] : 0.0f;
                b.ambient_g.s[j] = ambient ? l.ambient.s[1] : 0.0f;
                b.ambient_b.s[j] = ambient ? l.ambient.s[2] : 0.0f;
                b.diffuse_r.s[j] = l.diffuse.s[0];
                b.diffuse_g.s[j] = l.diffuse.s[1];
                b.diffuse_b.s[j] = l.diffuse.s[2];
                b.specular_r.s[j] = l.specular.s[0];
                b.specular_g.s[j] = l.specular.s[1];
                b.specular_b.s[j] = l.specular.s[2];
            }
            blocks_.push_back(b);
        }
    }
    // Every tile a pair names (most passes name most of them).
    const std::vector<PreparedTile>& prepared = *pass.tiles;
    tiles_.resize(prepared.size());
    std::vector<char> packed(prepared.size(), 0);
    pairs_.resize(pass.blocks.size());
    for (std::size_t k = 0; k < pass.blocks.size(); ++k) {
        const cl_uint4 block = pass.blocks[k];
        if (!packed[block.s[0]]) {
            tiles_[block.s[0]] = pack_cull_tile(prepared[block.s[0]]);
            packed[block.s[0]] = 1;
        }
        pairs_[k] = block;
        pairs_[k].s[3] = cl_uint(first_block[block.s[1]] + block.s[2]);
    }
    last_kernel_seconds_ = 0.0;
    if (out_.size() < pairs_.size()) out_.resize(pairs_.size());
    if (pairs_.empty()) return reinterpret_cast<const float*>(out_.data());

    cl::Context& context = runtime_.context();
    cl::CommandQueue& queue = runtime_.queue();
    auto input = [&](auto& v) {
        return cl::Buffer(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v.size() * sizeof(v[0]), v.data());
    };
    cl::Buffer tiles = input(tiles_), blocks = input(blocks_), pairs = input(pairs_);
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
