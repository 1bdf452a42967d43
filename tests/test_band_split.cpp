// A frame cut into bands: the split by predicted cost, and each band's pixels equal to the
// whole frame's bit for bit (what lets ranks of an MPI job render parts of one image).
#include "support/test_runtime.h"
#include "temp_folder.h"
#include "undimmed_lights_scene.h"
#include "gbuffer/rasterizer.h"
#include "render/band_split.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "shading/cl_shader.h"
#include "shading/culling_outlook.h"
#include "shading/kernel_plan.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <numeric>
#include <random>
#include <thread>

using namespace phongcl;
using phongcl::test::undimmed_lights_scene;

namespace {

constexpr int kAlign = int(PHONGCL_TILE_SIZE);

void check_bands_cover(const std::vector<RowRange>& bands, int rows, int alignment) {
    int next = 0;
    for (const RowRange& band : bands) {
        CHECK(band.begin == next);
        CHECK(band.end >= band.begin);
        CHECK((band.begin % alignment == 0 || band.begin == rows));
        next = band.end;
    }
    CHECK(next == rows);
}

double band_cost(const std::vector<double>& costs, const RowRange& band) {
    return std::accumulate(costs.begin() + band.begin, costs.begin() + band.end, 0.0);
}

// Rows [band.begin, band.end) of a whole-frame plane equal, byte for byte, the band's plane.
template <class Plane>
bool same_rows(const Plane& whole, const Plane& band, const RowRange& rows, int width) {
    if (band.size() != std::size_t(rows.end - rows.begin) * std::size_t(width)) return false;
    return band.empty() ||
           std::memcmp(whole.data() + std::size_t(rows.begin) * std::size_t(width), band.data(),
                       band.size() * sizeof(band[0])) == 0;
}

Scene scene_at(const std::string& name, int width, int height) {
    Scene scene = load_scene(std::string(PHONGCL_SCENE_DIR) + "/" + name);
    scene.image.width = width;
    scene.image.height = height;
    return scene;
}

// Renders `scene` whole and in `parts` bands split by its predicted costs; every band's
// image (all three kinds of plane) and G-buffer must be the whole frame's rows exactly.
void check_bands_equal_whole(const Scene& scene, const RenderOptions& options, int parts) {
    const ShadeRequest request{true, options.method == ShadingMethod::phong, true};
    const Frame whole = render_scene(test_runtime(), scene, options, request);
    std::vector<RowRange> bands;
    const auto chooser_for = [&](int part) {
        return [&, part](const ViewGeometry& view) {
            bands = split_rows(predict_row_costs(view, scene.lights.size()), parts, kAlign);
            return bands[std::size_t(part)];
        };
    };
    int rows_seen = 0;
    for (int part = 0; part < parts; ++part) {
        const Frame band = render_scene(test_runtime(), scene, options, request, chooser_for(part));
        INFO("band " << part << " of " << parts << ": rows [" << band.rows.begin << ", " << band.rows.end << ")");
        REQUIRE(band.image.height == band.rows.end - band.rows.begin);
        rows_seen += band.image.height;
        const int w = scene.image.width;
        CHECK(same_rows(whole.image.rgba8, band.image.rgba8, band.rows, w));
        CHECK(same_rows(whole.image.red, band.image.red, band.rows, w));
        CHECK(same_rows(whole.image.blue, band.image.blue, band.rows, w));
        if (options.method == ShadingMethod::phong) {
            CHECK(same_rows(whole.image.unclamped_green, band.image.unclamped_green, band.rows, w));
            CHECK(same_rows(whole.gbuffer.pos_z, band.gbuffer.pos_z, band.rows, w));
            CHECK(same_rows(whole.gbuffer.normal_x, band.gbuffer.normal_x, band.rows, w));
            CHECK(same_rows(whole.gbuffer.material, band.gbuffer.material, band.rows, w));
        }
    }
    CHECK(rows_seen == scene.image.height);
    check_bands_cover(bands, scene.image.height, kAlign);
}

}  // namespace

