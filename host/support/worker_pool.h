// Support: the helper threads that share a data-parallel loop (the rasterizer's tiles) with the caller.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace phongcl {

// Persistent helpers for data-parallel loops. run() hands chunks out one at a time to the
// caller and to whichever helpers are awake, and returns once every chunk is done: it waits for
// chunks in progress, never for a helper that has not started yet. Starting a thread per loop
// would make every loop wait for each helper to be scheduled at least once, which takes
// milliseconds when other processes keep the cores busy.
class WorkerPool {
public:
    explicit WorkerPool(int helpers);
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    int helpers() const { return int(threads_.size()); }

    // Calls work(chunk, worker) once for every chunk in [0, count), from the caller (worker 0)
    // and the helpers (workers 1 to helpers()), count at most 2^20 − 1 (std::length_error
    // beyond). Rethrows the first exception a chunk threw, after all chunks are done.
    using Work = std::function<void(std::size_t chunk, int worker)>;
    void run(std::size_t count, const Work& work);

private:
    void helper_loop(int worker);
    // Takes the next chunk of `generation`; false once there is none (or a newer loop began).
    bool take(std::uint32_t generation, std::size_t& chunk, std::size_t& count);
    void do_chunks(std::uint32_t generation, int worker);

    std::vector<std::thread> threads_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::condition_variable finished_all_;
    // The current loop in one word: generation (24 bits), chunk count (20), next chunk (20). A
    // helper still finishing an older loop compares and swaps the whole word, so it can never
    // take a chunk of a newer one, nor read a newer count against an older index.
    static constexpr std::size_t kMaxChunks = (std::size_t(1) << 20) - 1;
    std::atomic<std::uint64_t> next_{0};
    std::atomic<std::size_t> finished_{0};
    const Work* work_ = nullptr;
    std::exception_ptr error_;
    std::uint32_t generation_ = 0;
    bool stopping_ = false;
};

// WorkerPool::run on `pool`, or every chunk in order on the calling thread when there is none.
inline void run_chunks(WorkerPool* pool, std::size_t count, const WorkerPool::Work& work) {
    if (pool)
        pool->run(count, work);
    else
        for (std::size_t c = 0; c < count; ++c) work(c, 0);
}

}  // namespace phongcl
