// Errors the library throws; only the CLI (host/main.cpp) catches them and picks exit codes.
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

}  // namespace phongcl