TEST_CASE("split_rows balances hand-worked costs on aligned boundaries", "[band_split]") {
    SECTION("equal rows: equal halves") {
        const auto bands = split_rows(std::vector<double>(64, 1.0), 2, 16);
        REQUIRE(bands.size() == 2);
        CHECK(bands[0].begin == 0);
        CHECK(bands[0].end == 32);
        CHECK(bands[1].begin == 32);
        CHECK(bands[1].end == 64);
    }
    SECTION("a costly first block stands alone") {
        // Rows 0-15 cost 3 each (48), rows 16-63 cost 1 (48): half the total lies at row 16.
        std::vector<double> costs(64, 1.0);
        for (int y = 0; y < 16; ++y) costs[std::size_t(y)] = 3.0;
        const auto bands = split_rows(costs, 2, 16);
        CHECK(bands[0].end == 16);
        CHECK(bands[1].begin == 16);
        CHECK(bands[1].end == 64);
    }
    SECTION("the nearer boundary wins") {
        // 48 rows of cost 1, 3 parts: targets 16 and 32 fall on boundaries exactly.
        const auto thirds = split_rows(std::vector<double>(48, 1.0), 3, 16);
        CHECK(thirds[0].end == 16);
        CHECK(thirds[1].end == 32);
        // 40 rows, 2 parts: the target 20 is 4 rows past 16 and 12 before 32, so 16.
        const auto halves = split_rows(std::vector<double>(40, 1.0), 2, 16);
        CHECK(halves[0].end == 16);
        CHECK(halves[1].end == 40);
    }
    SECTION("more parts than blocks leaves some bands empty, every row covered once") {
        const auto bands = split_rows(std::vector<double>(20, 1.0), 3, 16);
        check_bands_cover(bands, 20, 16);
        int empty = 0;
        for (const RowRange& b : bands) empty += b.begin == b.end;
        CHECK(empty == 1);
    }
    SECTION("one part is the whole frame") {
        const auto bands = split_rows(std::vector<double>(37, 2.0), 1, 16);
        CHECK(bands[0].begin == 0);
        CHECK(bands[0].end == 37);
    }
}

TEST_CASE("split_rows on random costs: no band exceeds its share by more than one block", "[band_split]") {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> cost(0.0, 100.0);
    for (int trial = 0; trial < 50; ++trial) {
        const int rows = 16 + int(random() % 2000);
        const int parts = 1 + int(random() % 8);
        std::vector<double> costs(static_cast<std::size_t>(rows));
        for (double& c : costs) c = cost(random);
        const auto bands = split_rows(costs, parts, kAlign);
        INFO("trial " << trial << ": " << rows << " rows, " << parts << " parts");
        check_bands_cover(bands, rows, kAlign);
        const double total = std::accumulate(costs.begin(), costs.end(), 0.0);
        // Each boundary is within half a block (at most 16 rows of cost 100) of its target,
        // so a band is within one block of total / parts.
        for (const RowRange& b : bands) CHECK(band_cost(costs, b) <= total / parts + 2.0 * kAlign * 100.0);
    }
}

TEST_CASE("Row costs count covered pixels by their lights", "[band_split]") {
    GBuffer gbuffer(4, 2);
    gbuffer.material[1] = 0;  // row 0: one covered pixel, three background
    gbuffer.material[4] = gbuffer.material[5] = gbuffer.material[6] = gbuffer.material[7] = 0;  // row 1: four
    const std::vector<double> costs = row_costs_of_gbuffer(gbuffer, 10);
    REQUIRE(costs.size() == 2);
    CHECK(costs[0] == Approx(1 * (10 + kCoveredPixelCost) + 3 * kBackgroundPixelCost));
    CHECK(costs[1] == Approx(4 * (10 + kCoveredPixelCost)));
}

