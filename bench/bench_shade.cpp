// Benchmarks, shading: kernel throughput on a fully covered frame, against the machine's floors.
//
// Every case runs in one process, round-robin (each repetition runs every case once). Other
// work on the machine comes and goes faster than that, so each ratio is measured in pairs:
// a case runs right after its baseline, every repetition, and the reported ratio is the
// median of those paired ratios. Times are the kernels' own, from OpenCL profiling events;
// the first two repetitions (which include building the programs) are discarded. The frame,
// the lights, the FMA ceiling and the statistics come from the benchmark support library
// (bench/synthetic.h, bench/ceilings.h, bench/statistics.h), as phongcl_bench's do.
//
// Usage: phongcl_bench_shade [--runs N] [--size WxH] [--quick] [--cases TEXT|TEXT...]
// --cases runs only the cases whose names contain one of the texts (and the floor kernels),
// so a few ratios can be measured with many more runs in the same time.
#include "bench/ceilings.h"
#include "bench/statistics.h"
#include "bench/synthetic.h"
#include "cl/runtime.h"
#include "shading/cl_shader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

using namespace phongcl;
using bench::LightKind;
using bench::summarize;

namespace {

struct Settings {
    int width = 1920;
    int height = 1080;
    int runs = 7;
    bool quick = false;
    std::vector<std::string> cases;  // empty: every case
};

std::vector<std::string> split_bars(const std::string& text) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (std::size_t bar; (bar = text.find('|', start)) != std::string::npos; start = bar + 1)
        parts.push_back(text.substr(start, bar - start));
    parts.push_back(text.substr(start));
    return parts;
}

Settings parse(int argc, char** argv) {
    Settings s;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--quick") {
            s.quick = true;
            s.width = 480;
            s.height = 272;
            s.runs = 3;
        } else if (arg == "--cases" && i + 1 < argc) {
            s.cases = split_bars(argv[++i]);
        } else if (arg == "--runs" && i + 1 < argc) {
            s.runs = std::max(1, std::atoi(argv[++i]));
        } else if (arg == "--size" && i + 1 < argc) {
            if (std::sscanf(argv[++i], "%dx%d", &s.width, &s.height) != 2 || s.width <= 0 || s.height <= 0 ||
                s.width * s.height % 16 != 0) {
                std::fprintf(stderr, "phongcl_bench_shade: --size wants WxH with W*H a multiple of 16\n");
                std::exit(2);
            }
        } else {
            std::fprintf(stderr, "usage: phongcl_bench_shade [--runs N] [--size WxH] [--quick] [--cases TEXT|TEXT...]\n");
            std::exit(2);
        }
    }
    return s;
}

constexpr std::uint64_t kSeed = 1;  // the synthetic frame and lights: same seed, same bytes

// grazing: directional lights at N.L = 0.05 from a flat surface facing the eye, so every
// highlight base is s = 0.05 and every s^32 a denormal float (4e-42), the worst case for
// keeping denormals.
enum class Kind { point, directional, spot, grazing };

// L lights of one kind from the support library (synthetic.h), on its one-material frame with
// the material's shininess set to the case's q. The grazing kind is this study's own: the
// library has no light that makes every highlight base a denormal.
ShadingInputs scene(int light_count, Kind kind, float shininess = 32.0f) {
    const LightKind library_kind = kind == Kind::spot          ? LightKind::spot
                                   : kind == Kind::directional ? LightKind::directional
                                                               : LightKind::point;
    ShadingInputs inputs = bench::make_synthetic_inputs(library_kind, light_count, 1, kSeed);
    inputs.materials[0].shininess = shininess;
    if (kind == Kind::grazing) {
        for (int k = 0; k < light_count; ++k) {
            Light& light = inputs.lights[std::size_t(k)];
            const float a = float(k) * 2.399963f;  // the golden angle spreads them around the normal
            const float z = 0.05f, r = std::sqrt(1.0f - z * z);
            light.position = glm::vec4(r * std::cos(a), r * std::sin(a), z, 0.0f);
        }
    }
    return inputs;
}

// The library's point lights `factor` times brighter (diffuse and specular): 16 makes about
// 90% of the synthetic frame saturate, 64 nearly all of it and early in the light loop
// (bench/NOTES.md, "The clamp shortcut").
ShadingInputs brightened(ShadingInputs inputs, float factor) {
    for (Light& light : inputs.lights) {
        light.diffuse *= factor;
        light.specular *= factor;
    }
    return inputs;
}

