// The phongcl command-line program: hands its command line to the subcommand that runs it
// (cli/commands.h; under mpirun, cli/mpi_commands.h) and, in one process, tells what it threw
// with its exit code (cli/error_report.h).
#include "cli/cli.h"
#include "cli/commands.h"
#include "cli/error_report.h"
#include "temp_files.h"

#if PHONGCL_MPI
#include "cli/mpi_commands.h"
#include "distributed/mpi_job.h"
#endif

#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <vector>

using namespace phongcl;

int main(int argc, char** argv) {
    const std::vector<std::string> args(argv + 1, argv + argc);
    install_interrupt_cleanup();
#if PHONGCL_MPI
    if (launched_by_mpirun()) {
        const MpiJob job(argc, argv);
        return run_rank(args, job);
    }
#endif
    try {
        const CliOptions options = parse_command_line(args);
        if (options.subcommand == Subcommand::help || options.help) {
            std::fputs(usage(options.subcommand == Subcommand::help ? std::nullopt
                                                                    : std::optional<Subcommand>(options.subcommand))
                           .c_str(),
                       stdout);
            return 0;
        }
        switch (options.subcommand) {
        case Subcommand::info: return run_info(options);
        case Subcommand::compare: return run_compare(options);
        case Subcommand::render: return run_render(options);
        case Subcommand::shade: return run_shade(options);
        case Subcommand::help: break;
        }
    } catch (...) {
        const ErrorReport report = describe(std::current_exception());
        std::fputs(report.text.c_str(), stderr);
        return report.exit_code;
    }
    return 0;
}
