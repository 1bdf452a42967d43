// Stage 5, the image: image files encoded and written on threads of their own.
//
// A sequence hands each finished frame here and renders the next while these threads encode
// and write it (write_image: a temporary, renamed into place when whole). With more than one
// thread, frames are encoded side by side (a PNG's one deflate stream keeps each frame's encode
// serial). Memory holds threads + 1 images: those being written and the one being rendered.
#pragma once

#include "image/image_io.h"
#include "shading/shaded_image.h"

#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

namespace phongcl {

class BackgroundImageWriter {
public:
    // `threads` writers (at least 1), each file written with `png` (PNG files only).
    BackgroundImageWriter(bool hdr, int threads, PngCompression png);
    // Waits for the writes in flight, so no file is left half-written; an error they had is
    // dropped (call finish() to hear of it).
    ~BackgroundImageWriter();
    BackgroundImageWriter(const BackgroundImageWriter&) = delete;
    BackgroundImageWriter& operator=(const BackgroundImageWriter&) = delete;

    // Waits until fewer than `threads` images are waiting or being written, then takes
    // `image` to write to `path` and gives back in `image` the planes of one already written
    // (or an empty image), for the next frame to reuse. Throws the error of an earlier write
    // (an InputError naming its file).
    void submit(const std::filesystem::path& path, ShadedImage& image);

    // Waits until every image handed over is written; throws the first write error.
    void finish();

    // The writer threads' seconds spent encoding and writing, all images so far, summed.
    double write_seconds() const;
    int images_written() const;

private:
    struct Job {
        std::filesystem::path path;
        ShadedImage image;
    };

    void run();
    void rethrow(std::unique_lock<std::mutex>& lock);

    const bool hdr_;
    const int threads_;
    const PngCompression png_;
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<Job> queue_;            // handed over, not yet taken by a writer
    int in_flight_ = 0;                // queued or being written
    std::vector<ShadedImage> spare_;   // written images whose planes the next frames reuse
    bool stopping_ = false;
    std::exception_ptr error_;
    double write_seconds_ = 0.0;
    int written_ = 0;
    std::vector<std::thread> writers_;  // last: they start once the members above exist
};


}  // namespace phongcl
