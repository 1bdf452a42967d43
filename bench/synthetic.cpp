// Benchmarks, synthetic inputs: deterministic G-buffers, materials and light sets.
#include "bench/synthetic.h"

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace phongcl::bench {

namespace {

// SplitMix64: a few operations per number and the same sequence on every compiler and
// standard library, which std::uniform_real_distribution does not promise.
class Random {
public:
    explicit Random(std::uint64_t seed) : state_(seed) {}

    std::uint64_t next() {
        std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    // Uniform in [0, 1), with the 24 bits a float holds.
    float unit() { return float(next() >> 40) * (1.0f / 16777216.0f); }
    float uniform(float lo, float hi) { return lo + (hi - lo) * unit(); }
    int below(int n) { return int(next() % std::uint64_t(n)); }

    // Uniform on the unit sphere: z uniform in [−1, 1] and the angle around it uniform.
    glm::vec3 unit_vector() {
        const float z = uniform(-1.0f, 1.0f);
        const float phi = uniform(0.0f, glm::two_pi<float>());
        const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        return {r * std::cos(phi), r * std::sin(phi), z};
    }
    glm::vec3 color(float lo, float hi) { return {uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)}; }

private:
    std::uint64_t state_;
};

const glm::vec3 kBoxCenter{0.0f, 0.0f, -0.5f * (kSyntheticNearestSurface + kSyntheticFarthestSurface)};

}  // namespace

const char* to_string(LightKind kind) {
    switch (kind) {
    case LightKind::point: return "point";
    case LightKind::directional: return "directional";
    case LightKind::spot: return "spot";
    }
    return "point";
}

LightKind parse_light_kind(const std::string& text) {
    for (LightKind kind : {LightKind::point, LightKind::directional, LightKind::spot})
        if (text == to_string(kind)) return kind;
    throw std::invalid_argument("light kind '" + text + "' is none of point, directional, spot");
}

GBuffer make_synthetic_gbuffer(int width, int height, int material_count, std::uint64_t seed) {
    if (width <= 0 || height <= 0 || material_count <= 0)
        throw std::invalid_argument("synthetic G-buffer: width, height and material count must be positive");
    GBuffer g(width, height);
    Random random(seed);
    const float tan_half_fovy = std::tan(glm::radians(45.0f) / 2.0f);
    const float aspect = float(width) / float(height);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
            // The ray through the pixel's center; row 0 is the top of the image.
            const float ndc_x = (2.0f * (float(x) + 0.5f) / float(width) - 1.0f) * aspect * tan_half_fovy;
            const float ndc_y = (1.0f - 2.0f * (float(y) + 0.5f) / float(height)) * tan_half_fovy;
            const float distance = random.uniform(kSyntheticNearestSurface, kSyntheticFarthestSurface);
            const glm::vec3 pos_view{ndc_x * distance, ndc_y * distance, -distance};
            // u + v for a uniform unit u leans toward the viewer and never faces away from it.
            const glm::vec3 v = glm::normalize(-pos_view);
            glm::vec3 h = random.unit_vector() + v;
            while (glm::dot(h, h) < 0.01f) h = random.unit_vector() + v;
            const glm::vec3 normal_view = glm::normalize(h) * random.uniform(0.9f, 1.1f);
            g.pos_x[i] = pos_view.x;
            g.pos_y[i] = pos_view.y;
            g.pos_z[i] = pos_view.z;
            g.normal_x[i] = normal_view.x;
            g.normal_y[i] = normal_view.y;
            g.normal_z[i] = normal_view.z;
            g.material[i] = std::uint32_t(random.below(material_count));
        }
    }
    return g;
}

std::vector<Material> make_synthetic_materials(int count, std::uint64_t seed, bool integer_shininess) {
    static const float kShininess[] = {1.0f, 5.0f, 16.0f, 32.0f, 64.0f, 128.0f};
    Random random(seed ^ 0x6D6174657269616Cull);
    std::vector<Material> materials(std::size_t(std::max(count, 0)));
    for (std::size_t j = 0; j < materials.size(); ++j) {
        Material& m = materials[j];
        m.diffuse = random.color(0.2f, 0.9f);
        m.ambient = 0.5f * m.diffuse;
        m.specular = glm::vec3(random.uniform(0.2f, 0.8f));
        m.emission = j % 3 == 2 ? random.color(0.0f, 0.05f) : glm::vec3(0.0f);
        m.shininess = kShininess[j % 6] + (integer_shininess ? 0.0f : 0.5f);
    }
    return materials;
}

std::vector<Light> make_synthetic_lights(LightKind kind, int count, std::uint64_t seed) {
    Random random(seed ^ 0x6C69676874730000ull);
    std::vector<Light> lights(std::size_t(std::max(count, 0)));
    const float share = 1.0f / float(std::max(count, 1));
    for (Light& light : lights) {
        const float strength = (kind == LightKind::directional ? 1.0f : 1.5f) * share;
        light.diffuse = random.color(0.5f, 1.0f) * strength;
        light.specular = glm::vec3(strength);
        light.ambient = random.color(0.0f, 0.1f) * share;
        if (kind == LightKind::directional) {
            // Toward the light, mostly from the viewer's side, some from behind the surfaces.
            light.position = glm::vec4(glm::normalize(random.unit_vector() + glm::vec3(0.0f, 0.0f, 0.7f)), 0.0f);
            continue;
        }
        // Anywhere in a shell around the box: in front of most surfaces, behind some.
        const glm::vec3 pos_view = kBoxCenter + random.unit_vector() * random.uniform(2.0f, 5.0f);
        light.position = glm::vec4(pos_view, 1.0f);
        light.constant_attenuation = 1.0f;
        light.linear_attenuation = 0.1f;
        light.quadratic_attenuation = 0.02f;
        if (kind == LightKind::spot) {
            const glm::vec3 aim = kBoxCenter + random.unit_vector() * random.uniform(0.0f, 1.5f);
            light.spot_direction = glm::normalize(aim - pos_view);
            light.spot_cutoff = random.uniform(15.0f, 60.0f);
            light.spot_exponent = float(random.below(33));
        }
    }
    return lights;
}

ShadingInputs make_synthetic_inputs(LightKind kind, int light_count, int material_count, std::uint64_t seed) {
    ShadingInputs inputs;
    inputs.lights = make_synthetic_lights(kind, light_count, seed);
    inputs.materials = make_synthetic_materials(material_count, seed);
    inputs.background = glm::vec3(0.05f, 0.05f, 0.1f);
    inputs.near = 1.0f;
    inputs.far = 10.0f;
    return inputs;
}

}  // namespace phongcl::bench
