// Distributed rendering: MPI's initialization, the ranks' agreement on errors and their exchanges
// inside a step, the gather.
#include "distributed/mpi_job.h"

#include "errors.h"

#include <mpi.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <thread>
#include <utility>

namespace phongcl {

namespace {

// A test hook, not an option: PHONGCL_TEST_FAIL_RANK=R:counts makes rank R throw at its first
// count of light culling's decisions, and R:gather before its band is gathered, as a device or
// an allocation failing in the middle of a band would, while the other ranks carry on
// (tests/test_mpi.cpp). It throws a DeviceError, so the job's exit code is the device's, 3.
void fail_if_test_says(int rank, const char* where) {
    const char* value = std::getenv("PHONGCL_TEST_FAIL_RANK");
    if (!value || std::string(value) != std::to_string(rank) + ":" + where) return;
    throw DeviceError(std::string("PHONGCL_TEST_FAIL_RANK: this rank fails at its band's ") + where);
}

}  // namespace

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

namespace {

// A rank's record in the collective of the agreement and the exchanges: whether it is agreeing,
// its exit code, then an exchange's counts (zeros past them).
constexpr std::size_t kRecordAgreeing = 0, kRecordExitCode = 1, kRecordCounts = 2;
constexpr std::size_t kRecordSize = kRecordCounts + MpiJob::kMaxBandCounts;

std::vector<int> exit_codes_of(const std::vector<std::uint64_t>& records, int ranks) {
    std::vector<int> codes(std::size_t(ranks), 0);
    for (std::size_t r = 0; r < codes.size(); ++r)
        if (records[r * kRecordSize + kRecordAgreeing]) codes[r] = int(records[r * kRecordSize + kRecordExitCode]);
    return codes;
}

}  // namespace

StepFailedElsewhere::StepFailedElsewhere(std::vector<int> codes)
    : std::runtime_error("another rank of the job failed its step"), codes_(std::move(codes)) {}

std::vector<std::uint64_t> MpiJob::exchange_records(bool agreeing, int exit_code,
                                                    const std::vector<std::uint64_t>& counts) const {
    std::vector<std::uint64_t> own(kRecordSize, 0);
    own[kRecordAgreeing] = agreeing ? 1 : 0;
    own[kRecordExitCode] = std::uint64_t(exit_code);
    std::copy(counts.begin(), counts.end(), own.begin() + kRecordCounts);
    std::vector<std::uint64_t> records(kRecordSize * std::size_t(size_), 0);
    MPI_Allgather(own.data(), int(kRecordSize), MPI_UINT64_T, records.data(), int(kRecordSize), MPI_UINT64_T,
                  MPI_COMM_WORLD);
    return records;
}

void MpiJob::leave_if_another_agreed(const std::vector<std::uint64_t>& records) const {
    for (int r = 0; r < size_; ++r)
        if (records[std::size_t(r) * kRecordSize + kRecordAgreeing])
            throw StepFailedElsewhere(exit_codes_of(records, size_));
}

std::vector<int> MpiJob::agree(int exit_code) const {
    return exit_codes_of(exchange_records(true, exit_code, {}), size_);
}

void MpiJob::meet() const { leave_if_another_agreed(exchange_records(false, 0, {})); }

std::vector<double> MpiJob::share(double value) const {
    std::vector<double> values(static_cast<std::size_t>(size_), 0.0);
    MPI_Allgather(&value, 1, MPI_DOUBLE, values.data(), 1, MPI_DOUBLE, MPI_COMM_WORLD);
    return values;
}

BandTotals MpiJob::count_bands(const std::vector<std::uint64_t>& counts) const {
    // The same on every rank (the same call of the same shader), so every rank throws here
    // together and agrees at once.
    const std::size_t n = counts.size();
    if (n > kMaxBandCounts)
        throw InternalError("count_bands: " + std::to_string(n) + " counts, more than an exchange carries (" +
                            std::to_string(kMaxBandCounts) + ")");
    fail_if_test_says(rank_, "counts");
    const std::vector<std::uint64_t> records = exchange_records(false, 0, counts);
    leave_if_another_agreed(records);
    BandTotals totals{std::vector<std::uint64_t>(n, 0), std::vector<std::uint64_t>(n, 0)};
    for (int r = 0; r < size_; ++r)
        for (std::size_t k = 0; k < n; ++k) {
            const std::uint64_t v = records[std::size_t(r) * kRecordSize + kRecordCounts + k];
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

// `whole` is sized on rank 0 before the ranks meet: nothing between the meeting and the last
// gather may fail on one rank alone.
template <class Plane>
void gather_plane(const MpiJob& job, const Plane& band, const RowRange& own, const std::vector<RowRange>& bands,
                  int width, Plane& whole) {
    job.gather_rows(band.data(), own, std::size_t(width) * sizeof(band[0]), bands, whole.data());
}

}  // namespace

ShadedImage gather_image(const MpiJob& job, const ShadedImage& band, const std::vector<RowRange>& bands, int width,
                         int height, const ShadeRequest& request) {
    fail_if_test_says(job.rank(), "gather");
    const RowRange own = bands.at(std::size_t(job.rank()));
    if (band.width != width || band.height != own.end - own.begin)
        throw InternalError("gather_image: rank " + std::to_string(job.rank()) + " holds " + std::to_string(band.width) +
                            "x" + std::to_string(band.height) + ", not its band of rows [" +
                            std::to_string(own.begin) + ", " + std::to_string(own.end) + ")");
    // By the request, never by what this rank holds, so every rank takes part in the same
    // gathers (an empty band holds no pixels of any plane).
    const std::vector<std::pair<bool, std::size_t>> planes = {
        {request.color, band.red.size()},
        {request.color, band.green.size()},
        {request.color, band.blue.size()},
        {request.unclamped, band.unclamped_red.size()},
        {request.unclamped, band.unclamped_green.size()},
        {request.unclamped, band.unclamped_blue.size()},
        {request.rgba8, band.rgba8.size()}};
    for (const auto& [wanted, size] : planes)
        if (wanted && size != band.pixel_count())
            throw InternalError("gather_image: rank " + std::to_string(job.rank()) + " lacks a plane it was asked for");
    ShadedImage whole;
    if (job.rank() == 0) whole.allocate(width, height, request);
    job.meet();
    auto gather = [&](bool wanted, const auto& from, auto& to) {
        if (wanted) gather_plane(job, from, own, bands, width, to);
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
    job.meet();
    for (auto plane : {&GBuffer::pos_x, &GBuffer::pos_y, &GBuffer::pos_z, &GBuffer::normal_x, &GBuffer::normal_y,
                       &GBuffer::normal_z})
        gather_plane(job, band.*plane, own, bands, band.width, whole.*plane);
    gather_plane(job, band.material, own, bands, band.width, whole.material);
    return whole;
}

int threads_per_rank(int local_ranks) {
    const int cores = std::max(1, int(std::thread::hardware_concurrency()));
    return std::max(1, cores / std::max(1, local_ranks));
}

}  // namespace phongcl
