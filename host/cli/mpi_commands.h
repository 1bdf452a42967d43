// Under mpirun: the program as one rank of a job (docs/distributed.md). Built only with MPI.
//
// Every rank parses the same command line and reads the same inputs, so each finds the same
// mistakes; after every step the ranks agree on how it went (MpiJob::agree), rank 0 reports,
// and every rank exits with the worst code. Only rank 0 writes the image of a split frame,
// and only once every band has arrived.
#pragma once

#include "cli/cli.h"
#include "distributed/mpi_job.h"

#include <string>
#include <vector>

namespace phongcl {

// The whole program as one rank of a job: render and shade are split across the ranks; the
// other subcommands (help, info, compare) run on rank 0 alone.
int run_rank(const std::vector<std::string>& args, const MpiJob& job);

// render, a frame's bands or a sequence's frames across the ranks.
int run_render_mpi(const CliOptions& options, const MpiJob& job);
// shade, a saved G-buffer's bands across the ranks.
int run_shade_mpi(const CliOptions& options, const MpiJob& job);

}  // namespace phongcl