// How far the clamp shortcut reaches on a scene: the share of pixels whose unclamped sum is
// >= 1 in every channel, of work-items that stop early, and of the pixel-lights summed. The
// shortcut forced on beside the unclamped output (which the host never plans together) writes
// each stopped work-item's sum where it stopped; the first count of lights whose dense sum
// equals it everywhere in the work-item is where it stopped.
struct ClampShortcutReach {
    double saturated_pixels = 0.0, stopped_items = 0.0, summed_pixel_lights = 1.0;
};

ClampShortcutReach clamp_shortcut_reach(ClRuntime& runtime, const GBuffer& gbuffer, const ShadingInputs& inputs) {
    const ShadeRequest unclamped{false, true, false};
    ClShaderOptions forced;
    forced.extra_build_options = "-DPHONGCL_CLAMP_SHORTCUT";
    ClShader dense_shader(runtime, ClShaderOptions{}), stopping_shader(runtime, forced);
    ShadedImage dense, stopped;
    dense_shader.shade(gbuffer, inputs, unclamped, dense);
    stopping_shader.shade(gbuffer, inputs, unclamped, stopped);
    const std::size_t n = gbuffer.pixel_count(), items = (n + 15) / 16;
    auto same = [](const ShadedImage& a, const ShadedImage& b, std::size_t i) {
        return a.unclamped_red[i] == b.unclamped_red[i] && a.unclamped_green[i] == b.unclamped_green[i] &&
               a.unclamped_blue[i] == b.unclamped_blue[i];
    };
    ClampShortcutReach reach;
    std::size_t saturated = 0, stopped_items = 0;
    constexpr std::size_t kUnknown = SIZE_MAX;  // stopped, at a count not found yet
    std::vector<std::size_t> stop_of(items, inputs.lights.size());
    for (std::size_t item = 0; item < items; ++item) {
        bool differs = false;
        for (std::size_t i = item * 16; i < std::min(n, item * 16 + 16); ++i) {
            saturated += dense.unclamped_red[i] >= 1.0f && dense.unclamped_green[i] >= 1.0f && dense.unclamped_blue[i] >= 1.0f;
            differs |= !same(dense, stopped, i);
        }
        stopped_items += differs;
        if (differs) stop_of[item] = kUnknown;
    }
    // The lights of one kind are summed in pairs, so a stop comes after an even count: shade the
    // first k lights for each such k from the first check on.
    for (std::size_t k = PHONGCL_CLAMP_CHECK_LIGHTS; k < inputs.lights.size(); k += 2) {
        ShadingInputs first = inputs;
        first.lights.resize(k);
        ShadedImage partial;
        dense_shader.shade(gbuffer, first, unclamped, partial);
        for (std::size_t item = 0; item < items; ++item) {
            if (stop_of[item] != kUnknown) continue;
            bool all_same = true;
            for (std::size_t i = item * 16; i < std::min(n, item * 16 + 16); ++i) all_same &= same(partial, stopped, i);
            if (all_same) stop_of[item] = k;
        }
    }
    double summed = 0.0;
    for (std::size_t item = 0; item < items; ++item)
        summed += double(stop_of[item] == kUnknown ? inputs.lights.size() : stop_of[item]);
    reach.saturated_pixels = double(saturated) / double(n);
    reach.stopped_items = double(stopped_items) / double(items);
    reach.summed_pixel_lights = summed / (double(items) * double(inputs.lights.size()));
    return reach;
}

struct Case {
    std::string name;
    int lights = 0;                      // 0 for the floor kernels
    std::function<double()> run;         // one run, returning the kernel's seconds
    std::vector<double> seconds;
    std::shared_ptr<ClShader> shader;    // null for the floor kernels
    int baseline = -1;                   // the case each ratio is paired with, if any
    std::vector<double> ratios;          // this run's time over the baseline's just before
};

// The FMA ceiling of bench/ceilings.h, shortened: a check of what the cores gave this minute.
double fma_gflops_now(ClRuntime& runtime) {
    bench::CeilingOptions check;
    check.repetitions = 3;
    check.fma_iterations = 2048;
    return bench::measure_fma_peak(runtime, check).rate;
}