TEST_CASE("The coarse raster predicts the frame's total cost", "[band_split]") {
    // The bunny at 320x240: the prediction from 1/64 of the pixels against the exact count
    // of the whole G-buffer, in total and over each half of the frame.
    const Scene scene = scene_at("bunny.json", 320, 240);
    const Frame whole = render_scene(test_runtime(), scene, RenderOptions{}, ShadeRequest{false, false, true});
    const std::vector<double> exact = row_costs_of_gbuffer(whole.gbuffer, scene.lights.size());
    std::vector<double> predicted;
    render_scene(test_runtime(), scene, RenderOptions{}, ShadeRequest{false, false, true},
                 [&](const ViewGeometry& view) {
                     predicted = predict_row_costs(view, scene.lights.size());
                     return RowRange{0, 16};
                 });
    REQUIRE(predicted.size() == exact.size());
    const RowRange top{0, 120}, bottom{120, 240}, all{0, 240};
    CHECK(band_cost(predicted, all) == Approx(band_cost(exact, all)).epsilon(0.05));
    CHECK(band_cost(predicted, top) == Approx(band_cost(exact, top)).epsilon(0.1));
    CHECK(band_cost(predicted, bottom) == Approx(band_cost(exact, bottom)).epsilon(0.1));
}

TEST_CASE("A band of a frame is the whole frame's rows bit for bit", "[band_split]") {
    RenderOptions phong;
    SECTION("the default scene, 2 and 3 bands") {
        const Scene scene = scene_at("default.json", 200, 150);
        check_bands_equal_whole(scene, phong, 2);
        check_bands_equal_whole(scene, phong, 3);
    }
    SECTION("a mesh scene (the bunny), 3 bands, a width no multiple of 16") {
        check_bands_equal_whole(scene_at("bunny.json", 250, 190), phong, 3);
    }
    SECTION("the many-light scene, culled, 3 bands") {
        check_bands_equal_whole(scene_at("many_lights.json", 320, 200), phong, 3);
    }
    SECTION("Gouraud and flat") {
        RenderOptions gouraud, flat;
        gouraud.method = ShadingMethod::gouraud;
        flat.method = ShadingMethod::flat;
        check_bands_equal_whole(scene_at("teapot.json", 160, 120), gouraud, 2);
        check_bands_equal_whole(scene_at("default.json", 160, 120), flat, 3);
    }
}

TEST_CASE("A band of a saved G-buffer shades to the whole image's rows bit for bit", "[band_split]") {
    const Scene scene = scene_at("many_lights.json", 240, 150);
    const ShadeRequest request{true, true, true};
    const Frame frame = render_scene(test_runtime(), scene, RenderOptions{}, request);
    const ShadedImage whole = shade_saved_gbuffer(test_runtime(), frame.gbuffer, frame.camera, frame.material_names,
                                                  scene, RenderOptions{}, request, "saved.exr");
    const auto bands = split_rows(row_costs_of_gbuffer(frame.gbuffer, scene.lights.size()), 3, kAlign);
    check_bands_cover(bands, 150, kAlign);
    for (const RowRange& rows : bands) {
        const ShadedImage band = shade_saved_gbuffer(test_runtime(), frame.gbuffer, frame.camera, frame.material_names,
                                                     scene, RenderOptions{}, request, "saved.exr", rows);
        INFO("rows [" << rows.begin << ", " << rows.end << ")");
        CHECK(same_rows(whole.rgba8, band.rgba8, rows, 240));
        CHECK(same_rows(whole.green, band.green, rows, 240));
        CHECK(same_rows(whole.unclamped_red, band.unclamped_red, rows, 240));
    }
}

TEST_CASE("An empty band renders no rows", "[band_split]") {
    const Scene scene = scene_at("default.json", 64, 20);
    const Frame band = render_scene(test_runtime(), scene, RenderOptions{}, ShadeRequest{},
                                    [](const ViewGeometry&) { return RowRange{20, 20}; });
    CHECK(band.image.width == 64);
    CHECK(band.image.height == 0);
    CHECK(band.image.rgba8.empty());
}

