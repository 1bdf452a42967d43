// The program's exit codes and messages for the exceptions that reach its top; see error_report.h.
#include "cli/error_report.h"

#include "cl/runtime.h"
#include "errors.h"

#include <new>

namespace phongcl {

namespace {

std::string internal_error_text(const char* what) {
    return std::string("phongcl: internal error: ") + what +
           "\nphongcl: this is a bug in phongcl, not in your input; please report it with the command line "
           "and the files it read\n";
}

}  // namespace

ErrorReport describe(const std::exception_ptr& error) {
    auto line = [](const char* what) { return std::string("phongcl: ") + what + "\n"; };
    try {
        std::rethrow_exception(error);
    } catch (const UsageError& e) {
        return {kExitUserError, line(e.what())};
    } catch (const InputError& e) {
        return {kExitUserError, line(e.what())};
    } catch (const DeviceError& e) {
        return {kExitDevice, line(e.what())};
    } catch (const cl::Error& e) {
        return {kExitDevice, "phongcl: OpenCL error " + std::to_string(e.err()) + " in " + e.what() + "\n"};
    } catch (const std::bad_alloc&) {
        return {kExitUserError, line("out of memory: the input needs more memory than this machine has "
                                     "(README.md, \"Robustness\", lists the limits)")};
    } catch (const InternalError& e) {
        return {kExitInternal, internal_error_text(e.what())};
    } catch (const std::exception& e) {
        return {kExitInternal, internal_error_text(e.what())};
    }
}

}  // namespace phongcl
