// Stage 5, the image: image files encoded and written on a thread of their own.
//
// A sequence hands each finished frame here and renders the next while this thread encodes
// and writes it (write_image: a temporary, renamed into place when whole). One frame waits at
// most, so memory holds two images: the one being written and the one being rendered.
#pragma once

#include "shading/shaded_image.h"

#include <condition_variable>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

namespace phongcl {

class BackgroundImageWriter {
public:
    explicit BackgroundImageWriter(bool hdr);
    // Waits for the write in flight, so no file is left half-written; an error it had is dropped
    // (call finish() to hear of it).
    ~BackgroundImageWriter();
    BackgroundImageWriter(const BackgroundImageWriter&) = delete;
    BackgroundImageWriter& operator=(const BackgroundImageWriter&) = delete;

    // Waits until the previous image is written, then takes `image` to write to `path` and
    // gives back in `image` the previous one's planes, for the next frame to reuse. Throws
    // the previous write's error (an InputError naming its file).
    void submit(const std::filesystem::path& path, ShadedImage& image);

    // Waits until every image handed over is written; throws the last write's error.
    void finish();

    // The writer thread's seconds spent encoding and writing, all images so far.
    double write_seconds() const;
    int images_written() const;

private:
    void run();
    void wait_idle(std::unique_lock<std::mutex>& lock);
    void rethrow(std::unique_lock<std::mutex>& lock);

    const bool hdr_;
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    bool pending_ = false;   // `next_` waits to be written
    bool writing_ = false;
    bool stopping_ = false;
    std::filesystem::path next_path_;
    ShadedImage next_;       // the image to write, then the one written last
    std::exception_ptr error_;
    double write_seconds_ = 0.0;
    int written_ = 0;
    std::thread thread_;     // last: starts once the members above exist
};

}  // namespace phongcl
