// Tests for stage 3, rasterization: perspective-correct interpolation against analytic surfaces.
#include "geometry/primitives.h"
#include "geometry/sphere_tessellation.h"
#include "support/raster_fixtures.h"

#include <catch2/catch.hpp>

#include <glm/gtc/constants.hpp>

using namespace phongcl;
using namespace phongcl::testing;

namespace {

// The eye-space ray through the center of pixel (x, y) of a perspective camera at the origin.
glm::dvec3 pixel_ray(const Scene& scene, double x, double y) {
    const double tan_half = std::tan(glm::radians(double(scene.camera.fovy)) / 2.0);
    const double aspect = double(scene.image.width) / scene.image.height;
    const double ndc_x = (x + 0.5) / scene.image.width * 2.0 - 1.0;
    const double ndc_y = 1.0 - (y + 0.5) / scene.image.height * 2.0;
    return {ndc_x * tan_half * aspect, ndc_y * tan_half, -1.0};
}

glm::dvec3 position_at(const GBuffer& g, std::size_t i) { return {g.pos_x[i], g.pos_y[i], g.pos_z[i]}; }
glm::dvec3 normal_at(const GBuffer& g, std::size_t i) { return {g.normal_x[i], g.normal_y[i], g.normal_z[i]}; }

}  // namespace

TEST_CASE("Positions on a tilted plane match the analytic ray-plane intersection at every pixel", "[raster][interpolation]") {
    const int width = 200, height = 150;
    for (int subdivisions : {1, 5}) {
        Scene scene = camera_scene(width, height, {0, 0, 0}, {0, 0, -1}, 50.0f, 0.5f, 200.0f);
        Transform t;
        t.scale = glm::vec3(20.0f);
        t.rotate_degrees = {70.0f, 15.0f, 0.0f};  // steeply receding: depth varies about tenfold
        t.translate = {0.0f, -2.0f, -10.0f};
        scene.objects.push_back(object_with(CullFace::none, t));
        const Drawn drawn = draw(scene, {make_plane(subdivisions)});

        const glm::dmat4 view_from_object(world_from_object(t));  // the camera sits at the world origin
        const glm::dvec3 point = glm::dvec3(view_from_object * glm::dvec4(0, 0, 0, 1));
        const glm::dvec3 normal = glm::normalize(glm::transpose(glm::inverse(glm::dmat3(view_from_object))) * glm::dvec3(0, 1, 0));
        auto hit = [&](double x, double y) {
            const glm::dvec3 d = pixel_ray(scene, x, y);
            return d * (glm::dot(normal, point) / glm::dot(normal, d));
        };
        std::size_t checked = 0;
        double worst = 0.0;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const std::size_t i = std::size_t(y * width + x);
                if (!drawn.gbuffer.covered(i)) continue;
                const glm::dvec3 expected = hit(x, y);
                // Vertices snap to 1/256 pixel, so allow a hundredth of the pixel's footprint.
                const double footprint = std::max(glm::length(hit(x + 1, y) - expected), glm::length(hit(x, y + 1) - expected));
                const double error = glm::length(position_at(drawn.gbuffer, i) - expected);
                INFO("pixel " << x << ", " << y << " error " << error << " footprint " << footprint);
                REQUIRE(error <= 0.01 * footprint + 1e-5 * glm::length(expected));
                REQUIRE(angle_between(normal_at(drawn.gbuffer, i), normal) < 1e-5);
                worst = std::max(worst, error / footprint);
                ++checked;
            }
        REQUIRE(checked > std::size_t(width * height / 4));
    }
}

