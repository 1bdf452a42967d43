// The file OpenImageIO writes through, keeping its first failed write; see checked_file_output.h.
#include "support/checked_file_output.h"

#include "temp_files.h"

#include <cerrno>

namespace phongcl {

CheckedFileOutput::CheckedFileOutput(FILE* stream) : IOFile(stream, Write), stream_(stream) {}

CheckedFileOutput::~CheckedFileOutput() {
    if (stream_) std::fclose(stream_);
    m_file = nullptr;  // IOFile's own close() must not see the closed stream
}

void CheckedFileOutput::note(bool failed) {
    if (failed && failure_ == 0) failure_ = errno ? errno : EIO;
}

bool CheckedFileOutput::seek(int64_t offset) {
    errno = 0;
    const bool moved = IOFile::seek(offset);
    note(!moved);
    return moved;
}

size_t CheckedFileOutput::write(const void* buf, size_t size) {
    // After a failure nothing more is written: the file is discarded anyway.
    if (failure_ == 0) {
        errno = 0;
        note(IOFile::write(buf, size) != size);
    }
    return size;
}

size_t CheckedFileOutput::pwrite(const void* buf, size_t size, int64_t offset) {
    if (failure_ == 0) {
        errno = 0;
        note(IOFile::pwrite(buf, size, offset) != size);
    }
    return size;
}

int CheckedFileOutput::finish() {
    if (!stream_) return failure_;
    errno = 0;
    note(std::fflush(stream_) != 0);
    errno = 0;
    const bool close_failed = std::fclose(stream_) != 0;
    stream_ = nullptr;
    m_file = nullptr;
    note(close_failed);
    return failure_;
}

std::unique_ptr<CheckedFileOutput> write_through_checked_file(OIIO::ImageOutput& out, StagedFile& file) {
    if (!out.supports("ioproxy")) return nullptr;
    errno = 0;
    FILE* stream = std::fopen(file.temporary().c_str(), "wb");
    if (!stream) file.fail(system_reason(errno));
    auto proxy = std::make_unique<CheckedFileOutput>(stream);
    if (!out.set_ioproxy(proxy.get())) file.fail("cannot open: " + out.geterror());
    return proxy;
}

}  // namespace phongcl
