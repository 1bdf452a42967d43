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
    if (S_ISFIFO(info.st_mode)) return "is a FIFO (named pipe)";
    if (S_ISCHR(info.st_mode)) return "is a character device";
    if (S_ISBLK(info.st_mode)) return "is a block device";
    if (S_ISSOCK(info.st_mode)) return "is a socket";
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
    if (::stat(path.c_str(), &info) != 0) return errno == ENOENT ? "does not exist" : std::strerror(errno);
    return kind_of(info);
}

namespace {

[[noreturn]] void refuse_kind(const std::filesystem::path& path, const std::string& what, const std::string& kind) {
    throw InputError(path.string(), "", kind + ", not a regular " + what + " file");
}

[[noreturn]] void refuse_open(const std::filesystem::path& path, const std::string& what, int error) {
    throw InputError(path.string(), "", error == ENOENT ? "no such " + what + " file"
                                                        : "cannot open the " + what + " file: " + std::strerror(error));
}

}  // namespace

void require_regular_file(const std::filesystem::path& path, const std::string& what) {
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0) refuse_open(path, what, errno);
    if (const std::string kind = kind_of(info); !kind.empty()) refuse_kind(path, what, kind);
}

std::string read_input_file(const std::filesystem::path& path, const std::string& what, std::uintmax_t max_bytes) {
    // O_NONBLOCK: opening a FIFO with no writer would otherwise wait forever.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) refuse_open(path, what, errno);
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat info {};
    if (::fstat(fd, &info) != 0) refuse_open(path, what, errno);
    if (const std::string kind = kind_of(info); !kind.empty()) refuse_kind(path, what, kind);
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
        if (n < 0) throw InputError(path.string(), "", "cannot read the " + what + " file: " + std::strerror(errno));
        if (n == 0) break;  // shrank while reading
        done += static_cast<std::size_t>(n);
    }
    text.resize(done);
    return text;
}

}  // namespace phongcl

namespace phongcl {

double physical_memory_bytes() {
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long page_size = ::sysconf(_SC_PAGE_SIZE);
    return pages > 0 && page_size > 0 ? double(pages) * double(page_size) : 0.0;
}

std::string memory_shortfall(const std::string& what, double bytes) {
    const double memory = physical_memory_bytes();
    if (memory > 0.0 && bytes > memory)
        return what + " would need about " + format_bytes(bytes) + ", more than this machine's " +
               format_bytes(memory) + " of memory";
    return "";
}

void require_memory(const std::string& file, const std::string& where, const std::string& what, double bytes) {
    const std::string shortfall = memory_shortfall(what, bytes);
    if (!shortfall.empty()) throw InputError(file, where, shortfall);
}

void require_image_size(const std::string& file, const std::string& image, const std::string& use, int width,
                        int height, double bytes_per_pixel) {
    const double bytes = double(width) * double(height) * bytes_per_pixel;
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    if (width <= 0 || height <= 0 || width > kMaxInputImageSide || height > kMaxInputImageSide)
        throw InputError(file, "data window",
                         size + " pixels: " + image + " may be at most " + std::to_string(kMaxInputImageSide) + "x" +
                             std::to_string(kMaxInputImageSide) + " (this one would need " + format_bytes(bytes) +
                             " of memory to load)");
    require_memory(file, "data window", use + " " + size + " pixels", bytes);
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
    struct stat info_a {}, info_b {};
    if (::stat(a.c_str(), &info_a) == 0 && ::stat(b.c_str(), &info_b) == 0)
        return info_a.st_dev == info_b.st_dev && info_a.st_ino == info_b.st_ino;
    std::error_code error_a, error_b;
    const auto canonical_a = std::filesystem::weakly_canonical(a, error_a);
    const auto canonical_b = std::filesystem::weakly_canonical(b, error_b);
    return !error_a && !error_b && canonical_a == canonical_b;
}

}  // namespace phongcl
