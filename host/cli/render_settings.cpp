// What render and shade take from the command line; see render_settings.h.
#include "cli/render_settings.h"

#include "errors.h"
#include "input_file.h"

#include <optional>
#include <stdexcept>

namespace phongcl {

void refuse_overwriting(const std::string& output, const char* option, const std::string& other,
                        const std::string& other_name) {
    if (!output.empty() && !other.empty() && same_file(output, other))
        throw UsageError(std::string(option) + " " + output + " is " + other_name +
                         ": refusing to overwrite it (name another file)");
}

void require_render_memory(const CliOptions& options, int width, int height, double bytes_per_pixel,
                           const std::string& part) {
    const std::string what = "a " + std::to_string(width) + "x" + std::to_string(height) + " render" +
                             (part.empty() ? "" : "'s part " + part);
    const std::string shortfall = memory_shortfall(what, double(width) * double(height) * bytes_per_pixel);
    if (shortfall.empty()) return;
    // The scene's image is not at fault when the command line chose the size.
    if (options.width || options.height) {
        std::string given;
        if (options.width) given += "--width " + std::to_string(*options.width);
        if (options.height) given += std::string(given.empty() ? "" : " ") + "--height " + std::to_string(*options.height);
        throw UsageError(given + ": " + shortfall);
    }
    throw InputError(options.input, "image", shortfall);
}

RenderOptions render_options(const CliOptions& options) {
    const std::optional<ShadingMethod> method = shading_method_from_name(options.method);
    if (!method)
        throw UsageError("--method " + options.method + ": not one of phong, gouraud, flat, reference");
    RenderOptions render;
    render.method = *method;
    try {
        render.kernel = kernel_variant_from_name(options.kernel);
    } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--kernel: ") + e.what());
    }
    render.error_budget = options.error_budget;
    if (options.error_budget > 0.0 && render.method != ShadingMethod::phong)
        throw UsageError("--error-budget applies to --method phong only (the kernels' per-pixel lighting)");
    // Gouraud and flat interpolate colours clamped per point: there is no sum before the clamp.
    if (options.hdr && render.method != ShadingMethod::phong && render.method != ShadingMethod::reference)
        throw UsageError("--hdr needs per-pixel lighting (--method phong or reference): " + options.method +
                         " interpolates colours already clamped");
    if (render.method == ShadingMethod::reference && options.kernel != "exact")
        throw UsageError("--kernel " + options.kernel + ": --method reference runs no kernel");
    return render;
}

}  // namespace phongcl
