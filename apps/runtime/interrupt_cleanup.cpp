#include "apps/runtime/interrupt_cleanup.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstring>

namespace plensim::runtime {
namespace {

// SIGXFSZ: a write past the file size limit.
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGXFSZ};
constexpr std::size_t kSlots = 64;
constexpr std::size_t kPathBytes = 4096;

struct Slot {
    volatile std::sig_atomic_t kind = 0;   // 0 free, 1 file, 2 empty directory; set after `path`
    char path[kPathBytes] = {};
};
std::array<Slot, kSlots> g_slots;   // see the header: one of the two globals
// Set by the first handler to run. A signal may come twice (coreutils' timeout sends it to the
// process and to its group) and the second to another thread while the first handler cleans: that
// one returns and lets the first finish. (With SA_RESETHAND the second took the default action
// and ended the process before the files were removed.)
std::atomic_flag g_cleaning = ATOMIC_FLAG_INIT;

extern "C" void remove_on_signal(int sig) {
    if (g_cleaning.test_and_set()) return;
    // Files first, then directories in registration order (a command registers the deepest first).
    for (Slot& s : g_slots)
        if (s.kind == 1) (void)::unlink(s.path);
    for (Slot& s : g_slots)
        if (s.kind == 2) (void)::rmdir(s.path);
    if (sig == SIGXFSZ) {   // unlike Ctrl-C, nobody asked for this end: say what it was (write(2) is signal-safe)
        static constexpr char kMessage[] =
            "plensim: error: a file reached the file size limit (ulimit -f); the command's partial files are removed\n";
        (void)!::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    }
    struct sigaction default_action {};
    default_action.sa_handler = SIG_DFL;
    sigemptyset(&default_action.sa_mask);
    (void)sigaction(sig, &default_action, nullptr);
    std::raise(sig);
}

}  // namespace

sigset_t interrupt_cleanup_signals() {
    sigset_t set;
    sigemptyset(&set);
    for (const int sig : kSignals) sigaddset(&set, sig);
    return set;
}

void install_interrupt_cleanup() {
    // A signal the process was started with ignored stays ignored (nohup's SIGHUP, SIGINT of a
    // background job, a SIGXFSZ ignored so that the write fails instead, which the commands report
    // as an error).
    for (int sig : kSignals) {
        struct sigaction inherited {};
        if (sigaction(sig, nullptr, &inherited) == 0 && inherited.sa_handler == SIG_IGN) continue;
        struct sigaction action {};
        action.sa_handler = remove_on_signal;
        sigemptyset(&action.sa_mask);
        for (int blocked : kSignals) sigaddset(&action.sa_mask, blocked);   // one cleanup at a time
        action.sa_flags = 0;   // installed until the process ends: see g_cleaning
        (void)sigaction(sig, &action, nullptr);
    }
}

void forget_inherited_cleanup() {
    for (Slot& s : g_slots) s.kind = 0;
}

RemovedOnInterrupt::RemovedOnInterrupt(const std::string& path, Kind kind) {
    if (path.empty() || path.size() >= kPathBytes) return;
    for (std::size_t i = 0; i < kSlots; ++i) {
        Slot& s = g_slots[i];
        if (s.kind != 0) continue;
        std::memcpy(s.path, path.c_str(), path.size() + 1);
        s.kind = kind == Kind::file ? 1 : 2;
        slot_ = static_cast<int>(i);
        return;
    }
}

RemovedOnInterrupt::~RemovedOnInterrupt() {
    if (slot_ >= 0) g_slots[static_cast<std::size_t>(slot_)].kind = 0;
}

}  // namespace plensim::runtime