namespace {

// The bands of one frame, each shaded on its own thread as MPI's ranks would in their
// processes: BandCounter's collective, from a barrier (every band deposits its counts, the
// last to arrive adds them up, and each takes its totals before the next round begins).
class ThreadBands {
public:
    explicit ThreadBands(int bands) : deposits_(std::size_t(bands)) {}

    BandCounter counter_for(int band) {
        return [this, band](const std::vector<std::uint64_t>& counts) { return count(band, counts); };
    }
    int rounds() const { return rounds_; }

private:
    BandTotals count(int band, const std::vector<std::uint64_t>& counts) {
        std::unique_lock<std::mutex> lock(mutex_);
        exits_.wait(lock, [&] { return leaving_ == 0; });  // the last round's bands have their totals
        deposits_[std::size_t(band)] = counts;
        const int round = rounds_;
        if (++arrived_ == int(deposits_.size())) {
            arrived_ = 0;
            leaving_ = int(deposits_.size());
            ++rounds_;
            arrivals_.notify_all();
        } else {
            arrivals_.wait(lock, [&] { return rounds_ != round; });
        }
        BandTotals totals{std::vector<std::uint64_t>(counts.size(), 0), std::vector<std::uint64_t>(counts.size(), 0)};
        for (std::size_t b = 0; b < deposits_.size(); ++b)
            for (std::size_t k = 0; k < counts.size(); ++k) {
                totals.frame[k] += deposits_[b].at(k);
                if (int(b) < band) totals.above[k] += deposits_[b][k];
            }
        if (--leaving_ == 0) exits_.notify_all();
        return totals;
    }

    std::mutex mutex_;
    std::condition_variable arrivals_, exits_;
    std::vector<std::vector<std::uint64_t>> deposits_;
    int arrived_ = 0, leaving_ = 0, rounds_ = 0;
};

}  // namespace

TEST_CASE("count_over_bands without a counter: the band is the frame", "[band_split]") {
    const BandTotals alone = count_over_bands({}, {3, 0, 7});
    CHECK(alone.frame == std::vector<std::uint64_t>{3, 0, 7});
    CHECK(alone.above == std::vector<std::uint64_t>{0, 0, 0});
}

TEST_CASE("The look ahead's counts over a frame's bands are the whole frame's", "[band_split]") {
    // The grid's points are the frame's, each band sampling those in its rows: the bands'
    // counts add up to the whole frame's exactly, however the rows are cut.
    const Scene scene = scene_at("many_lights.json", 320, 200);
    const Frame frame = render_scene(test_runtime(), scene, RenderOptions{}, ShadeRequest{false, false, true});
    const ClShaderOptions options;
    const KernelPlan plan = plan_shading_kernel(frame.inputs, ShadeRequest{}, options, 1u << 16);
    const LightArray lights{&plan.lights, plan.directional_count, plan.point_count, plan.spot_count};
    for (double budget : {1.0 / 510.0, 0.05}) {
        const CullingOutlook whole = look_ahead(frame.gbuffer, lights, plan.materials, CullingModel{}, budget);
        REQUIRE(whole.sampled_pixels > 16);
        for (const std::vector<int>& cuts : {std::vector<int>{0, 128, 200}, std::vector<int>{0, 16, 48, 200, 200}}) {
            std::size_t sampled = 0;
            std::uint64_t kept = 0;
            for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
                const CullingOutlook band = look_ahead(gbuffer_rows(frame.gbuffer, cuts[k], cuts[k + 1]), lights,
                                                       plan.materials, CullingModel{}, budget);
                sampled += band.sampled_pixels;
                kept += band.least_kept_lights;
            }
            INFO("budget " << budget << ", " << cuts.size() - 1 << " bands");
            CHECK(sampled == whole.sampled_pixels);
            CHECK(kept == whole.least_kept_lights);
        }
    }
}

