// Temporary files a write has in flight, removed if SIGINT or SIGTERM ends the program first.
#include "temp_files.h"

#include "errors.h"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace phongcl {

namespace {

constexpr int kSlots = 16;
constexpr std::size_t kMaxPath = 4096;

// Fixed storage the handler can read without allocating: a slot's path is valid while its
// state is kReady.
enum : int { kFree = 0, kClaimed = 1, kReady = 2 };
std::atomic<int> slot_state[kSlots];
char slot_path[kSlots][kMaxPath];

// Set while a DeferredInterrupt lives; then the first signal is kept in deferred_signal
// (SIGTERM only while deferring_sigterm is set too).
std::atomic<bool> deferring{false};
std::atomic<bool> deferring_sigterm{false};
std::atomic<int> deferred_signal{0};
// Set while commit_staged renames a run's outputs into place: a signal then waits in
// signal_in_commit until they are all in place or all back, so no run leaves half of them.
std::atomic<bool> committing{false};
std::atomic<int> signal_in_commit{0};

extern "C" void remove_temporaries_and_exit(int signal_number) {
    int none = 0;
    const bool deferred = deferring.load() && (signal_number != SIGTERM || deferring_sigterm.load());
    if (deferred && deferred_signal.compare_exchange_strong(none, signal_number)) return;
    if (committing.load()) {
        signal_in_commit.compare_exchange_strong(none, signal_number);
        return;  // whichever thread took it: the committing one acts on it when done
    }
    for (int i = 0; i < kSlots; ++i)
        if (slot_state[i].load() == kReady) ::unlink(slot_path[i]);  // async-signal-safe
    ::_exit(128 + signal_number);
}

// Holds SIGINT and SIGTERM back for as long as it lives, then acts on one that came.
struct HeldSignals {
    HeldSignals() {
        signal_in_commit.store(0);
        committing.store(true);
    }
    ~HeldSignals() {
        committing.store(false);
        if (const int held = signal_in_commit.exchange(0)) remove_temporaries_and_exit(held);
    }
    HeldSignals(const HeldSignals&) = delete;
    HeldSignals& operator=(const HeldSignals&) = delete;
};

// A name in `target`'s folder that no other writer, in this process or another, picks.
std::filesystem::path temporary_beside(const std::filesystem::path& target, const std::string& extension) {
    static std::atomic<unsigned> counter{0};
    return target.parent_path() / (".phongcl-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) +
                                   ".tmp" + extension);
}

}  // namespace

void install_interrupt_cleanup() {
    struct sigaction action {};
    action.sa_handler = remove_temporaries_and_exit;
    sigemptyset(&action.sa_mask);
    // A deferred signal returns to the program: its reads and writes resume rather than fail.
    action.sa_flags = SA_RESTART;
    ::sigaction(SIGINT, &action, nullptr);
    ::sigaction(SIGTERM, &action, nullptr);
}

DeferredInterrupt::DeferredInterrupt(bool defer_sigterm) {
    deferred_signal.store(0);
    deferring_sigterm.store(defer_sigterm);
    deferring.store(true);
}

DeferredInterrupt::~DeferredInterrupt() { deferring.store(false); }

int DeferredInterrupt::signal() const { return deferred_signal.load(); }

InFlightTemporary::InFlightTemporary(const std::filesystem::path& path) {
    const std::string text = path.string();
    if (text.size() >= kMaxPath) return;  // too long to register: the write still works
    for (int i = 0; i < kSlots; ++i) {
        int expected = kFree;
        if (slot_state[i].compare_exchange_strong(expected, kClaimed)) {
            std::memcpy(slot_path[i], text.c_str(), text.size() + 1);
            slot_state[i].store(kReady);
            slot_ = i;
            return;
        }
    }
}

InFlightTemporary::~InFlightTemporary() {
    if (slot_ >= 0) slot_state[slot_].store(kFree);
}

std::string system_reason(int error_number) { return error_number ? std::strerror(error_number) : ""; }

