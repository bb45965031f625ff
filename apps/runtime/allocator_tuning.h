#pragma once
// Memory-allocator set-up of the plensim processes (docs/performance.md, "Page faults").
//
// A run touches tens of MB of fresh heap (frame planes, the functional cache, the DDR and BRAM
// stores). On virtual machines a 4 KiB page fault can cost ~10 us, so one frame spends more time
// faulting pages in than simulating. glibc's allocator can ask for transparent huge pages
// (one fault per 2 MiB) and keep freed memory for reuse, but only through GLIBC_TUNABLES, which
// it reads at process start. So the process re-executes itself once with those tunables added.
namespace plensim::runtime {

// Name of the environment variable that marks a tuned process; setting it (to anything) before
// starting plensim also turns the re-execution off.
inline constexpr const char* kAllocatorTunedVariable = "PLENSIM_ALLOCATOR_TUNED";

// Re-executes the running program (/proc/self/exe, same argv) with the tunables unless this process
// is already tuned or opted out. Returns only if no re-execution happened (or it failed, in which
// case the program simply runs with the default allocator).
void reexec_with_tuned_allocator(char** argv);

}  // namespace plensim::runtime
