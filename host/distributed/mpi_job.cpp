// Distributed rendering: MPI's initialization, the ranks' agreement on errors, the gather.
#include "distributed/mpi_job.h"

#include "errors.h"

#include <mpi.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <thread>

namespace phongcl {

bool launched_by_mpirun() {
    return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr;
}

MpiJob::MpiJob(int& argc, char**& argv) {
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Comm local;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
    MPI_Comm_size(local, &local_size_);
    MPI_Comm_free(&local);
}

MpiJob::~MpiJob() { MPI_Finalize(); }

std::vector<int> MpiJob::agree(int exit_code) const {
    std::vector<int> codes(static_cast<std::size_t>(size_), 0);
    MPI_Allgather(&exit_code, 1, MPI_INT, codes.data(), 1, MPI_INT, MPI_COMM_WORLD);
    return codes;
}

std::vector<double> MpiJob::share(double value) const {
    std::vector<double> values(static_cast<std::size_t>(size_), 0.0);
    MPI_Allgather(&value, 1, MPI_DOUBLE, values.data(), 1, MPI_DOUBLE, MPI_COMM_WORLD);
    return values;
}

BandTotals MpiJob::count_bands(const std::vector<std::uint64_t>& counts) const {
    const std::size_t n = counts.size();
    std::vector<std::uint64_t> every(n * std::size_t(size_), 0);
    MPI_Allgather(counts.data(), int(n), MPI_UINT64_T, every.data(), int(n), MPI_UINT64_T, MPI_COMM_WORLD);
    BandTotals totals{std::vector<std::uint64_t>(n, 0), std::vector<std::uint64_t>(n, 0)};
    for (int r = 0; r < size_; ++r)
        for (std::size_t k = 0; k < n; ++k) {
            const std::uint64_t v = every[std::size_t(r) * n + k];
            totals.frame[k] += v;
            if (r < rank_) totals.above[k] += v;
        }
    return totals;
}

BandCounter MpiJob::band_counter() const {
    return [this](const std::vector<std::uint64_t>& counts) { return count_bands(counts); };
}

void MpiJob::gather_rows(const void* band, const RowRange& own, std::size_t row_bytes,
                         const std::vector<RowRange>& bands, void* whole) const {
    if (int(bands.size()) != size_) throw InternalError("gather_rows: one band per rank is needed");
    if (row_bytes > std::size_t(1) << 30) throw InternalError("gather_rows: a row of more than 1 GiB");
    // Counted in rows, so a frame of more than 2^31 bytes (a 16K poster's float planes) still
    // fits MPI's int counts.
    MPI_Datatype row;
    MPI_Type_contiguous(int(row_bytes), MPI_BYTE, &row);
    MPI_Type_commit(&row);
    std::vector<int> counts(bands.size()), starts(bands.size());
    for (std::size_t r = 0; r < bands.size(); ++r) {
        counts[r] = bands[r].end - bands[r].begin;
        starts[r] = bands[r].begin;
    }
    MPI_Gatherv(band, own.end - own.begin, row, whole, counts.data(), starts.data(), row, 0, MPI_COMM_WORLD);
    MPI_Type_free(&row);
}

namespace {

template <class Plane>
void gather_plane(const MpiJob& job, const Plane& band, const RowRange& own, const std::vector<RowRange>& bands,
                  int width, int height, Plane& whole) {
    if (job.rank() == 0) whole.resize(std::size_t(width) * std::size_t(height));
    job.gather_rows(band.data(), own, std::size_t(width) * sizeof(band[0]), bands, whole.data());
}

}  // namespace

ShadedImage gather_image(const MpiJob& job, const ShadedImage& band, const std::vector<RowRange>& bands, int width,
                         int height, const ShadeRequest& request) {
    const RowRange own = bands.at(std::size_t(job.rank()));
    if (band.width != width || band.height != own.end - own.begin)
        throw InternalError("gather_image: rank " + std::to_string(job.rank()) + " holds " + std::to_string(band.width) +
                            "x" + std::to_string(band.height) + ", not its band of rows [" +
                            std::to_string(own.begin) + ", " + std::to_string(own.end) + ")");
    ShadedImage whole;
    if (job.rank() == 0) whole.allocate(width, height, request);
    // By the request, never by what this rank holds, so every rank takes part in the same
    // gathers (an empty band holds no pixels of any plane).
    auto gather = [&](bool wanted, const auto& from, auto& to) {
        if (!wanted) return;
        if (from.size() != band.pixel_count())
            throw InternalError("gather_image: rank " + std::to_string(job.rank()) + " lacks a plane it was asked for");
        gather_plane(job, from, own, bands, width, height, to);
    };
    gather(request.color, band.red, whole.red);
    gather(request.color, band.green, whole.green);
    gather(request.color, band.blue, whole.blue);
    gather(request.unclamped, band.unclamped_red, whole.unclamped_red);
    gather(request.unclamped, band.unclamped_green, whole.unclamped_green);
    gather(request.unclamped, band.unclamped_blue, whole.unclamped_blue);
    gather(request.rgba8, band.rgba8, whole.rgba8);
    return whole;
}

GBuffer gather_gbuffer(const MpiJob& job, const GBuffer& band, const std::vector<RowRange>& bands, int height) {
    const RowRange own = bands.at(std::size_t(job.rank()));
    // A saved G-buffer is complete (render rasterizes every plane when it saves one).
    if (band.planes != GBufferPlanes::all())
        throw InternalError("gather_gbuffer: rank " + std::to_string(job.rank()) + "'s band lacks planes");
    GBuffer whole;
    if (job.rank() == 0) whole.resize(band.width, height);
    for (auto plane : {&GBuffer::pos_x, &GBuffer::pos_y, &GBuffer::pos_z, &GBuffer::normal_x, &GBuffer::normal_y,
                       &GBuffer::normal_z})
        gather_plane(job, band.*plane, own, bands, band.width, height, whole.*plane);
    gather_plane(job, band.material, own, bands, band.width, height, whole.material);
    return whole;
}

int threads_per_rank(int local_ranks) {
    const int cores = std::max(1, int(std::thread::hardware_concurrency()));
    return std::max(1, cores / std::max(1, local_ranks));
}

}  // namespace phongcl
