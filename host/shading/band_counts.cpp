// Stage 4, shading: counts added over a frame's bands; see band_counts.h.
#include "shading/band_counts.h"

#include "errors.h"

namespace phongcl {

BandTotals count_over_bands(const BandCounter& counter, const std::vector<std::uint64_t>& counts) {
    if (!counter) return {std::vector<std::uint64_t>(counts.size(), 0), counts};
    BandTotals totals = counter(counts);
    if (totals.above.size() != counts.size() || totals.frame.size() != counts.size())
        throw InternalError("count_over_bands: the counter returned another number of counts");
    return totals;
}

}  // namespace phongcl
