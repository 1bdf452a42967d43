// A rank's steps and the ranks' agreement on them; see rank_steps.h.
#include "cli/rank_steps.h"

#include "cli/error_report.h"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <vector>

namespace phongcl {

int agreed_step(const MpiJob& job, const std::function<void()>& step, const char* outcome) {
    ErrorReport report;
    std::optional<std::vector<int>> agreed;  // when another rank's failure ended the step
    try {
        step();
    } catch (const StepFailedElsewhere& e) {
        agreed = e.codes();
    } catch (...) {
        report = describe(std::current_exception());
    }
    const std::vector<int> codes = agreed ? *agreed : job.agree(report.exit_code);
    if (report.exit_code != 0 && (job.rank() == 0 || codes[0] == 0)) {
        std::string text = report.text;
        if (job.rank() != 0)  // "phongcl: rank R: ..." on each of its lines
            for (std::size_t at = 0; (at = text.find("phongcl: ", at)) != std::string::npos; at += 9)
                text.insert(at + 9, "rank " + std::to_string(job.rank()) + ": ");
        std::fputs(text.c_str(), stderr);
    }
    if (job.rank() == 0 && codes[0] == 0)
        for (std::size_t r = 1; r < codes.size(); ++r)
            if (codes[r] != 0)
                std::fprintf(stderr, "phongcl: rank %zu of %zu failed (exit %d): %s\n", r, codes.size(), codes[r],
                             outcome);
    return *std::max_element(codes.begin(), codes.end());
}

void leave_if_test_says(const MpiJob& job, const char* when) {
    const char* value = std::getenv("PHONGCL_TEST_ABORT_RANK");
    if (!value || std::to_string(job.rank()) != value) return;
    std::fprintf(stderr, "phongcl: rank %d: PHONGCL_TEST_ABORT_RANK: leaving the job %s\n", job.rank(), when);
    std::fflush(stderr);
    std::raise(SIGKILL);
}

}  // namespace phongcl
