// Tests for stage 3, rasterization: the worker pool that shares loops between threads.
#include "support/worker_pool.h"

#include <catch2/catch.hpp>

#include <atomic>
#include <stdexcept>
#include <vector>

using namespace phongcl;

TEST_CASE("The worker pool runs every chunk exactly once, loop after loop", "[threads]") {
    for (int helpers : {0, 1, 3}) {
        WorkerPool pool(helpers);
        REQUIRE(pool.helpers() == helpers);
        for (std::size_t count : {1u, 2u, 7u, 64u, 1000u}) {
            for (int repeat = 0; repeat < 20; ++repeat) {
                std::vector<std::atomic<int>> runs(count);
                std::atomic<int> bad_worker{0};
                pool.run(count, [&](std::size_t chunk, int worker) {
                    ++runs[chunk];
                    if (worker < 0 || worker > helpers) ++bad_worker;
                });
                for (std::size_t c = 0; c < count; ++c) REQUIRE(runs[c] == 1);
                REQUIRE(bad_worker == 0);
            }
        }
    }
}

TEST_CASE("The worker pool finishes every chunk and then rethrows a chunk's exception", "[threads]") {
    WorkerPool pool(1);
    std::atomic<int> done{0};
    REQUIRE_THROWS_AS(pool.run(50,
                               [&](std::size_t chunk, int) {
                                   ++done;
                                   if (chunk == 17) throw std::runtime_error("chunk 17");
                               }),
                      std::runtime_error);
    REQUIRE(done == 50);
    // The pool is still usable afterwards.
    done = 0;
    pool.run(10, [&](std::size_t, int) { ++done; });
    REQUIRE(done == 10);
    REQUIRE_THROWS_AS(pool.run(std::size_t(1) << 21, [](std::size_t, int) {}), std::length_error);
}
