#include "apps/runtime/allocator_tuning.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdlib>

namespace plensim::runtime {
namespace {

constexpr std::size_t kMiB = std::size_t{1} << 20;
constexpr std::size_t kHugePage = 2 * kMiB;
// Blocks up to glibc's largest mmap threshold (32 MiB on 64-bit) come from the heap.
constexpr int kMmapThreshold = 32 * static_cast<int>(kMiB);
// Heap reserved up front: address space only, pages are faulted in when first used.
constexpr std::size_t kHeapBlock = 24 * kMiB;
constexpr std::size_t kHeapBlocks = 16;   // 384 MiB

}  // namespace

void tune_allocator() {
#if defined(__SANITIZE_ADDRESS__)
    return;   // the sanitizer's allocator replaces glibc's: nothing to tune
#endif
    if (std::getenv("PLENSIM_DEFAULT_ALLOCATOR") != nullptr) return;
    // Keep freed memory (no trimming of the heap top), grow the heap in large steps.
    ::mallopt(M_MMAP_THRESHOLD, kMmapThreshold);
    ::mallopt(M_TRIM_THRESHOLD, 1 << 30);
    ::mallopt(M_TOP_PAD, static_cast<int>(64 * kMiB));
    // Grow the heap once (the blocks coalesce into the free top when released, and stay), then ask
    // for huge pages on it. THP in "madvise" mode (the Debian default) backs only advised ranges;
    // with "never" the advice is ignored and nothing is lost.
    std::array<void*, kHeapBlocks> blocks{};
    for (void*& b : blocks) b = std::malloc(kHeapBlock);
    const auto first = reinterpret_cast<std::uintptr_t>(blocks.front());
    for (void* b : blocks) std::free(b);
    if (first == 0) return;
    const std::uintptr_t begin = (first + kHugePage - 1) & ~(kHugePage - 1);
    const auto end = reinterpret_cast<std::uintptr_t>(::sbrk(0)) & ~(kHugePage - 1);
    if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

}  // namespace plensim::runtime
