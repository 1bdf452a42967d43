// A rank's work in steps, each ended by the ranks' agreement on how it went (MpiJob::agree).
// Built only with MPI.
#pragma once

#include "distributed/mpi_job.h"

#include <functional>

namespace phongcl {

// Runs `step` on every rank; returns the worst exit code any rank had (0: every rank did it).
// A failure rank 0 shares (a bad input every rank read) is told once, by rank 0; one that
// only some ranks had (their OpenCL device) is told by those ranks, naming themselves, and
// rank 0 says so, with what it means for the output (`outcome`). A rank that failed in the
// middle of its step ends it for the others too: they leave at their next exchange
// (StepFailedElsewhere, distributed/mpi_job.h), where the job has agreed already.
int agreed_step(const MpiJob& job, const std::function<void()>& step, const char* outcome = "nothing was written");

// A test hook, not an option: PHONGCL_TEST_ABORT_RANK=R makes rank R die by SIGKILL once its
// band is rendered, as a crashed node's process would, without a word to the other ranks
// (tests/test_mpi.cpp).
void leave_if_test_says(const MpiJob& job, const char* when);

}  // namespace phongcl
