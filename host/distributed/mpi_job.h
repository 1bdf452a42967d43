// Distributed rendering: this process as one rank of an MPI job (Open MPI), and what the ranks
// exchange. Compiled only when CMake finds MPI (PHONGCL_MPI); see docs/distributed.md.
//
// A job is started by mpirun, which puts every rank's number in its environment; the program
// initializes MPI only then (launched_by_mpirun), so a plain `phongcl render` never loads MPI's
// runtime and costs what it always did.
#pragma once

#include "gbuffer/gbuffer.h"
#include "gbuffer/rasterizer.h"
#include "shading/band_counts.h"
#include "shading/shaded_image.h"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace phongcl {

// True when mpirun (or another PMIx launcher) started this process as a rank of a job.
bool launched_by_mpirun();

// Another rank failed its step while this one was still in it: the ranks have agreed on how
// the step went (`codes`, every rank's exit code by rank, as MpiJob::agree gives them), and
// the step is over on every rank. Thrown by the exchanges inside a step (MpiJob::count_bands,
// MpiJob::meet); whoever runs the step catches it and ends the step with those codes, without
// agreeing again.
class StepFailedElsewhere : public std::runtime_error {
public:
    explicit StepFailedElsewhere(std::vector<int> codes);
    const std::vector<int>& codes() const { return codes_; }

private:
    std::vector<int> codes_;
};

// MPI initialized for the life of the object (MPI_Init, MPI_Finalize). One per process.
//
// The ranks' work comes in steps (read the inputs, render the band, gather), each ended by
// agree(). Inside a step the ranks meet in exchanges too (the culling counts, the gathers), so
// a rank that fails in the middle of one goes to the agreement while the others are at an
// exchange. Every exchange inside a step and the agreement are therefore one and the same
// collective: an MPI_Allgather of one record per rank, saying which of the two the rank is in.
// A rank at an exchange that finds another rank agreeing takes that as the step's agreement
// and throws StepFailedElsewhere, so every rank leaves the step at the same collective, and
// each exits with the failed rank's code (docs/distributed.md, "Faults").
class MpiJob {
public:
    // The most counts one exchange of count_bands carries (light culling passes 2 or 3).
    static constexpr std::size_t kMaxBandCounts = 8;

    MpiJob(int& argc, char**& argv);
    ~MpiJob();
    MpiJob(const MpiJob&) = delete;
    MpiJob& operator=(const MpiJob&) = delete;

    int rank() const { return rank_; }
    int size() const { return size_; }
    // The ranks of the job on this machine (they share its cores).
    int local_size() const { return local_size_; }

    // Every rank's exit code for the step just done, by rank, known to every rank: a collective
    // each rank reaches whether its step failed or not, so a rank that failed never leaves the
    // others waiting in a later exchange. A rank still inside its step, at an exchange, counts 0
    // (it leaves with StepFailedElsewhere).
    std::vector<int> agree(int exit_code) const;

    // Every rank's value (a time, say), by rank, known to every rank. Between steps only.
    std::vector<double> share(double value) const;

    // A split frame's BandCounter (rank r holds band r, in row order): `counts` summed over the
    // ranks before this one and over all, known to every rank. An exchange inside a step (it
    // throws StepFailedElsewhere when another rank failed); every rank passes as many counts,
    // at most kMaxBandCounts.
    BandTotals count_bands(const std::vector<std::uint64_t>& counts) const;
    // That, as a RenderOptions::count_bands for a frame this job splits (the job outlives it).
    BandCounter band_counter() const;

    // An exchange inside a step that carries nothing: every rank has reached this point, or
    // StepFailedElsewhere. Before collectives that cannot carry the records (the gathers), so
    // that no rank enters those while another has left its step.
    void meet() const;

    // Gathers the rows `band` of a frame `row_bytes` wide from every rank into `whole` on rank 0
    // (`bands`: every rank's rows, as split_rows gave them; `whole` holds all the frame's rows
    // on rank 0 and is ignored elsewhere). One MPI_Gatherv, counted in rows; after a meet(),
    // with nothing that can fail on one rank alone between them.
    void gather_rows(const void* band, const RowRange& own, std::size_t row_bytes, const std::vector<RowRange>& bands,
                     void* whole) const;

private:
    // The collective of agree() and of every exchange: each rank's record, by rank.
    std::vector<std::uint64_t> exchange_records(bool agreeing, int exit_code,
                                                const std::vector<std::uint64_t>& counts) const;
    // At an exchange: throws StepFailedElsewhere when a rank was agreeing.
    void leave_if_another_agreed(const std::vector<std::uint64_t>& records) const;

    int rank_ = 0, size_ = 1, local_size_ = 1;
};

// Rank 0 gets the whole image of a frame every rank rendered a band of (the planes `request`
// names, which every band must hold: Gouraud's and flat's frames have no unclamped planes, so
// their request says unclamped = false); the other ranks get an empty image. `width` and
// `height` are the frame's.
ShadedImage gather_image(const MpiJob& job, const ShadedImage& band, const std::vector<RowRange>& bands, int width,
                         int height, const ShadeRequest& request);

// The same for a band's G-buffer (render --gbuffer).
GBuffer gather_gbuffer(const MpiJob& job, const GBuffer& band, const std::vector<RowRange>& bands, int height);

// The threads each rank on this machine should take: its share of the cores, at least one
// (ranks × threads = cores).
int threads_per_rank(int local_ranks);

}  // namespace phongcl