template <class T>
cl::Buffer wrap(ClRuntime& runtime, const AlignedVector<T>& plane, cl_mem_flags access) {
    return cl::Buffer(runtime.context(), access | CL_MEM_USE_HOST_PTR, plane.size() * sizeof(T),
                      const_cast<T*>(plane.data()));
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const Settings settings = parse(argc, argv);
        ClRuntime runtime;
        const GBuffer gbuffer = bench::make_synthetic_gbuffer(settings.width, settings.height, 1, kSeed);
        const double pixels = double(gbuffer.pixel_count());
        ShadedImage image;
        image.allocate(gbuffer.width, gbuffer.height, ShadeRequest{});

        std::vector<Case> cases;
        // Each shader case owns its ClShader and its inputs.
        GBuffer flat(settings.width, settings.height);  // facing the eye, five units away
        for (std::size_t i = 0; i < flat.pixel_count(); ++i) {
            flat.pos_z[i] = -5.0f;
            flat.normal_z[i] = 1.0f;
            flat.material[i] = 0;
        }
        auto add_shader_case = [&](const std::string& name, int lights, ShadingInputs inputs,
                                   ClShaderOptions options, const GBuffer* target = nullptr) {
            options.culling = LightCulling::off;  // the kernels themselves, every light at every pixel
            auto shader = std::make_shared<ClShader>(runtime, options);
            auto shared_inputs = std::make_shared<ShadingInputs>(std::move(inputs));
            Case c;
            c.name = name;
            c.lights = lights;
            const GBuffer& shaded = target ? *target : gbuffer;
            c.run = [shader, shared_inputs, &shaded, &image]() {
                shader->shade(shaded, *shared_inputs, ShadeRequest{}, image);
                return shader->last_kernel_seconds();
            };
            c.shader = shader;
            cases.push_back(std::move(c));
        };
        auto with_extra = [](const std::string& extra) {
            ClShaderOptions o;
            o.extra_build_options = extra;
            return o;
        };

        // The floor: the copy kernel over the same bytes. The FMA ceiling is measured before and
        // after the cases (fma_gflops_now).
        cl::Program& ceilings = runtime.program("bench_ceilings.cl", "-cl-std=CL1.2");
        std::vector<cl::Buffer> planes = {
            wrap(runtime, gbuffer.pos_x, CL_MEM_READ_ONLY),    wrap(runtime, gbuffer.pos_y, CL_MEM_READ_ONLY),
            wrap(runtime, gbuffer.pos_z, CL_MEM_READ_ONLY),    wrap(runtime, gbuffer.normal_x, CL_MEM_READ_ONLY),
            wrap(runtime, gbuffer.normal_y, CL_MEM_READ_ONLY), wrap(runtime, gbuffer.normal_z, CL_MEM_READ_ONLY),
            wrap(runtime, gbuffer.material, CL_MEM_READ_ONLY), wrap(runtime, image.red, CL_MEM_WRITE_ONLY),
            wrap(runtime, image.green, CL_MEM_WRITE_ONLY),     wrap(runtime, image.blue, CL_MEM_WRITE_ONLY),
            wrap(runtime, image.rgba8, CL_MEM_WRITE_ONLY)};
        // One launch of a ceiling kernel, timed by its profiling event.
        auto timed_launch = [&runtime](cl::Kernel& kernel, cl::NDRange global, cl::NDRange local) {
            cl::Event e;
            runtime.queue().enqueueNDRangeKernel(kernel, cl::NullRange, global, local, nullptr, &e);
            e.wait();
            return bench::kernel_seconds(e);
        };
        const cl::NDRange copy_items(gbuffer.pixel_count() / 16);
        cl::Kernel copy(ceilings, "copy_gbuffer");
        for (cl_uint k = 0; k < planes.size(); ++k) copy.setArg(k, planes[k]);
        const int copy_index = int(cases.size());
        Case copy_case;
        copy_case.name = "copy kernel";
        copy_case.run = [&]() { return timed_launch(copy, copy_items, cl::NullRange); };
        cases.push_back(std::move(copy_case));
        cl::Kernel streaming(ceilings, "copy_gbuffer_streaming");
        for (cl_uint k = 0; k < planes.size(); ++k) streaming.setArg(k, planes[k]);
        const int streaming_index = int(cases.size());
        Case streaming_case;
        streaming_case.name = "copy kernel, non-temporal stores";
        streaming_case.run = [&]() { return timed_launch(streaming, copy_items, cl::NullRange); };
        streaming_case.baseline = copy_index;
        cases.push_back(std::move(streaming_case));
        // A scene that needs only normals (one directional light, infinite viewer, one
        // material) reads the normal planes and a coverage byte: its own floor, the copy
        // kernel over those 13 bytes in and the same 16 out.
        GBuffer normals_only(settings.width, settings.height, GBufferPlanes{false, false});
        normals_only.normal_x = gbuffer.normal_x;
        normals_only.normal_y = gbuffer.normal_y;
        normals_only.normal_z = gbuffer.normal_z;
        normals_only.coverage.assign(normals_only.pixel_count(), std::uint8_t(1));
        cl::Kernel copy_normals(ceilings, "copy_normals_coverage");
        // Kept for the run: a kernel argument does not keep its buffer alive.
        const std::vector<cl::Buffer> reduced_planes = {
            wrap(runtime, normals_only.normal_x, CL_MEM_READ_ONLY), wrap(runtime, normals_only.normal_y, CL_MEM_READ_ONLY),
            wrap(runtime, normals_only.normal_z, CL_MEM_READ_ONLY), wrap(runtime, normals_only.coverage, CL_MEM_READ_ONLY),
            planes[7], planes[8], planes[9], planes[10]};
        for (cl_uint k = 0; k < reduced_planes.size(); ++k) copy_normals.setArg(k, reduced_planes[k]);
        const int copy_normals_index = int(cases.size());
        Case copy_normals_case;
        copy_normals_case.name = "copy kernel, normals + coverage";
        copy_normals_case.run = [&]() { return timed_launch(copy_normals, copy_items, cl::NullRange); };
        copy_normals_case.baseline = copy_index;
        cases.push_back(std::move(copy_normals_case));
        const int first_shader_case = int(cases.size());

        const std::vector<int> light_counts = settings.quick ? std::vector<int>{1, 16} : std::vector<int>{1, 64, 256};
        for (int l : light_counts) add_shader_case("exact, point", l, scene(l, Kind::point), ClShaderOptions{});
        add_shader_case("exact, point (vs the streaming copy)", 1, scene(1, Kind::point), ClShaderOptions{});
        // One directional light from every plane (against the whole copy) and from the planes
        // it needs (against their copy): what leaving planes out buys at one light.
        add_shader_case("exact, directional, every plane", 1, scene(1, Kind::directional), ClShaderOptions{});
        add_shader_case("exact, directional, normals + coverage", 1, scene(1, Kind::directional), ClShaderOptions{},
                        &normals_only);
        add_shader_case("  ... normals + coverage vs every plane", 1, scene(1, Kind::directional), ClShaderOptions{},
                        &normals_only);
        const int study = settings.quick ? 16 : 64;  // the light count of the optimization study
        add_shader_case("exact, directional", study, scene(study, Kind::directional), ClShaderOptions{});
        add_shader_case("exact, spot", study, scene(study, Kind::spot), ClShaderOptions{});
        {
            ShadingInputs blinn = scene(study, Kind::point);
            blinn.light_model.specular_model = SpecularModel::blinn;
            add_shader_case("exact, point, Blinn", study, blinn, ClShaderOptions{});
            ShadingInputs local = scene(study, Kind::point);
            local.light_model.local_viewer = true;
            add_shader_case("exact, point, local viewer", study, local, ClShaderOptions{});
        }
        add_shader_case("exact, point, q = 128 (powers on t)", study, scene(study, Kind::point, 128.0f),
                        ClShaderOptions{});
        add_shader_case("  ... q = 32 forced onto t", study, scene(study, Kind::point),
                        with_extra("-DPHONGCL_SPECULAR_T"));
        // Library pow, one light per iteration and unrolling left to LLVM were measured here
        // too (bench/NOTES.md, "Each optimization"); their switches have left the kernel.
        {
            ClShaderOptions keep_denormals;
            keep_denormals.flush_denormals = false;
            add_shader_case("  ... denormals kept", study, scene(study, Kind::point), keep_denormals);
            add_shader_case("exact, directional, s^32 denormal", study, scene(study, Kind::grazing), ClShaderOptions{},
                            &flat);
            add_shader_case("  ... s^32 denormal, denormals kept", study, scene(study, Kind::grazing), keep_denormals,
                            &flat);
            ClShaderOptions unspecialized;
            unspecialized.specialize = false;
            add_shader_case("  ... unspecialized", study, scene(study, Kind::point), unspecialized);
            for (std::size_t group : {std::size_t(16), std::size_t(256)}) {
                ClShaderOptions grouped;
                grouped.work_group_size = group;
                add_shader_case("  ... work-group " + std::to_string(group), study, scene(study, Kind::point), grouped);
            }
        }
        const int baseline_lights = 4;
        add_shader_case("exact, point", baseline_lights, scene(baseline_lights, Kind::point), ClShaderOptions{});
        add_shader_case("per-pixel baseline, point", baseline_lights, scene(baseline_lights, Kind::point),
                        options_for_variant(KernelVariant::per_pixel));
        // Half-precision G-buffer: the shading kernel alone, each paired with the exact kernel at
        // its L, and the packing kernel that stands for a rasterizer writing half, paired with
        // the copy kernel.
        const std::vector<int> half_light_counts = {light_counts.front(), baseline_lights, study};
        for (int l : half_light_counts)
            add_shader_case("half G-buffer, point", l, scene(l, Kind::point),
                            options_for_variant(KernelVariant::half_gbuffer));
        {
            auto packing = std::make_shared<ClShader>(runtime, options_for_variant(KernelVariant::half_gbuffer));
            auto packing_inputs = std::make_shared<ShadingInputs>(scene(1, Kind::point));
            Case c;
            c.name = "half G-buffer packing kernel";
            c.run = [packing, packing_inputs, &gbuffer, &image]() {
                packing->shade(gbuffer, *packing_inputs, ShadeRequest{}, image);
                return packing->last_packing_seconds();
            };
            c.shader = packing;
            cases.push_back(std::move(c));
        }

        // The clamp shortcut (bench/NOTES.md, "The clamp shortcut"): on the library's lights it
        // never fires and costs its checks; with the lights 16 or 64 times brighter, work-items
        // that saturate skip the rest of their lights. Each is paired with its scene with the
        // shortcut off, so every ratio is the time with it over the time without.
        const std::vector<int> clamp_light_counts = settings.quick ? std::vector<int>{32} : std::vector<int>{64, 256};
        const std::vector<unsigned> check_intervals = {8u, 32u};  // besides PHONGCL_CLAMP_CHECK_LIGHTS
        const std::vector<float> brightness = {1.0f, 16.0f, 64.0f};
        auto clamp_kind = [](float factor) {
            return factor == 1.0f ? std::string("point") : "point x" + std::to_string(int(factor));
        };
        ClShaderOptions shortcut_off;
        shortcut_off.clamp_shortcut = false;
        for (int l : clamp_light_counts)
            for (float factor : brightness) {
                const std::string kind = clamp_kind(factor);
                const std::string when = factor == 1.0f ? " (never fires)" : "";
                const ShadingInputs inputs = brightened(scene(l, Kind::point), factor);
                add_shader_case(kind + ", clamp shortcut off", l, inputs, shortcut_off);
                // The same program paired with itself: how far the pairing alone moves a ratio.
                add_shader_case(kind + ", clamp shortcut off, again", l, inputs, shortcut_off);
                add_shader_case(kind + ", clamp shortcut" + when, l, inputs, ClShaderOptions{});
                for (unsigned k : check_intervals)
                    add_shader_case(kind + ", clamp shortcut, checks " + std::to_string(k) + " apart" + when, l, inputs,
                                    with_extra("-DPHONGCL_CLAMP_CHECK_LIGHTS=" + std::to_string(k)));
            }

        auto index_of = [&](const std::string& name, int lights) {
            for (std::size_t k = 0; k < cases.size(); ++k)
                if (cases[k].name == name && cases[k].lights == lights) return int(k);
            throw std::runtime_error("no case " + name);
        };
        const int exact_study = index_of("exact, point", study);
        const int exact_baseline = index_of("exact, point", baseline_lights);
        for (std::size_t k = std::size_t(first_shader_case); k < cases.size(); ++k) {
            Case& c = cases[k];
            if (c.lights == study && int(k) != exact_study) c.baseline = exact_study;
            else if (c.name == "per-pixel baseline, point") c.baseline = exact_baseline;
            else if (c.name == "exact, point (vs the streaming copy)") c.baseline = streaming_index;
            else if (c.name == "exact, directional, normals + coverage") c.baseline = copy_normals_index;
            else if (c.name == "  ... normals + coverage vs every plane")
                c.baseline = index_of("exact, directional, every plane", 1);
            else c.baseline = copy_index;
        }
        cases[index_of("  ... s^32 denormal, denormals kept", study)].baseline =
            index_of("exact, directional, s^32 denormal", study);
        for (int l : half_light_counts)
            cases[index_of("half G-buffer, point", l)].baseline = index_of("exact, point", l);
        for (int l : clamp_light_counts)
            for (float factor : brightness) {
                const std::string kind = clamp_kind(factor);
                const int off = index_of(kind + ", clamp shortcut off", l);
                cases[std::size_t(off)].baseline = copy_index;
                for (std::size_t k = std::size_t(off) + 1;
                     k < cases.size() && cases[k].lights == l && cases[k].name.rfind(kind + ", clamp", 0) == 0; ++k)
                    cases[k].baseline = off;
            }

        const DeviceDescription& device = runtime.description();
        std::printf("device: %s (%s), %u compute units\n", device.device_name.c_str(), device.version.c_str(),
                    device.compute_units);
        std::printf("frame %dx%d, %d timed runs per case after 2 warm-up runs, round-robin\n", settings.width,
                    settings.height, settings.runs);
        const double fma_before = fma_gflops_now(runtime);
        for (int r = 0; r < settings.runs + 2; ++r) {
            for (Case& c : cases) {
                const auto named = [&c](const std::string& text) { return c.name.find(text) != std::string::npos; };
                if (c.lights > 0 && !settings.cases.empty() &&
                    std::none_of(settings.cases.begin(), settings.cases.end(), named))
                    continue;
                const double before = c.baseline >= 0 ? cases[std::size_t(c.baseline)].run() : 0.0;
                const double seconds = c.run();
                if (r < 2) continue;
                c.seconds.push_back(seconds);
                if (c.baseline >= 0) c.ratios.push_back(seconds / before);
            }
            std::fprintf(stderr, "\rrun %d of %d", r + 1, settings.runs + 2);
        }
        std::fprintf(stderr, "\n");

        const double fma_after = fma_gflops_now(runtime);

        const bench::Summary copy_time = summarize(cases[std::size_t(copy_index)].seconds);
        const double image_bytes = pixels * (7 * 4 + 3 * 4 + 4);  // read 7 planes, write 3 floats + rgba8
        std::printf("\nfloor (median, and best run): copy kernel %.3f ms = %.1f GB/s (%.3f ms = %.1f GB/s) over %.0f "
                    "bytes per pixel\n",
                    copy_time.median * 1e3, image_bytes / copy_time.median * 1e-9, copy_time.min * 1e3,
                    image_bytes / copy_time.min * 1e-9, image_bytes / pixels);
        // The ceiling is measured, not assumed: when it moved between the two checks, other work
        // shared the cores during the run, and only the paired ratios below still hold.
        std::printf("FMA ceiling before the cases %.0f GFLOP/s, after %.0f GFLOP/s\n\n", fma_before, fma_after);
        std::printf("%-40s %6s %10s %10s %10s %14s  %s\n", "case", "L", "median ms", "min ms", "max ms",
                    "pixel-lights/s", "paired time ratio (median, min-max)");
        for (std::size_t k = std::size_t(streaming_index); k < cases.size(); ++k) {
            const Case& c = cases[k];
            if (c.seconds.empty()) continue;
            const bench::Summary time = summarize(c.seconds);
            const bench::Summary ratio = summarize(c.ratios);
            const double m = time.median;
            char rate[32] = "-";
            if (c.lights > 0) std::snprintf(rate, sizeof rate, "%.3g", pixels * c.lights / m);
            std::printf("%-40s %6d %10.3f %10.3f %10.3f %14s  %6.2f (%.2f-%.2f) vs %s, L = %d\n", c.name.c_str(),
                        c.lights, m * 1e3, time.min * 1e3, time.max * 1e3, rate, ratio.median, ratio.min, ratio.max,
                        cases[std::size_t(c.baseline)].name.c_str(), cases[std::size_t(c.baseline)].lights);
        }
        std::printf("\nbuild options of \"exact, point\": %s\n",
                    cases[std::size_t(exact_study)].shader->last_build_options().c_str());
        for (int l : clamp_light_counts)
            for (float factor : brightness) {
                const auto ran = [&](const Case& c) {
                    return c.lights == l && c.name.rfind(clamp_kind(factor) + ", clamp", 0) == 0 && !c.seconds.empty();
                };
                if (std::none_of(cases.begin(), cases.end(), ran)) continue;
                const ClampShortcutReach reach = clamp_shortcut_reach(runtime, gbuffer, brightened(scene(l, Kind::point), factor));
                std::printf("%s, L = %d: %.1f%% of the pixels saturate, %.1f%% of the work-items stop early, "
                            "summing %.1f%% of the frame's pixel-lights\n",
                            clamp_kind(factor).c_str(), l, 100.0 * reach.saturated_pixels, 100.0 * reach.stopped_items,
                            100.0 * reach.summed_pixel_lights);
            }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "phongcl_bench_shade: %s\n", e.what());
        return 1;
    }
}
