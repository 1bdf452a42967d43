// Stage 5, the image: writer threads and a bounded hand-over.
#include "image/background_image_writer.h"

#include <algorithm>
#include <chrono>
#include <utility>

namespace phongcl {

BackgroundImageWriter::BackgroundImageWriter(bool hdr, int threads, PngCompression png)
    : hdr_(hdr), threads_(std::max(1, threads)), png_(png) {
    for (int i = 0; i < threads_; ++i) writers_.emplace_back([this] { run(); });
}

BackgroundImageWriter::~BackgroundImageWriter() {
    {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [this] { return in_flight_ == 0; });
        stopping_ = true;
    }
    changed_.notify_all();
    for (std::thread& writer : writers_) writer.join();
}

void BackgroundImageWriter::rethrow(std::unique_lock<std::mutex>& lock) {
    if (!error_) return;
    std::exception_ptr error = std::exchange(error_, nullptr);
    lock.unlock();
    std::rethrow_exception(error);
}

void BackgroundImageWriter::submit(const std::filesystem::path& path, ShadedImage& image) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return in_flight_ < threads_; });
    rethrow(lock);
    queue_.push_back(Job{path, std::move(image)});
    ++in_flight_;
    image = ShadedImage{};
    if (!spare_.empty()) {
        image = std::move(spare_.back());
        spare_.pop_back();
    }
    lock.unlock();
    changed_.notify_all();
}

void BackgroundImageWriter::finish() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return in_flight_ == 0; });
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
        changed_.wait(lock, [this] { return !queue_.empty() || stopping_; });
        if (queue_.empty()) return;
        Job job = std::move(queue_.front());
        queue_.pop_front();
        lock.unlock();
        const auto start = std::chrono::steady_clock::now();
        std::exception_ptr error;
        try {
            write_image(job.path, job.image, hdr_, png_);
        } catch (...) {
            error = std::current_exception();
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        lock.lock();
        --in_flight_;
        write_seconds_ += seconds;
        if (!error) ++written_;
        else if (!error_) error_ = error;
        spare_.push_back(std::move(job.image));
        changed_.notify_all();
    }
}

}  // namespace phongcl
