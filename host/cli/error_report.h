// The program's exit codes, and an exception as the user hears of it: the message and the code.
#pragma once

#include <exception>
#include <string>

namespace phongcl {

// Exit codes, the error ladder of errors.h: 0 success, 1 a comparison found differences, 2 the
// user's mistake (command line, input file, --device), 3 the OpenCL device failed, 4 a bug in
// phongcl (a broken invariant, or an error nothing expected).
constexpr int kExitDifferent = 1;
constexpr int kExitUserError = 2;
constexpr int kExitDevice = 3;
constexpr int kExitInternal = 4;

// An exception as the user hears of it: the message and the exit code of the ladder above.
struct ErrorReport {
    int exit_code = 0;
    std::string text;  // whole lines, each starting "phongcl: "
};

// The report of any exception the program lets reach its top (the ladder of errors.h).
ErrorReport describe(const std::exception_ptr& error);

}  // namespace phongcl