TEST_CASE("A tessellated sphere differs from the ray-cast sphere only at its outline, less as tessellation grows", "[raster][interpolation]") {
    const int width = 160, height = 120;
    const double distance = 4.0;
    std::size_t previous_mismatches = SIZE_MAX;
    double previous_worst_angle = 1e9;
    for (int segments : {12, 24, 48, 96}) {
        Scene scene = camera_scene(width, height, {0, 0, float(distance)}, {0, 0, 0});
        scene.objects.push_back(object_with(CullFace::back));
        const Mesh sphere = make_sphere(segments);
        const Drawn drawn = draw(scene, {sphere});
        // The outline of the polyhedron lies between the circles of its inscribed and
        // circumscribed balls: mismatches may only lie in that annulus.
        const double tan_half = std::tan(glm::radians(22.5));
        auto radius_pixels = [&](double r) { return std::tan(std::asin(r / distance)) / tan_half * height / 2.0; };
        const double outer = radius_pixels(1.0), inner = radius_pixels(1.0 - sphere_max_deviation(segments));
        // A pixel's interpolated normal and the radial direction of the point it sees both lie in
        // the spherical triangle of one face's vertex normals: their angle is at most the face's
        // widest vertex-to-vertex angle, plus what the gap δ between the polyhedron and the sphere
        // shifts the hit point, which stays small where the surface faces the viewer (n·v ≥ ½).
        double face_span = 0.0;
        for (const glm::uvec3& t : sphere.triangles)
            for (int k = 0; k < 3; ++k)
                face_span = std::max(face_span, angle_between(glm::dvec3(sphere.positions[t[k]]),
                                                              glm::dvec3(sphere.positions[t[(k + 1) % 3]])));
        const double normal_bound = face_span + 2.0 * sphere_max_deviation(segments);

        std::size_t mismatches = 0;
        double worst_angle = 0.0;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const std::size_t i = std::size_t(y * width + x);
                const glm::dvec3 eye(0, 0, distance);
                const glm::dvec3 d = glm::normalize(pixel_ray(scene, x, y));  // the view is a pure translation
                const double b = glm::dot(eye, d), c = glm::dot(eye, eye) - 1.0, disc = b * b - c;
                const bool hit = disc >= 0.0;
                const double r = glm::length(glm::dvec2(x + 0.5 - width / 2.0, y + 0.5 - height / 2.0));
                INFO("segments " << segments << " pixel " << x << ", " << y << " radius " << r);
                if (hit != drawn.gbuffer.covered(i)) {
                    ++mismatches;
                    REQUIRE(r >= inner - 0.01);
                    REQUIRE(r <= outer + 0.01);
                }
                if (!hit || !drawn.gbuffer.covered(i)) continue;
                const glm::dvec3 true_normal = glm::normalize(eye + d * (-b - std::sqrt(disc)));
                if (glm::dot(true_normal, -d) < 0.5) continue;
                const double angle = angle_between(normal_at(drawn.gbuffer, i), true_normal);
                REQUIRE(angle <= normal_bound);
                worst_angle = std::max(worst_angle, angle);
            }
        REQUIRE(mismatches < previous_mismatches);
        REQUIRE(worst_angle < previous_worst_angle);
        previous_mismatches = mismatches;
        previous_worst_angle = worst_angle;
    }
}

TEST_CASE("An orthographic view interpolates positions linearly in the window", "[raster][interpolation]") {
    Scene scene = pixel_space_scene(50, 40);
    scene.objects.push_back(object_with(CullFace::none));
    // A slanted triangle whose depth is an affine function of x and y: z = −1 − 0.05x − 0.02y.
    auto z = [](double x, double y) { return -1.0 - 0.05 * x - 0.02 * y; };
    const Mesh mesh = triangle_mesh({{-5, -5, float(z(-5, -5))}, {60, 0, float(z(60, 0))}, {0, 50, float(z(0, 50))}},
                                    {{0, 1, 2}});
    const Drawn drawn = draw(scene, {mesh});
    std::size_t checked = 0;
    for (int row = 0; row < 40; ++row)
        for (int col = 0; col < 50; ++col) {
            const std::size_t i = std::size_t(row * 50 + col);
            if (!drawn.gbuffer.covered(i)) continue;
            const double x = col + 0.5, y = 40 - (row + 0.5);
            REQUIRE(drawn.gbuffer.pos_x[i] == Approx(x).margin(2e-3));
            REQUIRE(drawn.gbuffer.pos_y[i] == Approx(y).margin(2e-3));
            REQUIRE(drawn.gbuffer.pos_z[i] == Approx(z(x, y)).margin(2e-4));
            ++checked;
        }
    REQUIRE(checked > 1000);
}
