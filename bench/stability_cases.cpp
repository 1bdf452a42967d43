// Benchmarks, the stability part: the hard inputs, built.
#include "bench/stability_cases.h"

#include "gbuffer/rasterizer.h"
#include "geometry/scene_meshes.h"

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <random>

namespace phongcl::bench {

namespace {

constexpr std::uint64_t kSeed = 20240612;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

std::string number_text(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", x);
    return text;
}

// A material with all four terms, so every term's failure shows.
Material case_material(float shininess) {
    Material m;
    m.ambient = glm::vec3(0.2f, 0.25f, 0.3f);
    m.diffuse = glm::vec3(0.6f, 0.5f, 0.4f);
    m.specular = glm::vec3(0.5f, 0.5f, 0.5f);
    m.emission = glm::vec3(0.02f, 0.01f, 0.0f);
    m.shininess = shininess;
    return m;
}

Light directional_light(glm::vec3 toward) {
    Light light;
    light.position = glm::vec4(glm::normalize(toward), 0.0f);
    light.ambient = glm::vec3(0.05f);
    light.diffuse = glm::vec3(0.7f);
    light.specular = glm::vec3(0.7f);
    return light;
}

Light point_light(glm::vec3 at, float kc = 1.0f, float kl = 0.0f, float kq = 0.0f) {
    Light light;
    light.position = glm::vec4(at, 1.0f);
    light.ambient = glm::vec3(0.05f);
    light.diffuse = glm::vec3(0.7f);
    light.specular = glm::vec3(0.7f);
    light.constant_attenuation = kc;
    light.linear_attenuation = kl;
    light.quadratic_attenuation = kq;
    return light;
}

ShadingInputs inputs_with(std::vector<Material> materials, std::vector<Light> lights) {
    ShadingInputs inputs;
    inputs.materials = std::move(materials);
    inputs.lights = std::move(lights);
    inputs.light_model.ambient = glm::vec3(0.1f);
    inputs.background = glm::vec3(0.0f, 0.0f, 0.1f);
    return inputs;
}

// A G-buffer, point by point: one row, or rows of `width` (culling needs tiles).
struct Points {
    std::vector<glm::vec3> positions, normals;
    std::vector<std::uint32_t> materials;
    int width = 0;  // 0: one row

