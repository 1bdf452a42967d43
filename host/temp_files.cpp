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

// Set while a DeferredInterrupt lives; then the first signal is kept in deferred_signal.
std::atomic<bool> deferring{false};
std::atomic<int> deferred_signal{0};

extern "C" void remove_temporaries_and_exit(int signal_number) {
    int none = 0;
    if (deferring.load() && deferred_signal.compare_exchange_strong(none, signal_number)) return;
    for (int i = 0; i < kSlots; ++i)
        if (slot_state[i].load() == kReady) ::unlink(slot_path[i]);  // async-signal-safe
    ::_exit(128 + signal_number);
}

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

DeferredInterrupt::DeferredInterrupt() {
    deferred_signal.store(0);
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
    : target_(std::move(target)), failure_(std::move(failure)), temporary_(temporary_beside(target_, extension)),
      in_flight_(temporary_) {
    // Created here rather than by the writer's library, whose messages often drop errno
    // ("Could not open file"); O_EXCL: never a file someone else has open.
    const int fd = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        const int error = errno;
        committed_ = true;  // nothing of ours to remove
        throw InputError(target_.string(), "", failure_ + ": " + system_reason(error));
    }
    ::close(fd);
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
    // rename() onto a folder fails (EISDIR): found first, it costs no output already in place.
    // lstat: a symbolic link is replaced by the rename, wherever it points.
    for (StagedFile* file : files) {
        struct stat info {};
        if (::lstat(file->target_.c_str(), &info) == 0 && S_ISDIR(info.st_mode))
            file->fail("it is a directory");
    }
    for (std::size_t i = 0; i < files.size(); ++i) {
        StagedFile& file = *files[i];
        if (::rename(file.temporary_.c_str(), file.target_.c_str()) == 0) {
            file.committed_ = true;
            continue;
        }
        const int error = errno;
        std::string removed;
        for (std::size_t j = 0; j < i; ++j) {
            ::unlink(files[j]->target_.c_str());
            removed += (removed.empty() ? "" : ", ") + files[j]->target_.string();
        }
        file.fail("cannot rename the finished file into place: " + system_reason(error) +
                  (removed.empty() ? "" : " (" + removed + ", written with it, removed again)"));
    }
}

}  // namespace phongcl
