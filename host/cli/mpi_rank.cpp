// The program as one rank of a job: render and shade split, the other subcommands on rank 0.
#include "cli/mpi_commands.h"

#include "cli/commands.h"
#include "cli/error_report.h"
#include "cli/rank_steps.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <vector>

namespace phongcl {

int run_rank(const std::vector<std::string>& args, const MpiJob& job) {
    // PoCL's threads, unless the user chose: each rank takes its share of this machine's cores
    // (set before the first OpenCL call, when PoCL reads it).
    if (!std::getenv("POCL_MAX_PTHREAD_COUNT"))
        ::setenv("POCL_MAX_PTHREAD_COUNT", std::to_string(threads_per_rank(job.local_size())).c_str(), 1);
    CliOptions options;
    if (const int code = agreed_step(job, [&] { options = parse_command_line(args); })) return code;
    const bool split = !options.help && (options.subcommand == Subcommand::render || options.subcommand == Subcommand::shade);
    if (!split) {
        int code = 0;
        if (job.rank() == 0) {
            try {
                if (options.subcommand == Subcommand::help || options.help)
                    std::fputs(usage(options.subcommand == Subcommand::help
                                         ? std::nullopt
                                         : std::optional<Subcommand>(options.subcommand))
                                   .c_str(),
                               stdout);
                else if (options.subcommand == Subcommand::info)
                    code = run_info(options);
                else if (options.subcommand == Subcommand::compare)
                    code = run_compare(options);
            } catch (...) {
                const ErrorReport report = describe(std::current_exception());
                std::fputs(report.text.c_str(), stderr);
                code = report.exit_code;
            }
        }
        const std::vector<int> codes = job.agree(code);
        return *std::max_element(codes.begin(), codes.end());
    }
    return options.subcommand == Subcommand::render ? run_render_mpi(options, job) : run_shade_mpi(options, job);
}

}  // namespace phongcl
