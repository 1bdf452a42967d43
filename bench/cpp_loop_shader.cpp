// Benchmarks, the plain C++ peer: SoA pixel loops over chunks of rows, one std::thread per core.
#include "bench/cpp_loop_shader.h"

#include "kernels/phongcl_shared.h"

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <memory>
#include <thread>
#include <type_traits>
#include <vector>

#if defined(__SSE__)
#include <pmmintrin.h>
#include <xmmintrin.h>
#endif

namespace phongcl::bench {

namespace {

constexpr int kChunk = 256;

// Exponents up to this are whole numbers done by repeated squaring; 17 squarings are still
// cheaper than one std::pow call, and no scene asks for more.
constexpr float kLargestWholeExponent = 65536.0f;

// The engine's usable-pixel rule (kernels/phongcl_shared.h), which the reference applies too:
// a loop with a rule of its own would light pixels the reference leaves dark (a normal of
// length 2^-41 from a degenerate interpolation, say) and be 100 steps off there.
bool normal_usable(float nx, float ny, float nz) {
    const float largest = std::max({std::abs(nx), std::abs(ny), std::abs(nz)});
    return std::abs(nx) <= PHONGCL_NORMAL_MAX && std::abs(ny) <= PHONGCL_NORMAL_MAX &&
           std::abs(nz) <= PHONGCL_NORMAL_MAX && largest >= PHONGCL_NORMAL_MIN;
}
bool position_usable(float px, float py, float pz) {
    return std::abs(px) <= PHONGCL_POSITION_MAX && std::abs(py) <= PHONGCL_POSITION_MAX &&
           std::abs(pz) <= PHONGCL_POSITION_MAX;
}
bool at_eye(float px, float py, float pz) {
    return std::abs(px) <= PHONGCL_AT_EYE && std::abs(py) <= PHONGCL_AT_EYE && std::abs(pz) <= PHONGCL_AT_EYE;
}

// One light in float with its per-light work done once: unit vectors, cos(cutoff).
struct LightTerms {
    float x, y, z;  // eye-space position, or for a directional light the unit direction toward it
    float kc, kl, kq;
    float spot_x, spot_y, spot_z;  // unit spot direction
    float cos_cutoff;
    float spot_exponent;
    bool whole_spot_exponent;
    float ambient[3], diffuse[3], specular[3];
    bool positional, spot;
};

struct MaterialTerms {
    float ka[3], kd[3], ks[3];
    float emission_plus_global_ambient[3];  // A·ka + e, the part that needs no light
};

// One chunk of one row, structure of arrays. Members of one object, so GCC knows the planes
// do not overlap and vectorizes without run-time alias checks.
struct Scratch {
    alignas(64) float px[kChunk], py[kChunk], pz[kChunk];
    alignas(64) float nx[kChunk], ny[kChunk], nz[kChunk];  // unit normal
    alignas(64) float vx[kChunk], vy[kChunk], vz[kChunk];  // unit vector toward the eye (local viewer)
    alignas(64) float shininess[kChunk];
    alignas(64) std::uint32_t whole_shininess[kChunk];
    alignas(64) std::uint8_t usable[kChunk];
    // The current light's terms per pixel.
    alignas(64) float weight[kChunk];         // att·spot
    alignas(64) float n_dot_l[kChunk];
    alignas(64) float minus_l_dot_s[kChunk];  // cos of the angle off the spot's axis
    alignas(64) float specular_base[kChunk];  // max(R·V, 0) or max(N·H, 0)
    alignas(64) float power[kChunk];
    alignas(64) float power_base[kChunk];
    // Light-side sums over every light, per channel.
    alignas(64) float ambient_sum[3][kChunk], diffuse_sum[3][kChunk], specular_sum[3][kChunk];
};

struct Frame {
    const GBuffer* gbuffer;
    const ShadingInputs* inputs;
    const ShadeRequest* request;
    ShadedImage* out;
    std::vector<LightTerms> lights;
    std::vector<MaterialTerms> materials;
    bool whole_shininess;  // every material's: then the per-pixel power is repeated squaring
    int shininess_bits;    // bits of the largest whole shininess
};

bool is_whole(float x) { return x >= 0.0f && x <= kLargestWholeExponent && x == std::floor(x); }

int bit_length(std::uint32_t x) {
    int bits = 0;
    while (x >> bits) ++bits;
    return bits;
}

LightTerms light_terms(const Light& light) {
    LightTerms t{};
    t.positional = !light.is_directional();
    glm::vec3 xyz(light.position);
    if (t.positional) {
        xyz /= light.position.w;
    } else {
        xyz = glm::normalize(xyz);
    }
    t.x = xyz.x;
    t.y = xyz.y;
    t.z = xyz.z;
    t.kc = light.constant_attenuation;
    t.kl = light.linear_attenuation;
    t.kq = light.quadratic_attenuation;
    t.spot = light.is_spot();
    const glm::vec3 s = glm::normalize(light.spot_direction);
    t.spot_x = s.x;
    t.spot_y = s.y;
    t.spot_z = s.z;
    t.cos_cutoff = float(std::cos(double(light.spot_cutoff) * glm::pi<double>() / 180.0));
    t.spot_exponent = light.spot_exponent;
    t.whole_spot_exponent = is_whole(light.spot_exponent);
    for (int c = 0; c < 3; ++c) {
        t.ambient[c] = light.ambient[c];
        t.diffuse[c] = light.diffuse[c];
        t.specular[c] = light.specular[c];
    }
    return t;
}

MaterialTerms material_terms(const Material& m, const glm::vec3& global_ambient) {
    MaterialTerms t{};
    for (int c = 0; c < 3; ++c) {
        t.ka[c] = m.ambient[c];
        t.kd[c] = m.diffuse[c];
        t.ks[c] = m.specular[c];
        t.emission_plus_global_ambient[c] = m.emission[c] + global_ambient[c] * m.ambient[c];
    }
    return t;
}

// Calls f(std::integral_constant<bool, b>): turns a run-time choice into a template argument.
template <class F>
void with_bool(bool b, F&& f) {
    if (b) f(std::true_type{});
    else f(std::false_type{});
}

// Copies a chunk's G-buffer values into scratch, unit normals and view vectors, and zeroes sums.
void prepare_chunk(const Frame& frame, std::size_t first, int n, Scratch& s) {
    const GBuffer& g = *frame.gbuffer;
    const bool local_viewer = frame.inputs->light_model.local_viewer;
    for (int i = 0; i < n; ++i) {
        const std::size_t k = first + std::size_t(i);
        const float px = g.pos_x[k], py = g.pos_y[k], pz = g.pos_z[k];
        const float nx = g.normal_x[k], ny = g.normal_y[k], nz = g.normal_z[k];
        const float n2 = nx * nx + ny * ny + nz * nz;
        const float p2 = px * px + py * py + pz * pz;
        // NaN fails every comparison and so marks the pixel unusable.
        const bool usable = normal_usable(nx, ny, nz) && position_usable(px, py, pz);
        // An unusable pixel shades a harmless stand-in, so no NaN enters the sums; its sums
        // are discarded at the end.
        const float inv_n = usable ? 1.0f / std::sqrt(n2) : 0.0f;
        s.usable[i] = usable;
        s.px[i] = usable ? px : 0.0f;
        s.py[i] = usable ? py : 0.0f;
        s.pz[i] = usable ? pz : -1.0f;
        s.nx[i] = usable ? nx * inv_n : 0.0f;
        s.ny[i] = usable ? ny * inv_n : 0.0f;
        s.nz[i] = usable ? nz * inv_n : 1.0f;
        if (local_viewer) {
            const bool away_from_eye = usable && !at_eye(px, py, pz);
            const float inv_p = away_from_eye ? 1.0f / std::sqrt(p2) : 0.0f;
            s.vx[i] = away_from_eye ? -px * inv_p : 0.0f;
            s.vy[i] = away_from_eye ? -py * inv_p : 0.0f;
            s.vz[i] = away_from_eye ? -pz * inv_p : 1.0f;
        }
        for (int c = 0; c < 3; ++c) {
            s.ambient_sum[c][i] = 0.0f;
            s.diffuse_sum[c][i] = 0.0f;
            s.specular_sum[c][i] = 0.0f;
        }
    }
    // Gathering the shininess by material index does not vectorize well; it is once per
    // chunk, not once per light.
    for (int i = 0; i < n; ++i) {
        const std::uint32_t m = g.material[first + std::size_t(i)];
        const float q = m < frame.inputs->materials.size() ? frame.inputs->materials[m].shininess : 0.0f;
        s.shininess[i] = q;
        s.whole_shininess[i] = frame.whole_shininess ? std::uint32_t(q) : 0u;
    }
}

// Direction to the light, attenuation, N·L, the specular base and the spot cosine.
template <bool positional, bool spot, bool local_viewer, bool blinn>
void light_geometry(const LightTerms& light, int n, Scratch& s) {
    for (int i = 0; i < n; ++i) {
        float lx, ly, lz;
        float attenuation = 1.0f;
        if constexpr (positional) {
            lx = light.x - s.px[i];
            ly = light.y - s.py[i];
            lz = light.z - s.pz[i];
            // The floor, as the kernel's: with denormals flushed a light 1e-20 from the
            // surface has d2 = 0, and 1/sqrt(0) would be Inf. A light exactly at the surface
            // (X = 0) still gets L = 0, no diffuse or specular, as the reference does.
            const float d2 = std::max(lx * lx + ly * ly + lz * lz, FLT_MIN);
            const float d = std::sqrt(d2);
            const float inv_d = 1.0f / d;
            lx *= inv_d;
            ly *= inv_d;
            lz *= inv_d;
            // Capped as the engine caps it: kc = 0 with the light at the surface is 1/0.
            attenuation = std::min(1.0f / (light.kc + light.kl * d + light.kq * d2), PHONGCL_ATTENUATION_MAX);
        } else {
            lx = light.x;
            ly = light.y;
            lz = light.z;
        }
        const float nx = s.nx[i], ny = s.ny[i], nz = s.nz[i];
        float vx = 0.0f, vy = 0.0f, vz = 1.0f;
        if constexpr (local_viewer) {
            vx = s.vx[i];
            vy = s.vy[i];
            vz = s.vz[i];
        }
        const float n_dot_l = nx * lx + ny * ly + nz * lz;
        float base;
        if constexpr (blinn) {
            float hx = lx + vx, hy = ly + vy, hz = lz + vz;
            const float h2 = hx * hx + hy * hy + hz * hz;
            const float inv_h = h2 > 0.0f ? 1.0f / std::sqrt(h2) : 0.0f;
            base = (nx * hx + ny * hy + nz * hz) * inv_h;
        } else {
            const float rx = 2.0f * n_dot_l * nx - lx;
            const float ry = 2.0f * n_dot_l * ny - ly;
            const float rz = 2.0f * n_dot_l * nz - lz;
            base = rx * vx + ry * vy + rz * vz;
        }
        s.n_dot_l[i] = n_dot_l;
        s.specular_base[i] = std::max(base, 0.0f);
        s.weight[i] = attenuation;
        if constexpr (spot) s.minus_l_dot_s[i] = -(lx * light.spot_x + ly * light.spot_y + lz * light.spot_z);
    }
}

// power = power_base^exponent for one whole exponent: square-and-multiply, the pixel loop
// inside each step. Consumes power_base.
void power_uniform_whole(std::uint32_t exponent, int n, Scratch& s) {
    for (int i = 0; i < n; ++i) s.power[i] = 1.0f;
    for (; exponent != 0; exponent >>= 1) {
        if (exponent & 1u)
            for (int i = 0; i < n; ++i) s.power[i] *= s.power_base[i];
        for (int i = 0; i < n; ++i) s.power_base[i] *= s.power_base[i];
    }
}

// power = power_base^whole_shininess, per pixel: the same squarings for every pixel, each
// multiplying in the ones its own exponent's bits select (a blend, so still vectorized).
// Consumes power_base.
void power_per_pixel_whole(int bits, int n, Scratch& s) {
    for (int i = 0; i < n; ++i) s.power[i] = 1.0f;
    for (int bit = 0; bit < bits; ++bit) {
        const std::uint32_t mask = 1u << bit;
        for (int i = 0; i < n; ++i) {
            s.power[i] = (s.whole_shininess[i] & mask) ? s.power[i] * s.power_base[i] : s.power[i];
            s.power_base[i] *= s.power_base[i];
        }
    }
}

void shade_light(const Frame& frame, const LightTerms& light, int n, Scratch& s) {
    const LightModel& model = frame.inputs->light_model;
    with_bool(light.positional, [&](auto positional) {
        with_bool(light.spot, [&](auto spot) {
            with_bool(model.local_viewer, [&](auto local_viewer) {
                with_bool(model.specular_model == SpecularModel::blinn, [&](auto blinn) {
                    light_geometry<decltype(positional)::value, decltype(spot)::value,
                                   decltype(local_viewer)::value, decltype(blinn)::value>(light, n, s);
                });
            });
        });
    });

    if (light.spot) {
        // spot = max(−L·S, 0)^exponent inside the cone, 0 outside.
        for (int i = 0; i < n; ++i) s.power_base[i] = std::max(s.minus_l_dot_s[i], 0.0f);
        if (light.whole_spot_exponent) {
            power_uniform_whole(std::uint32_t(light.spot_exponent), n, s);
        } else {
            for (int i = 0; i < n; ++i) s.power[i] = std::pow(s.power_base[i], light.spot_exponent);
        }
        for (int i = 0; i < n; ++i) s.weight[i] *= s.minus_l_dot_s[i] >= light.cos_cutoff ? s.power[i] : 0.0f;
    }

    std::copy(s.specular_base, s.specular_base + n, s.power_base);
    if (frame.whole_shininess) {
        power_per_pixel_whole(frame.shininess_bits, n, s);
    } else {
        for (int i = 0; i < n; ++i) s.power[i] = std::pow(s.power_base[i], s.shininess[i]);
    }

    for (int i = 0; i < n; ++i) {
        const float w = s.weight[i];
        const float n_dot_l = s.n_dot_l[i];
        const float w_diffuse = w * std::max(n_dot_l, 0.0f);
        const float w_specular = n_dot_l > 0.0f ? w * s.power[i] : 0.0f;  // f = 0 where N·L <= 0
        for (int c = 0; c < 3; ++c) {
            s.ambient_sum[c][i] += w * light.ambient[c];
            s.diffuse_sum[c][i] += w_diffuse * light.diffuse[c];
            s.specular_sum[c][i] += w_specular * light.specular[c];
        }
    }
}

// I = e + A·ka + ka·ΣIa' + kd·ΣId' + ks·ΣIs', the clamp, the depth cue, the outputs.
void finish_chunk(const Frame& frame, std::size_t first, int n, const Scratch& s) {
    const GBuffer& g = *frame.gbuffer;
    const ShadingInputs& inputs = *frame.inputs;
    const ShadeRequest& request = *frame.request;
    ShadedImage& out = *frame.out;
    const auto& cue = inputs.depth_cue;
    float cue_scale = 0, cue_low = 0, cue_high = 0;
    if (cue) {
        cue_scale = (cue->sf - cue->sb) / (cue->zf - cue->zb);
        cue_low = std::min(cue->sb, cue->sf);
        cue_high = std::max(cue->sb, cue->sf);
    }
    for (int i = 0; i < n; ++i) {
        const std::size_t k = first + std::size_t(i);
        float unclamped[3], color[3];
        const std::uint32_t m = g.material[k];
        // An index past the table shades as background rather than reading past it.
        if (m == PHONGCL_BACKGROUND || m >= frame.materials.size()) {
            for (int c = 0; c < 3; ++c) unclamped[c] = color[c] = inputs.background[c];
        } else {
            const MaterialTerms& t = frame.materials[m];
            for (int c = 0; c < 3; ++c) {
                const float lit = t.ka[c] * s.ambient_sum[c][i] + t.kd[c] * s.diffuse_sum[c][i] +
                                  t.ks[c] * s.specular_sum[c][i];
                unclamped[c] = t.emission_plus_global_ambient[c] + (s.usable[i] ? lit : 0.0f);
                // std::max(0, x) puts 0 first, so a NaN (from a NaN light) becomes 0, not NaN.
                color[c] = std::min(std::max(0.0f, unclamped[c]), 1.0f);
            }
            if (cue) {
                const float d = s.usable[i] ? -g.pos_z[k] : inputs.far;
                const float z0 = (inputs.far - d) / (inputs.far - inputs.near);
                const float s0 = std::clamp(cue->sb + (z0 - cue->zb) * cue_scale, cue_low, cue_high);
                for (int c = 0; c < 3; ++c) color[c] = s0 * color[c] + (1.0f - s0) * cue->color[c];
            }
        }
        if (request.color) {
            out.red[k] = color[0];
            out.green[k] = color[1];
            out.blue[k] = color[2];
        }
        if (request.unclamped) {
            out.unclamped_red[k] = unclamped[0];
            out.unclamped_green[k] = unclamped[1];
            out.unclamped_blue[k] = unclamped[2];
        }
        if (request.rgba8) out.rgba8[k] = pack_rgba8(color[0], color[1], color[2]);
    }
}

// Denormals flushed to zero for the thread's lifetime in this scope, as the kernels build with
// -cl-denorms-are-zero: s^q of a grazing highlight is a denormal, and each operation on one
// takes a microcode assist on Intel cores (9.5x the loop's time there, bench/NOTES.md). The
// caller's own mode comes back on exit, since worker 0 is the calling thread.
class FlushDenormals {
public:
#if defined(__SSE__)
    FlushDenormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | _MM_FLUSH_ZERO_ON | _MM_DENORMALS_ZERO_ON); }
    ~FlushDenormals() { _mm_setcsr(saved_); }

private:
    unsigned saved_;
#endif
};

