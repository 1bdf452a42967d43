// Test support: drawing small scenes with the rasterizer, with its fragment counts.
#pragma once

#include "gbuffer/rasterizer.h"
#include "geometry/view_geometry.h"
#include "scene_fixtures.h"

#include <vector>

namespace phongcl::testing {

struct Drawn {
    GBuffer gbuffer;
    FragmentCounts counts;
};

inline Drawn draw(const Scene& scene, const std::vector<Mesh>& meshes, int threads = 0) {
    const ViewGeometry view = transform_to_view(scene, meshes, material_per_object(meshes.size()));
    Drawn drawn;
    RasterOptions options;
    options.threads = threads;
    options.fragment_counts = &drawn.counts;
    Rasterizer rasterizer;
    rasterizer.draw_gbuffer(view, drawn.gbuffer, options);
    return drawn;
}

inline std::size_t covered_count(const GBuffer& g) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < g.pixel_count(); ++i) n += g.covered(i) ? 1 : 0;
    return n;
}

}  // namespace phongcl::testing
