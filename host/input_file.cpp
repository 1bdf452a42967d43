// Reading input files safely: regular files only, size checked before reading.
#include "input_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace phongcl {

namespace {

std::string kind_of(const struct stat& info) {
    if (S_ISREG(info.st_mode)) return "";
    if (S_ISDIR(info.st_mode)) return "is a directory";
    if (S_ISFIFO(info.st_mode)) return "is a FIFO (named pipe), not a regular file";
    if (S_ISCHR(info.st_mode)) return "is a character device, not a regular file";
    if (S_ISBLK(info.st_mode)) return "is a block device, not a regular file";
    if (S_ISSOCK(info.st_mode)) return "is a socket, not a regular file";
    return "is not a regular file";
}

}  // namespace

std::string format_bytes(double bytes) {
    const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB"};
    int unit = 0;
    while (bytes >= 1024.0 && unit < 5) {
        bytes /= 1024.0;
        ++unit;
    }
    char text[48];
    std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.1f %s", bytes, units[unit]);
    return text;
}

std::string not_a_regular_file(const std::filesystem::path& path) {
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0) return errno == ENOENT ? "no such file" : std::strerror(errno);
    return kind_of(info);
}

void require_regular_file(const std::filesystem::path& path, const std::string& what) {
    const std::string problem = not_a_regular_file(path);
    if (!problem.empty()) throw InputError(path.string(), "", "cannot open the " + what + " file: " + problem);
}

std::string read_input_file(const std::filesystem::path& path, const std::string& what, std::uintmax_t max_bytes) {
    const auto refuse = [&](const std::string& why) {
        throw InputError(path.string(), "", "cannot open the " + what + " file: " + why);
    };
    // O_NONBLOCK: opening a FIFO with no writer would otherwise wait forever.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) refuse(errno == ENOENT ? "no such file" : std::strerror(errno));
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat info {};
    if (::fstat(fd, &info) != 0) refuse(std::strerror(errno));
    if (const std::string kind = kind_of(info); !kind.empty()) refuse(kind);
    const auto size = static_cast<std::uintmax_t>(info.st_size);
    if (size > max_bytes)
        throw InputError(path.string(), "",
                         "the " + what + " file is " + format_bytes(double(size)) + ", more than the limit of " +
                             format_bytes(double(max_bytes)));
    std::string text(static_cast<std::size_t>(size), '\0');
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::read(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) refuse(std::strerror(errno));
        if (n == 0) break;  // shrank while reading
        done += static_cast<std::size_t>(n);
    }
    text.resize(done);
    return text;
}

}  // namespace phongcl
