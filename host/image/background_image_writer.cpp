// Stage 5, the image: one writer thread and a one-image hand-over.
#include "image/background_image_writer.h"

#include "image/image_io.h"

#include <chrono>
#include <utility>

namespace phongcl {

BackgroundImageWriter::BackgroundImageWriter(bool hdr) : hdr_(hdr), thread_([this] { run(); }) {}

BackgroundImageWriter::~BackgroundImageWriter() {
    {
        std::unique_lock<std::mutex> lock(mutex_);
        wait_idle(lock);
        stopping_ = true;
    }
    changed_.notify_all();
    thread_.join();
}

void BackgroundImageWriter::wait_idle(std::unique_lock<std::mutex>& lock) {
    changed_.wait(lock, [this] { return !pending_ && !writing_; });
}

void BackgroundImageWriter::rethrow(std::unique_lock<std::mutex>& lock) {
    if (!error_) return;
    std::exception_ptr error = std::exchange(error_, nullptr);
    lock.unlock();
    std::rethrow_exception(error);
}

void BackgroundImageWriter::submit(const std::filesystem::path& path, ShadedImage& image) {
    std::unique_lock<std::mutex> lock(mutex_);
    wait_idle(lock);
    rethrow(lock);
    std::swap(next_, image);
    next_path_ = path;
    pending_ = true;
    lock.unlock();
    changed_.notify_all();
}

void BackgroundImageWriter::finish() {
    std::unique_lock<std::mutex> lock(mutex_);
    wait_idle(lock);
    rethrow(lock);
}

double BackgroundImageWriter::write_seconds() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return write_seconds_;
}

int BackgroundImageWriter::images_written() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return written_;
}

void BackgroundImageWriter::run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        changed_.wait(lock, [this] { return pending_ || stopping_; });
        if (!pending_) return;
        pending_ = false;
        writing_ = true;
        lock.unlock();
        // next_ is this thread's alone until writing_ is cleared: submit() waits for that.
        const auto start = std::chrono::steady_clock::now();
        std::exception_ptr error;
        try {
            write_image(next_path_, next_, hdr_, PngCompression::fastest);
        } catch (...) {
            error = std::current_exception();
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        lock.lock();
        writing_ = false;
        write_seconds_ += seconds;
        if (error) error_ = error;
        else ++written_;
        changed_.notify_all();
    }
}

}  // namespace phongcl