StagedFile::StagedFile(std::filesystem::path target, std::string failure, const std::string& extension)
    : target_(std::move(target)), failure_(std::move(failure)) {
    // Created here rather than by the writer's library, whose messages often drop errno
    // ("Could not open file"); O_EXCL: never a file someone else has open. Another process
    // may hold the same name (ranks on other hosts, or in other PID namespaces, writing to one
    // shared folder): the next name is tried.
    for (int attempt = 0;; ++attempt) {
        temporary_ = temporary_beside(target_, extension);
        const int fd = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) {
            ::close(fd);
            break;
        }
        const int error = errno;
        if (error == EEXIST && attempt < 100) continue;
        committed_ = true;  // nothing of ours to remove
        throw InputError(target_.string(), "", failure_ + ": " + system_reason(error));
    }
    // Registered only once it is ours: the interrupt handler removes what is registered.
    in_flight_.emplace(temporary_);
}

StagedFile::~StagedFile() {
    if (!committed_) ::unlink(temporary_.c_str());
}

void StagedFile::fail(std::string reason) {
    const std::string temporary = temporary_.string();
    for (std::size_t at; (at = reason.find(temporary)) != std::string::npos;)
        reason.replace(at, temporary.size(), target_.string());
    if (!committed_) ::unlink(temporary_.c_str());
    committed_ = true;
    throw InputError(target_.string(), "", failure_ + ": " + reason);
}

void commit_staged(const std::vector<StagedFile*>& files) {
    // What a rename would fail on is found first, when it costs no output already in place:
    // a target that is a folder (EISDIR; lstat, since a symbolic link is replaced by the
    // rename, wherever it points), or a name longer than its folder takes (the temporary's is
    // short whatever the target's).
    for (StagedFile* file : files) {
        struct stat info {};
        if (::lstat(file->target_.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) file->fail("it is a directory");
        const std::filesystem::path folder = file->target_.has_parent_path() ? file->target_.parent_path() : ".";
        const long name_max = ::pathconf(folder.c_str(), _PC_NAME_MAX);
        const std::size_t length = file->target_.filename().string().size();
        if (name_max > 0 && length > std::size_t(name_max))
            file->fail(system_reason(ENAMETOOLONG) + " (its name has " + std::to_string(length) +
                       " bytes, its folder takes at most " + std::to_string(name_max) + ")");
    }
    const HeldSignals held;
    // Each target's earlier file is kept under a second name (a hard link) until every rename
    // is done, so that a rename failing after others put the earlier files back. Where the
    // file system makes no link, a rollback can only remove what this run put there.
    std::vector<std::filesystem::path> earlier(files.size());
    for (std::size_t i = 0; i < files.size(); ++i) {
        struct stat info {};
        if (::lstat(files[i]->target_.c_str(), &info) != 0) continue;
        const std::filesystem::path kept = temporary_beside(files[i]->target_, ".old");
        if (::link(files[i]->target_.c_str(), kept.c_str()) == 0) earlier[i] = kept;
    }
    auto drop_earlier = [&](std::size_t from) {
        for (std::size_t j = from; j < files.size(); ++j)
            if (!earlier[j].empty()) ::unlink(earlier[j].c_str());
    };
    for (std::size_t i = 0; i < files.size(); ++i) {
        StagedFile& file = *files[i];
        if (::rename(file.temporary_.c_str(), file.target_.c_str()) == 0) {
            file.committed_ = true;
            continue;
        }
        const int error = errno;
        std::string undone;
        for (std::size_t j = 0; j < i; ++j) {
            const bool restored = !earlier[j].empty() && ::rename(earlier[j].c_str(), files[j]->target_.c_str()) == 0;
            if (restored) earlier[j].clear();
            else ::unlink(files[j]->target_.c_str());
            undone += (undone.empty() ? "" : ", ") + files[j]->target_.string() +
                      (restored ? " back as it was" : " removed again");
        }
        drop_earlier(0);
        file.fail("cannot rename the finished file into place: " + system_reason(error) +
                  (undone.empty() ? "" : " (written with it: " + undone + ")"));
    }
    drop_earlier(0);
}

}  // namespace phongcl
