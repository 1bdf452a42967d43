// Stage 4, shading: whether light culling can pay on a frame, judged from a few pixels before
// any bound is computed.
//
// Binning starts with a pass over the whole G-buffer (bound_work_items) and a pass of bounds
// over the coarse tiles; where every light matters everywhere, all of it is spent only to
// shade densely after all. A lit pixel p tells, from the lights alone, how much its tile can
// drop: each light's bound over the tile is at least what the light adds at p, and the
// dropped bounds sum to at most the budget E in every channel, so the tile drops at most the
// k lights whose contributions at p, smallest first, still sum to E. A sample of pixels spread
// over the frame thus gives, for each of their tiles, the least share of the lights it must
// keep; where that share is large, culling cannot pay and no bound is needed. Since the
// lower bounds (light_lower_bound) a tile is charged only the width of a light's range, so it
// may drop more than that count says: the look ahead then errs toward the dense kernel,
// which costs time, never accuracy (the benchmark's floor from 1,024 to 16,384 lights and its
// bunny to 4,096 are still culled; the bunny at 16,384 keeps over half and goes dense).
#pragma once

#include "gbuffer/gbuffer.h"
#include "shading/band_counts.h"
#include "shading/light_bounds.h"
#include "shading/light_culling.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace phongcl {

struct CullingOutlook {
    std::size_t sampled_pixels = 0;  // lit pixels of the sample
    // Summed over the sampled pixels: the least count of the lights their tiles keep at the
    // budget. A count, so a split frame's bands add theirs exactly (outlook_of_frame).
    std::uint64_t least_kept_lights = 0;
    // least_kept_lights / (sampled_pixels · lights): the mean least share of the lights the
    // sampled pixels' tiles keep. The culled frame keeps at least this share there.
    double least_kept_fraction = 0.0;
};

// At most about `evaluations` (pixel, light) contributions, on a grid of pixels spread over
// the frame (at least 16 and at most 256 of them). `materials` is the kernel's table (indexed
// by the G-buffer's material plane). A band of a frame (GBuffer::first_row, frame_height)
// samples the points of the whole frame's grid that fall in its rows.
CullingOutlook look_ahead(const GBuffer& gbuffer, const LightArray& lights, const std::vector<PhongclMaterial>& materials,
                          const CullingModel& model, double error_budget, std::size_t evaluations = 1u << 15);

// The whole frame's outlook from one band's, its counts added over the bands by `counter`
// (none: the band is the frame). Every band calls it, an empty one with an empty outlook.
CullingOutlook outlook_of_frame(const CullingOutlook& band, std::size_t light_count, const BandCounter& counter);

// Channel c of what `light` adds at least to the unclamped sum at one lit pixel (position p,
// normal n of any nonzero length, material m): its diffuse and, where the kernel sums it per
// pixel, its ambient (the highlight is ≥ 0 and left out, so this stays below the light's true
// term).
glm::dvec3 least_light_term(const PhongclLight& light, LightLoop kind, const glm::dvec3& p, const glm::dvec3& n,
                            const PhongclMaterial& m, const CullingModel& model);

// How many of `terms` (each ≥ 0) can be dropped with their sum at most `budget`, or more:
// the count of the smallest ones that fit, rounded up by bucketing in powers of two (linear
// time, no sort).
std::size_t most_droppable(const std::vector<double>& terms, double budget);

}  // namespace phongcl
