// Support: the helper threads that share a data-parallel loop with the caller.
#include "support/worker_pool.h"

#include <stdexcept>
#include <system_error>

namespace phongcl {

WorkerPool::WorkerPool(int helpers) {
    for (int i = 0; i < helpers; ++i) {
        try {
            threads_.emplace_back([this, i] { helper_loop(i + 1); });
        } catch (const std::system_error&) {
            break;  // no more threads to be had: the caller and the helpers so far do the work
        }
    }
}

WorkerPool::~WorkerPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
}

namespace {

constexpr std::uint64_t kFieldMask = (std::uint64_t(1) << 20) - 1;

std::uint64_t pack(std::uint32_t generation, std::size_t count, std::size_t next) {
    return std::uint64_t(generation & 0xFFFFFFu) << 40 | std::uint64_t(count) << 20 | std::uint64_t(next);
}

}  // namespace

bool WorkerPool::take(std::uint32_t generation, std::size_t& chunk, std::size_t& count) {
    std::uint64_t current = next_.load();
    for (;;) {
        count = std::size_t((current >> 20) & kFieldMask);
        chunk = std::size_t(current & kFieldMask);
        if (std::uint32_t(current >> 40) != (generation & 0xFFFFFFu) || chunk >= count) return false;
        if (next_.compare_exchange_weak(current, current + 1)) return true;
    }
}

void WorkerPool::do_chunks(std::uint32_t generation, int worker) {
    std::size_t chunk = 0, count = 0;
    while (take(generation, chunk, count)) {
        try {
            (*work_)(chunk, worker);
        } catch (...) {
            std::lock_guard<std::mutex> lock(mutex_);
            if (!error_) error_ = std::current_exception();
        }
        if (finished_.fetch_add(1) + 1 == count) {
            std::lock_guard<std::mutex> lock(mutex_);
            finished_all_.notify_all();
        }
    }
}

void WorkerPool::helper_loop(int worker) {
    std::uint32_t seen = 0;
    for (;;) {
        std::uint32_t generation = 0;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
            if (stopping_) return;
            seen = generation = generation_;
        }
        do_chunks(generation, worker);
    }
}

void WorkerPool::run(std::size_t count, const Work& work) {
    if (count == 0) return;
    if (count > kMaxChunks) throw std::length_error("WorkerPool::run: more than 2^20 - 1 chunks");
    std::uint32_t generation = 0;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        generation = ++generation_;
        work_ = &work;
        error_ = nullptr;
        finished_.store(0);
        next_.store(pack(generation, count, 0));
    }
    wake_.notify_all();
    do_chunks(generation, 0);
    {
        std::unique_lock<std::mutex> lock(mutex_);
        finished_all_.wait(lock, [&] { return finished_.load() == count; });
    }
    if (error_) std::rethrow_exception(error_);
}

}  // namespace phongcl
