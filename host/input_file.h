// Reading input files safely: only regular files are read (a FIFO, /dev/zero or a directory
// given as an input would hang the program or read forever), and only up to a size limit
// checked before anything is allocated.
#pragma once

#include "errors.h"

#include <cstdint>
#include <filesystem>
#include <string>

namespace phongcl {

// The most bytes a scene file (JSON) may have.
inline constexpr std::uintmax_t kMaxSceneFileBytes = std::uintmax_t(64) << 20;
// The most bytes an OBJ or MTL file may have.
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t(1) << 30;

// Why `path` (symbolic links followed) cannot be read as an input file: "" for a regular file,
// else "does not exist", "is a directory", "is a FIFO (named pipe)", "is a character device", ...
std::string not_a_regular_file(const std::filesystem::path& path);

// Throws InputError(path, "", "no such <what> file" or "is a FIFO (named pipe), not a regular
// <what> file", ...) unless `path` is a regular file (images and G-buffers, which OpenImageIO opens, are checked with this first).
void require_regular_file(const std::filesystem::path& path, const std::string& what);

// The whole content of a regular file of at most `max_bytes` bytes. The file is opened
// without blocking and checked on the open descriptor, so no FIFO or device is ever read.
std::string read_input_file(const std::filesystem::path& path, const std::string& what, std::uintmax_t max_bytes);

// "12.5 MiB", "3 GiB": a byte count as a message shows it.
std::string format_bytes(double bytes);

}  // namespace phongcl

namespace phongcl {

// This machine's physical memory in bytes.
double physical_memory_bytes();

// "<what> would need about <bytes>, more than this machine's <memory> of memory" when `bytes`
// exceeds the physical memory, else empty: checked before allocating.
std::string memory_shortfall(const std::string& what, double bytes);

// Throws InputError(file, where, memory_shortfall(what, bytes)) when that is not empty.
void require_memory(const std::string& file, const std::string& where, const std::string& what, double bytes);

// The most pixels a side of an image phongcl reads (a G-buffer, an image to compare), as a
// scene's image may have (host/scene/scene_loader.cpp).
inline constexpr int kMaxInputImageSide = 16384;

// Throws InputError(file, "data window", ...) unless a header's width x height is within
// kMaxInputImageSide a side and `bytes_per_pixel` for each pixel fits this machine's memory: checked
// from the header, before the pixels are allocated, since a small compressed file can claim
// 100000x100000 pixels. `image` names the kind ("a G-buffer"), `use` what the bytes are for
// ("loading and shading").
void require_image_size(const std::string& file, const std::string& image, const std::string& use, int width,
                        int height, double bytes_per_pixel);

// True when `a` and `b` name the same file: the same inode when both exist, else the same
// path once symbolic links and `..` are resolved.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace phongcl
