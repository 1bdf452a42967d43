// Temporary files a write has in flight, removed if SIGINT or SIGTERM ends the program first.
//
// Images and G-buffers are written to a temporary sibling and renamed into place, so the
// target is never half-written; an interrupt used to leave the temporary behind. The CLI
// installs the handler once; every writer registers its temporary for as long as it exists.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace phongcl {

// SIGINT and SIGTERM remove every registered temporary and exit 128 + the signal's number
// (130, 143), as a shell reports a program killed by it; the earlier target stays intact.
void install_interrupt_cleanup();

// While one lives, a first SIGINT or SIGTERM does not end the program: it is recorded for
// signal() to report, so a loop of many outputs (a sequence's frames) can stop between two of
// them with every file it wrote whole. A second signal ends the program as above. With
// `defer_sigterm` false only SIGINT waits: SIGTERM ends the program at once, for a process
// whose sender kills it soon after (mpirun sends SIGTERM to its ranks, then SIGKILL a second
// later, which no handler sees and which would leave the temporary in flight).
class DeferredInterrupt {
public:
    explicit DeferredInterrupt(bool defer_sigterm = true);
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

// A file written under a temporary name in its target's folder and renamed onto the target by
// commit_staged(); removed when it goes out of scope uncommitted. The temporary is created at
// once, exclusively, so a target that cannot be written fails here with the system's reason.
// Its name is short whatever the target's (`.phongcl-PID-N.tmp` and `extension`): a target
// near NAME_MAX (255 bytes) would otherwise push a name derived from it past the limit.
class StagedFile {
public:
    // `failure` starts every message (`cannot write`, `cannot write the G-buffer`); `extension`
    // (".png"), if any, ends the temporary's name, for writers that choose the format by it.
    // Throws InputError naming the target and the reason.
    StagedFile(std::filesystem::path target, std::string failure, const std::string& extension = "");
    ~StagedFile();
    StagedFile(const StagedFile&) = delete;
    StagedFile& operator=(const StagedFile&) = delete;

    const std::filesystem::path& target() const { return target_; }
    const std::filesystem::path& temporary() const { return temporary_; }

    // Throws InputError naming the target, `failure` and `reason`, with the temporary's name,
    // where `reason` holds it, replaced by the target's (the user asked for the target), and
    // the temporary removed.
    [[noreturn]] void fail(std::string reason);

private:
    friend void commit_staged(const std::vector<StagedFile*>& files);

    std::filesystem::path target_;
    std::string failure_;
    std::filesystem::path temporary_;
    bool committed_ = false;
    std::optional<InFlightTemporary> in_flight_;
};

// Renames each written temporary onto its target: all of them, or none when one fails. A
// target that is a folder, or whose name is too long for its folder, is found before any
// rename; a rename that fails anyway puts back the earlier files the ones before it replaced
// (or removes them where there were none, or no link could keep them), so no run leaves half
// its outputs. SIGINT and SIGTERM wait until the renames are done or undone. Throws
// InputError naming the target that failed and the system's reason.
void commit_staged(const std::vector<StagedFile*>& files);

// The system's words for `error_number` (strerror: "No space left on device"), or "" for 0.
std::string system_reason(int error_number);

}  // namespace phongcl
