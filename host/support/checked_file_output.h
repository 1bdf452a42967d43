// The file OpenImageIO writes an image or a G-buffer through, holding on to the first failed
// write (a full disk, a file size limit) for the writer to report once the library is done.
//
// OpenImageIO's writers do not all report a failed write: its PNG writer went on and reported
// success with an empty file on a full disk, and libjpeg's default handler ends the process
// (exit 1) with its own message and the temporary left behind. Through this proxy every write
// looks whole to the library, which finishes normally, and the writer asks finish() after.
#pragma once

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cstdint>
#include <cstdio>
#include <memory>

namespace phongcl {

class CheckedFileOutput final : public OIIO::Filesystem::IOFile {
public:
    // Takes `stream`, open for writing, and closes it.
    explicit CheckedFileOutput(FILE* stream);
    ~CheckedFileOutput() override;
    CheckedFileOutput(const CheckedFileOutput&) = delete;
    CheckedFileOutput& operator=(const CheckedFileOutput&) = delete;

    // A seek flushes the stream's buffer, so a full disk may show there first: noted like a
    // failed write, and its answer passed on (no answer would let a seeking writer go on).
    bool seek(int64_t offset) override;
    // Not "file": OpenImageIO's JPEG writer takes the FILE* out of a "file" proxy and hands it
    // to libjpeg, whose writes would then bypass these checks.
    const char* proxytype() const override { return "checked file"; }
    size_t write(const void* buf, size_t size) override;
    size_t pwrite(const void* buf, size_t size, int64_t offset) override;

    // The errno of the first failed write so far, or 0.
    int failure() const { return failure_; }

    // Flushes and closes the file: the errno of the first write, flush or close that failed,
    // or 0 when every byte the library wrote is in the file.
    int finish();

private:
    void note(bool failed);

    FILE* stream_;
    int failure_ = 0;
};

class StagedFile;

// Points `out` at `file`'s temporary through a CheckedFileOutput, before `out` opens it: the
// proxy, or nullptr for the few formats that take none (SGI, ICO, FITS, RLA, HEIF, zfile).
// A temporary that cannot be opened fails `file`. The proxy must outlive `out`'s close().
std::unique_ptr<CheckedFileOutput> write_through_checked_file(OIIO::ImageOutput& out, StagedFile& file);

}  // namespace phongcl
