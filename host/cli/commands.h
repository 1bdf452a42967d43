// The subcommands in one process: each does one command line's work and returns its exit code
// (cli/error_report.h); what they throw, main() tells.
#pragma once

#include "cli/cli.h"

namespace phongcl {

// render: a frame, or with --frames a sequence (render/frame_sequence.h).
int run_render(const CliOptions& options);
// shade: a saved G-buffer under a scene's lights.
int run_shade(const CliOptions& options);
// info: the OpenCL devices, the one --device picks marked.
int run_info(const CliOptions& options);
// compare: two images' differences; exit 1 when pixels differ by more than --fail-threshold.
int run_compare(const CliOptions& options);

}  // namespace phongcl
