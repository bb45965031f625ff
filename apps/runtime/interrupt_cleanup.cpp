#include "apps/runtime/interrupt_cleanup.h"

#include <unistd.h>

#include <array>
#include <csignal>
#include <cstring>

namespace plensim::runtime {
namespace {

constexpr std::size_t kSlots = 64;
constexpr std::size_t kPathBytes = 4096;

struct Slot {
    volatile std::sig_atomic_t kind = 0;   // 0 free, 1 file, 2 empty directory; set after `path`
    char path[kPathBytes] = {};
};
std::array<Slot, kSlots> g_slots;   // the only global: see the header

extern "C" void remove_on_signal(int sig) {
    // Files first, then directories in registration order (a command registers the deepest first).
    for (Slot& s : g_slots)
        if (s.kind == 1) (void)::unlink(s.path);
    for (Slot& s : g_slots)
        if (s.kind == 2) (void)::rmdir(s.path);
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}

}  // namespace

void install_interrupt_cleanup() {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction action {};
        action.sa_handler = remove_on_signal;
        sigemptyset(&action.sa_mask);
        for (int blocked : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&action.sa_mask, blocked);   // one cleanup at a time
        action.sa_flags = SA_RESETHAND;
        (void)sigaction(sig, &action, nullptr);
    }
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
