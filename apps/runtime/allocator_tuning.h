#pragma once
// Memory-allocator set-up of the plensim processes (docs/performance.md, "Page faults").
//
// A run touches tens of MB of fresh heap (frame planes, the functional cache, the DDR and BRAM
// stores). On virtual machines a 4 KiB page fault can cost ~10 us, so a frame could spend more
// time faulting pages in than simulating. tune_allocator() makes glibc's allocator keep freed
// memory for reuse and backs the heap with transparent huge pages (one fault per 2 MiB).
namespace plensim::runtime {

// Call first thing in main(), before any large allocation. Setting the environment variable
// PLENSIM_DEFAULT_ALLOCATOR (to anything) leaves the allocator as glibc sets it up.
void tune_allocator();

}  // namespace plensim::runtime
