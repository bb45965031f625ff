#include "apps/runtime/allocator_tuning.h"

#include <unistd.h>

#include <cstdlib>
#include <string>

namespace plensim::runtime {
namespace {

// hugetlb=1: madvise(MADV_HUGEPAGE) on the heap and on mmapped chunks (THP "madvise" mode, the
// Debian default). mmap_threshold/trim_threshold: every block from the heap, freed memory kept, so a
// process reuses pages it has already faulted in. top_pad: the heap grows in 64 MiB steps, whole
// huge pages. Keys the user already set are left as they are.
constexpr const char* kTunables[][2] = {
    {"glibc.malloc.hugetlb", "1"},
    {"glibc.malloc.mmap_threshold", "4294967296"},
    {"glibc.malloc.trim_threshold", "4294967296"},
    {"glibc.malloc.top_pad", "67108864"},
};

}  // namespace

void reexec_with_tuned_allocator(char** argv) {
    if (std::getenv(kAllocatorTunedVariable) != nullptr) return;
    if (::setenv(kAllocatorTunedVariable, "1", 1) != 0) return;
    const char* existing = std::getenv("GLIBC_TUNABLES");
    std::string tunables = existing ? existing : "";
    for (const auto& [key, value] : kTunables) {
        if (tunables.find(std::string(key) + "=") != std::string::npos) continue;
        if (!tunables.empty()) tunables += ':';
        tunables += std::string(key) + "=" + value;
    }
    if (::setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0) return;
    ::execv("/proc/self/exe", argv);
    // exec failed (no /proc, ...): carry on untuned; the variable stays set so children do not retry.
}

}  // namespace plensim::runtime
