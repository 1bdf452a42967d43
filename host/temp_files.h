// Temporary files a write has in flight, removed if SIGINT or SIGTERM ends the program first.
//
// Images and G-buffers are written to a temporary sibling and renamed into place, so the
// target is never half-written; an interrupt used to leave the temporary behind. The CLI
// installs the handler once; every writer registers its temporary for as long as it exists.
#pragma once

#include <filesystem>

namespace phongcl {

// SIGINT and SIGTERM remove every registered temporary and exit 128 + the signal's number
// (130, 143), as a shell reports a program killed by it; the earlier target stays intact.
void install_interrupt_cleanup();

// While one lives, a first SIGINT or SIGTERM does not end the program: it is recorded for
// signal() to report, so a loop of many outputs (a sequence's frames) can stop between two of
// them with every file it wrote whole. A second signal ends the program as above.
class DeferredInterrupt {
public:
    DeferredInterrupt();
    ~DeferredInterrupt();
    DeferredInterrupt(const DeferredInterrupt&) = delete;
    DeferredInterrupt& operator=(const DeferredInterrupt&) = delete;

    // The signal received since construction, or 0.
    int signal() const;
};

// Registers `path` for removal on an interrupt while this object lives.
class InFlightTemporary {
public:
    explicit InFlightTemporary(const std::filesystem::path& path);
    ~InFlightTemporary();
    InFlightTemporary(const InFlightTemporary&) = delete;
    InFlightTemporary& operator=(const InFlightTemporary&) = delete;

private:
    int slot_ = -1;
};

}  // namespace phongcl
