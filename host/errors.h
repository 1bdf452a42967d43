// Errors the library throws; only the programs' main() catches them and picks exit codes.
//
// The ladder, from the user's fault to ours (host/cli/error_report.cpp maps each to its exit code):
//   UsageError, InputError  the user asked for something wrong: fix the command or the file (2)
//   DeviceError             the OpenCL platform or device failed (3)
//   InternalError           phongcl broke one of its own invariants: a bug to report (4)
#pragma once

#include <stdexcept>
#include <string>

namespace phongcl {

// A bad input file: names the file, where in it (a JSON path such as `lights[3].spotCutoff`,
// or `line 12` for a mesh), and the reason. what() is the one-line message the user sees.
class InputError : public std::runtime_error {
public:
    InputError(const std::string& file, const std::string& where, const std::string& reason)
        : std::runtime_error(file + (where.empty() ? "" : ": " + where) + ": " + reason),
          file_(file), where_(where), reason_(reason) {}

    const std::string& file() const { return file_; }
    const std::string& where() const { return where_; }
    const std::string& reason() const { return reason_; }

private:
    std::string file_;
    std::string where_;
    std::string reason_;
};

// The OpenCL side failed: no platform, no device, a build error (with its log).
class DeviceError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A command line the user got wrong, or a --device spec no device matches; the message says
// what and which --help (or `phongcl info`) to read.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A broken invariant: a caller inside phongcl passed what a function's contract rules out (a
// mesh without normals, planes of different sizes). Never the user's fault, so main() asks for
// a bug report instead of suggesting a fix.
class InternalError : public std::logic_error {
public:
    using std::logic_error::logic_error;
};

}  // namespace phongcl
