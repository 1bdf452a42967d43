// Stage 4, shading: counts added over the bands of a frame split across processes.
//
// Light culling decides for the whole frame whether it pays: the look ahead over a grid of
// pixels, and after binning the share of the lights the tiles keep (cl_shader.cpp). A frame
// shaded as bands of rows, one per process (render/band_split.h), makes the same decisions:
// each band counts its share (sampled pixels, lights kept, lit tiles), the counts are added
// over the bands, and every band decides from the frame's totals. The counts are integers, so
// their sums are exact in any order: a split frame decides what the single process decides,
// and its image is the single process's bit for bit.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace phongcl {

struct BandTotals {
    std::vector<std::uint64_t> above;  // summed over the bands above this one (zeros for the first)
    std::vector<std::uint64_t> frame;  // summed over every band of the frame
};

// Adds a band's `counts` over every band of its frame. A collective: every band calls it at
// the same points with as many counts (an empty band with zeros), so a shader given one must
// be given every band of the frame, one band per call. host/distributed/ supplies it for MPI's
// ranks (one band each, in row order).
using BandCounter = std::function<BandTotals(const std::vector<std::uint64_t>& counts)>;

// `counter`'s totals; with none (one process shades the whole frame, or a band on its own),
// the band's own: nothing above it, the frame's counts its counts.
BandTotals count_over_bands(const BandCounter& counter, const std::vector<std::uint64_t>& counts);

}  // namespace phongcl