    void add(glm::vec3 position, glm::vec3 normal, std::uint32_t material = 0) {
        positions.push_back(position);
        normals.push_back(normal);
        materials.push_back(material);
    }
    GBuffer gbuffer() const {
        const int w = width > 0 ? width : int(positions.size());
        GBuffer g(w, int(positions.size()) / w);
        for (std::size_t i = 0; i < positions.size(); ++i) g.set(i, positions[i], normals[i], materials[i]);
        return g;
    }
};

StabilityCase gbuffer_case(std::string group, std::string family, std::string parameter, double value,
                           std::string description, const Points& points, ShadingInputs inputs) {
    StabilityCase c;
    c.group = std::move(group);
    c.family = std::move(family);
    c.parameter = std::move(parameter);
    c.value = value;
    c.name = c.parameter.empty() ? c.family : c.family + ", " + c.parameter + " = " + number_text(value);
    c.description = std::move(description);
    c.gbuffer = points.gbuffer();
    c.inputs = std::move(inputs);
    return c;
}

// A normal at angle `alpha` from +z toward +x, of length `length`.
glm::vec3 tilted(double alpha, double length = 1.0) {
    return glm::vec3(float(length * std::sin(alpha)), 0.0f, float(length * std::cos(alpha)));
}

// Normals that make R·V = s for L = V = (0,0,1): N at half the angle whose cosine is s.
glm::vec3 normal_for_highlight(double s) { return tilted(std::acos(std::clamp(s, -1.0, 1.0)) / 2.0); }

// Random unit normals in the hemisphere toward the viewer (+z).
glm::vec3 random_facing_normal(std::mt19937_64& rng) {
    std::normal_distribution<float> gauss;
    glm::vec3 n(gauss(rng), gauss(rng), gauss(rng));
    n.z = std::abs(n.z) + 0.2f;
    return glm::normalize(n);
}

std::shared_ptr<StabilityScene> build_scene(Scene scene) {
    auto s = std::make_shared<StabilityScene>();
    s->scene = std::move(scene);
    s->meshes = build_scene_meshes(s->scene);
    s->table = build_material_table(s->scene, s->meshes);
    s->view = transform_to_view(s->scene, s->meshes, s->table.object_materials);
    s->inputs = make_shading_inputs(s->scene, view_from_world_double(s->scene.camera), s->table);
    s->gbuffer = rasterize_gbuffer(s->view);
    return s;
}

StabilityCase scene_case(std::string group, std::string family, std::string parameter, double value,
                         std::string description, std::shared_ptr<StabilityScene> scene,
                         std::shared_ptr<StabilityScene> reference) {
    StabilityCase c;
    c.group = std::move(group);
    c.family = std::move(family);
    c.parameter = std::move(parameter);
    c.value = value;
    c.name = c.parameter.empty() ? c.family : c.family + ", " + c.parameter + " = " + number_text(value);
    c.description = std::move(description);
    c.gbuffer = scene->gbuffer;
    c.inputs = scene->inputs;
    c.scene = scene;
    c.reference_scene = reference ? reference : scene;
    return c;
}

// ---- Normals ----------------------------------------------------------------------------

void add_normal_cases(std::vector<StabilityCase>& out) {
    const ShadingInputs one_light = inputs_with({case_material(32.0f)}, {directional_light({0.3f, 0.4f, 1.0f})});
    const glm::vec3 p(0.2f, -0.1f, -3.0f);
    {
        Points points;
        for (int k = 0; k < 16; ++k) points.add(p + glm::vec3(0.01f * float(k), 0.0f, 0.0f), glm::vec3(0.0f));
        points.add(p, glm::vec3(0.0f, -0.0f, 0.0f));
        out.push_back(gbuffer_case("normals", "normal zero", "", NAN,
                                   "N = (0,0,0) and (0,-0,0): no direction; OpenGL leaves it undefined, phongcl "
                                   "gives emission + global ambient",
                                   points, one_light));
    }
    {
        Points points;
        for (glm::vec3 n : {glm::vec3(kNaN, 0, 1), glm::vec3(0, kNaN, 0), glm::vec3(kNaN), glm::vec3(1, 1, kNaN)})
            points.add(p, n);
        out.push_back(gbuffer_case("normals", "normal NaN", "", NAN, "a NaN component in N", points, one_light));
    }
    {
        Points points;
        for (glm::vec3 n : {glm::vec3(kInf, 0, 1), glm::vec3(0, -kInf, 0), glm::vec3(kInf, kInf, kInf),
                            glm::vec3(kInf, -kInf, 1)})
            points.add(p, n);
        out.push_back(gbuffer_case("normals", "normal Inf", "", NAN, "an infinite component in N", points, one_light));
    }
    // An interpolated normal across a large triangle shrinks (between opposite normals it
    // passes through 0); a scaled one grows. Usable from 2^-40 to 2^40 (kernels/phongcl_shared.h).
    for (int log2_length : {-60, -41, -39, -20, -1, 0, 20, 39, 41, 60}) {
        std::mt19937_64 rng(kSeed + std::uint64_t(log2_length + 100));
        Points points;
        for (int k = 0; k < 32; ++k) points.add(p, std::ldexp(1.0f, log2_length) * random_facing_normal(rng));
        out.push_back(gbuffer_case("normals", "normal length", "log2 length", log2_length,
                                   "32 normals facing the viewer scaled by 2^k; usable between 2^-40 and 2^40",
                                   points, one_light));
    }
    {
        // N exactly perpendicular to L: N·L = 0 gives no diffuse and f = 0 (no highlight, even
        // with q = 0, whose highlight is 1 everywhere else).
        Points points;
        for (int k = 0; k < 8; ++k) {
            const double a = 0.2 * k;
            points.add(p, glm::vec3(0.0f, float(std::cos(a)), float(std::sin(a))), k % 2);
        }
        ShadingInputs inputs = inputs_with({case_material(32.0f), case_material(0.0f)}, {directional_light({1, 0, 0})});
        out.push_back(gbuffer_case("normals", "N perpendicular to L", "", NAN,
                                   "N·L = 0 exactly, q = 32 and q = 0", points, inputs));
    }
    for (double n_dot_l : {1e-7, -1e-7}) {
        // A light grazing the surface: its highlight is switched by f, a jump at N·L = 0, and
        // q = 0 (a full highlight) makes the jump as large as it gets. The normals are turned
        // every way about L, N·L = ±1e-7 in double before they are rounded to float, so the
        // float N·L carries a few 1e-8 of rounding: about the size of N·L itself.
        std::mt19937_64 rng(kSeed + 3);
        const glm::dvec3 l = glm::normalize(glm::dvec3(0.3, 0.5, 0.8));
        Points points;
        for (int k = 0; k < 24; ++k) {
            const glm::dvec3 t = glm::normalize(glm::cross(l, glm::dvec3(random_facing_normal(rng))));
            const glm::dvec3 n = n_dot_l * l + std::sqrt(1.0 - n_dot_l * n_dot_l) * t;
            points.add(p + glm::vec3(0, 0.01f * float(k), 0), glm::vec3(n), std::uint32_t(k % 3));
        }
        ShadingInputs inputs = inputs_with({case_material(0.0f), case_material(1.0f), case_material(32.0f)},
                                           {directional_light(glm::vec3(l))});
        out.push_back(gbuffer_case("normals", "grazing light", "N·L", n_dot_l,
                                   "a directional light at N·L = ±1e-7 (in double, before rounding to float) for "
                                   "24 normals turned about it, q = 0, 1, 32: the highlight switches at N·L = 0",
                                   points, inputs));
    }
}

// ---- Lights -----------------------------------------------------------------------------

void add_light_cases(std::vector<StabilityCase>& out) {
    std::mt19937_64 rng(kSeed + 1);
    const glm::vec3 p(0.25f, 0.5f, -3.0f);
    auto normals_around = [&](Points& points, glm::vec3 at, int count) {
        for (int k = 0; k < count; ++k) {
            const glm::vec3 n = random_facing_normal(rng);
            points.add(at, k % 4 == 3 ? -n : n);  // a quarter face away from the light
        }
    };
    for (double d : {0.0, 1e-6, 1e8}) {
        Points points;
        normals_around(points, p, 16);
        const glm::vec3 offset = glm::normalize(glm::vec3(0.3f, 0.4f, 1.0f)) * float(d);
        // kq scaled so that attenuation is about 1/2 at d = 1e8, as if the light were meant
        // to reach; kc = 1 keeps it finite at d = 0.
        Light light = point_light(p + offset, 1.0f, 0.0f, d > 1.0 ? float(1.0 / (d * d)) : 0.0f);
        light.diffuse = light.specular = glm::vec3(d > 1.0 ? 1.5f : 0.7f);
        out.push_back(gbuffer_case("lights", "point light distance", "d", d,
                                   "a point light at distance d from the shaded point (d = 0: at it; OpenGL then "
                                   "has no L, phongcl gives no diffuse or highlight)",
                                   points, inputs_with({case_material(32.0f)}, {light})));
    }
    for (double d : {1e-1, 1e-4, 1e-10, 1e-20, 0.0}) {
        // kc = 0: the attenuation 1/(kq d²) grows without bound; phongcl caps it at 2^64. The
        // point sits near the eye so that d is representable next to it.
        Points points;
        const glm::vec3 at(0.0f, 0.0f, -float(std::max(3.0 * d, 1e-30)));
        normals_around(points, at, 16);
        Light light = point_light(at + glm::vec3(0.0f, 0.0f, float(d)), 0.0f, 0.0f, 1.0f);
        light.ambient = glm::vec3(0.0f);  // so that the faces turned away stay dark, not saturated
        out.push_back(gbuffer_case("lights", "kc = 0 as d -> 0", "d", d,
                                   "a point light with kc = 0, kq = 1 at distance d: 1/d² capped at 2^64; a quarter "
                                   "of the normals face away",
                                   points, inputs_with({case_material(32.0f)}, {light})));
    }
    {
        Points points;
        normals_around(points, p, 32);
        Light light = point_light(p + glm::vec3(1.0f, 2.0f, 2.0f));
        light.ambient = glm::vec3(0.0f);
        light.diffuse = light.specular = glm::vec3(1e6f);
        out.push_back(gbuffer_case("lights", "light of intensity 1e6", "", NAN,
                                   "diffuse and specular 1e6: everything it reaches saturates; a quarter of the "
                                   "normals face away",
                                   points, inputs_with({case_material(32.0f)}, {light})));
    }
    {
        // L lights of 1/L each, up to 65,536 of 1/65,536: the float sum against the double
        // one. The lights of a smaller L are the first of the largest, made brighter.
        std::mt19937_64 sum_rng(kSeed + 5);
        Points points;
        for (int k = 0; k < 32; ++k) points.add(p + glm::vec3(0.02f * float(k % 8), 0.02f * float(k / 8), 0.0f),
                                               random_facing_normal(sum_rng));
        std::vector<Light> all;
        std::uniform_real_distribution<float> spread(-4.0f, 4.0f);
        for (int m = 0; m < 65536; ++m) {
            Light light = point_light(p + glm::vec3(spread(sum_rng), spread(sum_rng), 4.0f + 0.5f * spread(sum_rng)));
            light.ambient = glm::vec3(0.0f);
            all.push_back(light);
        }
        for (int count : {1, 16, 256, 4096, 65536}) {
            std::vector<Light> lights(all.begin(), all.begin() + count);
            for (Light& light : lights) light.diffuse = light.specular = glm::vec3(1.0f / float(count));
            out.push_back(gbuffer_case("lights", "L lights of 1/L each", "L", count,
                                       "L point lights of intensity 1/L each (a power of two), spread over an 8×8×4 "
                                       "box in front of the points: the sum is about as bright as one light",
                                       points, inputs_with({case_material(32.0f)}, std::move(lights))));
        }
    }
    {
        // 1,000 lights that each add about 1/600: the sum crosses 1 across the row of normals.
        Points points;
        for (int k = 0; k < 48; ++k) points.add(p, tilted(-1.2 + 2.4 * k / 47.0));
        std::vector<Light> lights;
        std::uniform_real_distribution<float> jitter(-0.05f, 0.05f);
        for (int m = 0; m < 1000; ++m) {
            Light light = directional_light({jitter(rng), jitter(rng), 1.0f});
            light.ambient = glm::vec3(0.0f);
            light.diffuse = glm::vec3(1.0f / 600.0f, 1.0f / 800.0f, 1.0f / 1000.0f);
            light.specular = glm::vec3(0.0f);
            lights.push_back(light);
        }
        out.push_back(gbuffer_case("lights", "1,000 lights saturating together", "", NAN,
                                   "1,000 directional lights of about 1/600 each, normals tilted so the sum "
                                   "crosses 1 (the clamp) along the row",
                                   points, inputs_with({case_material(0.0f)}, std::move(lights))));
    }
}

// ---- Powers -----------------------------------------------------------------------------

// R·V values a highlight sweep visits: its peak, just below, the middle, zero and just below zero.
const std::vector<double>& highlight_bases() {
    static const std::vector<double> s = {1.0, 1.0 - 1e-7, 1.0 - 1e-6, 1.0 - 1e-4, 0.999, 0.99, 0.9, 0.7, 0.5,
                                          0.2, 1e-3,       1e-7,       0.0,        -1e-7, -1e-3, -0.3};
    return s;
}

void add_power_cases(std::vector<StabilityCase>& out) {
    const glm::vec3 p(0.0f, 0.0f, -3.0f);
    const Light head_on = directional_light({0, 0, 1});  // L = V = (0,0,1): R·V = cos 2α
    for (double q : {0.0, 1e-3, 1.0, 32.0, 96.078431, 128.0, 1000.0}) {
        Points points;
        for (double s : highlight_bases()) points.add(p, normal_for_highlight(s));
        out.push_back(gbuffer_case("powers", "shininess", "q", q,
                                   "R·V from 1 down to -0.3 (1 - 1e-7, 0, -1e-7 among them), L = V; q = 0 with "
                                   "R·V <= 0 is 0^0, which OpenGL defines as 1",
                                   points, inputs_with({case_material(float(q))}, {head_on})));
    }
    // R·V at a highlight's peak and just below 0, with the normals turned about the view axis
    // so that each rounds differently: x^q multiplies the 2^-24 a float x near 1 carries by q;
    // q < 1 steepens without bound near 0, and 0^0 = 1.
    for (double s : {1.0 - 1e-7, -1e-7}) {
        const std::vector<double> exponents = s > 0 ? std::vector<double>{32.0, 128.0, 1000.0}
                                                    : std::vector<double>{0.0, 1e-3, 32.0};
        for (double q : exponents) {
            Points points;
            const double alpha = std::acos(s) / 2.0;
            for (int k = 0; k < 16; ++k) {
                const double phi = 0.39 * k;
                points.add(p, glm::vec3(float(std::sin(alpha) * std::cos(phi)), float(std::sin(alpha) * std::sin(phi)),
                                        float(std::cos(alpha))));
            }
            out.push_back(gbuffer_case("powers", s > 0 ? "R·V = 1 - 1e-7" : "R·V = -1e-7", "q", q,
                                       std::string("16 normals turned about the view axis with R·V = ") +
                                           (s > 0 ? "1 - 1e-7" : "-1e-7") + " for L = V",
                                       points, inputs_with({case_material(float(q))}, {head_on})));
        }
    }
    // Spots: the light at the eye pointing down -z; the points at 3 units, theta off its axis.
    auto spot_points = [&](const std::vector<double>& thetas) {
        Points points;
        for (double theta : thetas) {
            const glm::vec3 at(float(3.0 * std::sin(theta)), 0.0f, float(-3.0 * std::cos(theta)));
            points.add(at, -glm::normalize(at));
        }
        return points;
    };
    auto spot_light = [](float exponent, float cutoff) {
        Light light = point_light({0, 0, 0});
        light.spot_direction = {0, 0, -1};
        light.spot_exponent = exponent;
        light.spot_cutoff = cutoff;
        return light;
    };
    std::vector<double> thetas;
    for (int k = 0; k < 24; ++k) thetas.push_back(k * (glm::pi<double>() / 2.0) / 23.0);
    for (double e : {0.0, 1.0, 128.0})
        out.push_back(gbuffer_case("powers", "spot exponent", "e", e,
                                   "points 0 to 90 degrees off a spot's axis, cutoff 90: the last one on the "
                                   "cone's edge, where exponent 0 makes the cone's jump a full one",
                                   spot_points(thetas), inputs_with({case_material(32.0f)}, {spot_light(float(e), 90.0f)})));
    for (double cutoff : {0.0, 90.0, 180.0})
        out.push_back(gbuffer_case("powers", "spot cutoff", "cutoff", cutoff,
                                   "points 0 to 90 degrees off a spot's axis, exponent 2",
                                   spot_points(thetas), inputs_with({case_material(32.0f)}, {spot_light(2.0f, float(cutoff))})));
    {
        // Exactly on the edge: -L·S = cos(cutoff) in double, which float directions can only
        // approach within a rounding: the cone's jump makes it ill-conditioned.
        std::vector<double> edge;
        for (double cutoff : {10.0, 30.0, 45.0, 60.0}) edge.push_back(cutoff * glm::pi<double>() / 180.0);
        Points points = spot_points(edge);
        std::vector<Light> lights;
        for (double cutoff : {10.0, 30.0, 45.0, 60.0}) lights.push_back(spot_light(0.0f, float(cutoff)));
        // One light per point would need four cases; four lights, each with its point on its edge.
        for (Light& light : lights) light.diffuse = light.specular = glm::vec3(0.25f);
        out.push_back(gbuffer_case("powers", "point on a cone's edge", "", NAN,
                                   "four spots of cutoffs 10, 30, 45, 60 degrees, a point on each one's edge",
                                   points, inputs_with({case_material(32.0f)}, std::move(lights))));
    }
}

// ---- Depth cue --------------------------------------------------------------------------

void add_depth_cue_cases(std::vector<StabilityCase>& out) {
    auto cued = [](DepthCue cue) {
        ShadingInputs inputs = inputs_with({case_material(32.0f)}, {directional_light({0.2f, 0.3f, 1.0f})});
        cue.sf = 1.0f;
        cue.sb = 0.1f;
        cue.color = glm::vec3(0.5f, 0.6f, 0.7f);
        inputs.depth_cue = cue;
        inputs.near = 1.0f;
        inputs.far = 21.0f;
        return inputs;
    };
    // z0 = (far - d)/(far - near) runs over [0, 1] as the points go from the far plane to the
    // near one (and a little outside, as a G-buffer from another tool may).
    auto depths = [](double from_z0, double to_z0, int count) {
        Points points;
        for (int k = 0; k < count; ++k) {
            const double z0 = from_z0 + (to_z0 - from_z0) * k / (count - 1);
            const double d = 21.0 - 20.0 * z0;
            points.add({0.1f, 0.1f, float(-d)}, {0.1f, 0.2f, 1.0f});
        }
        return points;
    };
    DepthCue outside;
    outside.zb = 0.3f;
    outside.zf = 0.6f;
    out.push_back(gbuffer_case("depth cue", "depth cue, z0 outside [zb, zf]", "", NAN,
                               "zb = 0.3, zf = 0.6, points from z0 = -0.05 to 1.05: s0 is held to [sb, sf]",
                               depths(-0.05, 1.05, 45), cued(outside)));
    DepthCue narrow;
    narrow.zb = 0.5f;
    narrow.zf = 0.5f + 1e-6f;
    out.push_back(gbuffer_case("depth cue", "depth cue, zf - zb = 1e-6", "", NAN,
                               "the whole ramp of s0 within 1e-6 of z0: a step, ill-conditioned at it",
                               depths(0.5 - 4e-6, 0.5 + 5e-6, 19), cued(narrow)));
}

// ---- Scale ------------------------------------------------------------------------------

// A unit sphere with a highlight, seen from 4 units and lit by a point light, `scale` times
// as large and moved `offset` away from the world's origin (the camera and the light with it).
Scene sphere_scene(glm::dvec3 offset, double scale) {
    Scene scene;
    scene.image.width = 64;
    scene.image.height = 48;
    scene.image.background = glm::vec3(0.0f, 0.0f, 0.1f);
    auto at = [&](glm::dvec3 p) { return glm::vec3(offset + scale * p); };
    scene.camera.eye = at({0.3, 0.2, 4.0});
    scene.camera.target = at({0.0, 0.0, 0.0});
    scene.camera.near = float(0.5 * scale);
    scene.camera.far = float(20.0 * scale);
    scene.camera.fovy = 35.0f;
    scene.light_model.ambient = glm::vec3(0.1f);
    scene.materials = {case_material(32.0f)};
    scene.material_names = {""};
    Light light = point_light(at({2.0, 3.0, 3.0}));
    scene.lights = {light};
    Object sphere;
    sphere.mesh = "sphere";
    sphere.material = 0;
    sphere.tessellation = 64;
    sphere.transform.translate = at({0.0, 0.0, 0.0});
    sphere.transform.scale = glm::vec3(float(scale));
    scene.objects = {sphere};
    return scene;
}

// The same scene with its float positions taken relative to `offset` in double: what the
// far scene says, without the distance.
Scene moved_back(const Scene& far, glm::dvec3 offset) {
    Scene scene = far;
    auto back = [&](glm::vec3 p) { return glm::vec3(glm::dvec3(p) - offset); };
    scene.camera.eye = back(far.camera.eye);
    scene.camera.target = back(far.camera.target);
    for (Light& light : scene.lights) light.position = glm::vec4(back(glm::vec3(light.position)), 1.0f);
    for (Object& object : scene.objects) object.transform.translate = back(object.transform.translate);
    return scene;
}

void add_scale_cases(std::vector<StabilityCase>& out) {
    for (double distance : {1e3, 1e5, 1e6, 1e7}) {
        const glm::dvec3 offset = glm::dvec3(1.0, 0.6, 0.8) * distance;
        const Scene far = sphere_scene(offset, 1.0);
        out.push_back(scene_case("scale", "scene far from the origin", "distance", distance,
                                 "a unit sphere, its camera 4 units away and its light, all moved this far from "
                                 "the world's origin; the reference renders the same float positions taken "
                                 "relative to the sphere in double",
                                 build_scene(far), build_scene(moved_back(far, offset))));
    }
    for (double scale : {1e-2, 1e-4, 1e-6}) {
        out.push_back(scene_case("scale", "tiny scene", "size", scale,
                                 "the sphere scene scaled down to this size (camera, near and far planes, light "
                                 "with it; no attenuation); the reference is the unit-size scene",
                                 build_scene(sphere_scene(glm::dvec3(0.0), scale)),
                                 build_scene(sphere_scene(glm::dvec3(0.0), 1.0))));
    }
    // Points around (0, 0, -d) with a light 1 unit from them: half's rounding of positions is
    // 2^-11 of d (1 unit at 2,048), and past 65,504 a coordinate is Inf.
    for (double d : {100.0, 1000.0, 2048.0, 4096.0, 16384.0, 65504.0, 70000.0}) {
        std::mt19937_64 rng(kSeed + 7);
        std::uniform_real_distribution<float> spread(-0.5f, 0.5f);
        Points points;
        for (int k = 0; k < 32; ++k)
            points.add({spread(rng), spread(rng), float(-d) + spread(rng)}, random_facing_normal(rng));
        Light light = point_light({0.3f, 0.8f, float(-d) + 0.7f}, 1.0f, 0.0f, 0.5f);
        out.push_back(gbuffer_case("scale", "distance from the eye", "d", d,
                                   "32 points within half a unit of (0,0,-d), a point light 1.1 units from their "
                                   "center: half precision rounds d to 2^-11 d",
                                   points, inputs_with({case_material(32.0f)}, {light})));
    }
}

// ---- Interpolation ----------------------------------------------------------------------

void add_interpolation_cases(std::vector<StabilityCase>& out) {
    // A 4×4 floor seen from 3 above, a point light 0.6 above it off center, q = 64: a small
    // highlight inside a triangle, which Gouraud's vertices never see at low tessellation.
    for (int tessellation : {1, 4, 16, 64}) {
        Scene scene;
        scene.image.width = 96;
        scene.image.height = 96;
        scene.camera.eye = {0.0f, 3.0f, 0.0f};
        scene.camera.target = {0.0f, 0.0f, 0.0f};
        scene.camera.up = {0.0f, 0.0f, -1.0f};
        scene.camera.fovy = 60.0f;
        scene.camera.near = 0.5f;
        scene.camera.far = 10.0f;
        scene.light_model.ambient = glm::vec3(0.1f);
        scene.light_model.local_viewer = true;
        Material m = case_material(64.0f);
        m.specular = glm::vec3(0.8f);
        scene.materials = {m};
        scene.material_names = {""};
        scene.lights = {point_light({0.35f, 0.6f, 0.25f}, 1.0f, 0.0f, 0.5f)};
        Object floor;
        floor.mesh = "plane";
        floor.material = 0;
        floor.tessellation = tessellation;
        floor.transform.scale = glm::vec3(2.0f, 1.0f, 2.0f);
        scene.objects = {floor};
        out.push_back(scene_case("interpolation", "highlight inside a large triangle", "tessellation", tessellation,
                                 "a floor cut into n×n squares under a point light 0.6 above it (q = 64, local "
                                 "viewer): Gouraud and flat against the per-pixel reference",
                                 build_scene(scene), nullptr));
    }
    // Back faces: a plane seen from below, cull none, with and without two-sided lighting.
    for (bool two_side : {false, true}) {
        Scene scene;
        scene.image.width = 48;
        scene.image.height = 48;
        scene.camera.eye = {0.2f, -3.0f, 0.1f};
        scene.camera.target = {0.0f, 0.0f, 0.0f};
        scene.camera.up = {0.0f, 0.0f, -1.0f};
        scene.camera.near = 0.5f;
        scene.camera.far = 10.0f;
        scene.light_model.two_side = two_side;
        scene.materials = {case_material(16.0f)};
        scene.material_names = {""};
        scene.lights = {point_light({0.4f, -2.0f, 0.3f})};
        Object plane;
        plane.mesh = "plane";
        plane.material = 0;
        plane.cull = CullFace::none;
        plane.tessellation = 4;
        scene.objects = {plane};
        out.push_back(scene_case("normals", "back faces", "twoSide", two_side ? 1.0 : 0.0,
                                 "a plane seen from behind, lit from the camera's side, cull none: one-sided, "
                                 "ambient only; two-sided, lit with the flipped normal",
                                 build_scene(scene), nullptr));
    }
}

// ---- Denormals and non-finite positions ------------------------------------------------

void add_denormal_cases(std::vector<StabilityCase>& out) {
    const glm::vec3 p(0.0f, 0.0f, -3.0f);
    {
        // s^128 of s in [0.4, 0.6] is 1e-51 to 4e-29: denormal or zero in float along the way;
        // a spot exponent of 128 at 0.5 likewise; coefficients that are denormal themselves.
        Points points;
        for (int k = 0; k < 16; ++k) points.add(p, normal_for_highlight(0.4 + 0.2 * k / 15.0));
        Light light = directional_light({0, 0, 1});
        Material m = case_material(128.0f);
        m.specular = glm::vec3(1e-39f, 0.5f, 1.0f);
        ShadingInputs inputs = inputs_with({m}, {light});
        Light weak = point_light({0.5f, 0.0f, 0.0f});
        weak.diffuse = glm::vec3(1e-40f);
        weak.specular = glm::vec3(3e-39f);
        weak.spot_direction = {0, 0, -1};
        weak.spot_exponent = 128.0f;
        weak.spot_cutoff = 90.0f;
        inputs.lights.push_back(weak);
        out.push_back(gbuffer_case("denormals", "denormal intermediates", "", NAN,
                                   "s^128 for s in [0.4, 0.6], a spot exponent of 128, denormal light and "
                                   "material coefficients: flushed to zero by the kernels, kept by the C++ loop",
                                   points, inputs));
    }
    {
        Points points;
        for (glm::vec3 n : {glm::vec3(1e-40f, 0, 1), glm::vec3(1e-40f, 1e-40f, 1e-40f), glm::vec3(0, 1e-45f, 0),
                            glm::vec3(0x1p-40f, 0, 0)})
            points.add(p, n);
        for (glm::vec3 q : {glm::vec3(1e-40f, 0, -1e-40f), glm::vec3(0, 0, -1e-45f)}) points.add(q, {0, 0, 1});
        out.push_back(gbuffer_case("denormals", "denormal G-buffer values", "", NAN,
                                   "normals with denormal components (all below 2^-40: unusable), positions "
                                   "within a denormal of the eye",
                                   points, inputs_with({case_material(32.0f)}, {point_light({0.3f, 0.2f, 1.0f})})));
    }
    {
        Points points;
        for (glm::vec3 q : {glm::vec3(kNaN, 0, -3), glm::vec3(0, kInf, -3), glm::vec3(0, 0, -kInf),
                            glm::vec3(kNaN), glm::vec3(1e30f, 0, -3)})
            points.add(q, {0, 0, 1});
        ShadingInputs inputs = inputs_with({case_material(32.0f)}, {point_light({0.3f, 0.2f, 1.0f})});
        inputs.light_model.local_viewer = true;
        out.push_back(gbuffer_case("denormals", "NaN and Inf positions", "", NAN,
                                   "NaN, Inf and 1e30 positions under a local viewer (what -cl-fast-relaxed-math "
                                   "may assume away)",
                                   points, inputs));
    }
}

// ---- Culling ----------------------------------------------------------------------------

void add_culling_cases(std::vector<StabilityCase>& out) {
    // Many weak lights over a 64×64 floor, each too weak to matter alone: the budget is spent
    // in full at most pixels, the adversarial case for a bound that sums dropped lights.
    std::mt19937_64 rng(kSeed + 11);
    Points points;
    points.width = 64;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            points.add({(float(x) - 31.5f) * 0.1f, -1.0f, -3.0f - float(y) * 0.1f}, {0.0f, 1.0f, 0.0f});
    std::uniform_real_distribution<float> across(-3.5f, 3.5f), depth(-9.5f, -2.5f), height(-0.9f, 0.0f);
    std::vector<Light> lights;
    for (int m = 0; m < 1024; ++m) {
        Light light = point_light({across(rng), height(rng), depth(rng)}, 1.0f, 0.0f, 4.0f);
        light.ambient = glm::vec3(0.0f);
        light.diffuse = light.specular = glm::vec3(0.02f);
        lights.push_back(light);
    }
    out.push_back(gbuffer_case("culling", "many weak lights", "", NAN,
                               "1,024 point lights 0 to 0.9 above a floor of 64×64 points, each adding 0.02 at most "
                               "(kq = 4): culling may drop what sums to its budget",
                               points, inputs_with({case_material(32.0f)}, std::move(lights))));
}

}  // namespace

const std::vector<std::string>& stability_groups() {
    static const std::vector<std::string> groups = {"normals", "lights",  "powers",    "depth cue",
                                                    "scale",   "interpolation", "denormals", "culling"};
    return groups;
}

std::vector<StabilityCase> stability_cases() {
    std::vector<StabilityCase> cases;
    add_normal_cases(cases);
    add_light_cases(cases);
    add_power_cases(cases);
    add_depth_cue_cases(cases);
    add_scale_cases(cases);
    add_interpolation_cases(cases);
    add_denormal_cases(cases);
    add_culling_cases(cases);
    std::stable_sort(cases.begin(), cases.end(), [](const StabilityCase& a, const StabilityCase& b) {
        const auto& g = stability_groups();
        return std::find(g.begin(), g.end(), a.group) < std::find(g.begin(), g.end(), b.group);
    });
    return cases;
}

std::vector<StabilityCase> quick_stability_cases() {
    std::vector<StabilityCase> cases = stability_cases();
    cases.erase(std::remove_if(cases.begin(), cases.end(),
                               [](const StabilityCase& c) { return c.inputs.lights.size() > 2000; }),
                cases.end());
    return cases;
}

}  // namespace phongcl::bench