void shade_rows(const Frame& frame, std::atomic<int>& next_row) {
    const FlushDenormals flush;
    auto scratch = std::make_unique<Scratch>();
    const int width = frame.gbuffer->width;
    for (int y = next_row++; y < frame.gbuffer->height; y = next_row++) {
        for (int x0 = 0; x0 < width; x0 += kChunk) {
            const int n = std::min(kChunk, width - x0);
            const std::size_t first = std::size_t(y) * std::size_t(width) + std::size_t(x0);
            prepare_chunk(frame, first, n, *scratch);
            for (const LightTerms& light : frame.lights) shade_light(frame, light, n, *scratch);
            finish_chunk(frame, first, n, *scratch);
        }
    }
}

}  // namespace

CppLoopShader::CppLoopShader(int threads)
    : threads_(threads > 0 ? threads : std::max(1, int(std::thread::hardware_concurrency()))) {}

void CppLoopShader::shade(const GBuffer& gbuffer, const ShadingInputs& inputs, const ShadeRequest& request,
                          ShadedImage& out) {
    out.allocate(gbuffer.width, gbuffer.height, request);

    Frame frame{&gbuffer, &inputs, &request, &out, {}, {}, true, 0};
    frame.lights.reserve(inputs.lights.size());
    for (const Light& light : inputs.lights) frame.lights.push_back(light_terms(light));
    std::uint32_t largest_shininess = 0;
    for (const Material& m : inputs.materials) {
        frame.materials.push_back(material_terms(m, inputs.light_model.ambient));
        if (is_whole(m.shininess)) largest_shininess = std::max(largest_shininess, std::uint32_t(m.shininess));
        else frame.whole_shininess = false;
    }
    frame.shininess_bits = bit_length(largest_shininess);

    std::atomic<int> next_row{0};
    std::vector<std::thread> workers;
    for (int t = 1; t < threads_; ++t) workers.emplace_back(shade_rows, std::cref(frame), std::ref(next_row));
    shade_rows(frame, next_row);
    for (std::thread& worker : workers) worker.join();
}

}  // namespace phongcl::bench
