// Temporary files a write has in flight, removed if SIGINT or SIGTERM ends the program first.
#include "temp_files.h"

#include <atomic>
#include <csignal>
#include <cstring>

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

}  // namespace phongcl