namespace {

// Renders `scene` whole and as `parts` bands on as many threads, the bands counting culling's
// decisions together; every band's pixels must be the whole frame's bit for bit.
void check_counted_bands_equal_whole(const Scene& scene, const RenderOptions& options, int parts) {
    const ShadeRequest request{true, true, true};
    const Frame whole = render_scene(test_runtime(), scene, options, request);
    ThreadBands counted(parts);
    std::vector<Frame> bands(static_cast<std::size_t>(parts));
    std::vector<std::string> failures(static_cast<std::size_t>(parts));
    std::vector<std::thread> threads;
    for (int part = 0; part < parts; ++part)
        threads.emplace_back([&, part] {
            try {
                RenderOptions banded = options;
                banded.count_bands = counted.counter_for(part);
                bands[std::size_t(part)] = render_scene(test_runtime(), scene, banded, request, [&](const ViewGeometry& view) {
                    return split_rows(predict_row_costs(view, scene.lights.size()), parts,
                                      band_alignment(options.error_budget))[std::size_t(part)];
                });
            } catch (const std::exception& e) {
                failures[std::size_t(part)] = e.what();
            }
        });
    for (std::thread& t : threads) t.join();
    CHECK(counted.rounds() > 0);
    int rows_seen = 0;
    for (int part = 0; part < parts; ++part) {
        const Frame& band = bands[std::size_t(part)];
        INFO("band " << part << " of " << parts << ": rows [" << band.rows.begin << ", " << band.rows.end << ")");
        REQUIRE(failures[std::size_t(part)].empty());
        rows_seen += band.image.height;
        CHECK(same_rows(whole.image.rgba8, band.image.rgba8, band.rows, scene.image.width));
        CHECK(same_rows(whole.image.red, band.image.red, band.rows, scene.image.width));
        CHECK(same_rows(whole.image.unclamped_blue, band.image.unclamped_blue, band.rows, scene.image.width));
    }
    CHECK(rows_seen == scene.image.height);
}

}  // namespace

TEST_CASE("With an error budget, bands that count culling's decisions together are the whole frame bit for bit",
          "[band_split]") {
    CHECK(band_alignment(0.05) == int(PHONGCL_TILE_SIZE * kCoarseFactor));
    CHECK(band_alignment(0.0) == int(PHONGCL_TILE_SIZE));
    RenderOptions options;
    // 320x200 cuts into bands of 128 and 72 rows, and at 3 parts an empty one.
    for (double budget : {1.0 / 510.0, 0.05}) {
        options.error_budget = budget;
        INFO("budget " << budget);
        check_counted_bands_equal_whole(scene_at("many_lights.json", 320, 200), options, 2);
        check_counted_bands_equal_whole(scene_at("many_lights.json", 320, 200), options, 3);
    }
    // Frames where a band deciding alone is culled or dense other than the whole frame (its
    // pixels then only within E of the frame's).
    options.error_budget = 0.1;
    check_counted_bands_equal_whole(scene_at("many_lights.json", 256, 400), options, 2);
    options.error_budget = 0.05;
    check_counted_bands_equal_whole(scene_at("many_lights.json", 480, 300), options, 3);
    // The scene tests/test_mpi.cpp runs as a job: the look ahead sends it to the dense kernel.
    const phongcl::testing::TempFolder folder;
    const Scene bright = load_scene(folder.write("undimmed.json", undimmed_lights_scene()).string());
    const Frame frame = render_scene(test_runtime(), bright, RenderOptions{}, ShadeRequest{false, false, true});
    ClShaderOptions culled;
    culled.error_budget = 1.0 / 510.0;
    ClShader shader(test_runtime(), culled);
    ShadedImage image;
    shader.shade(frame.gbuffer, frame.inputs, ShadeRequest{false, false, true}, image);
    INFO("least kept share " << shader.last_culling().least_kept_fraction);
    CHECK(shader.last_culling().looked_ahead_only);
    options.error_budget = culled.error_budget;
    check_counted_bands_equal_whole(bright, options, 2);
    check_counted_bands_equal_whole(bright, options, 3);
}
