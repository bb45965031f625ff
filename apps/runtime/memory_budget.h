#pragma once
// How much more memory this process may take before the system stops it: the kernel's OOM killer
// (RAM and swap), a cgroup v2 limit (containers, batch jobs) or an address-space limit (ulimit -v).
// Commands whose memory grows with a number the user types (the frame size of a scene) check
// their need against it up front, so a frame too large is a one-line error, not a process killed
// after minutes of work.
#include <cstdint>
#include <optional>
#include <string>

namespace plensim::runtime {

// The smallest of: MemAvailable + SwapFree (/proc/meminfo), the memory cgroup's limit less its
// usage (v2 memory.max, v1 memory.limit_in_bytes), and RLIMIT_AS less the process's VmSize.
// nullopt when none can be read.
std::optional<std::uint64_t> available_memory_bytes();

// "1.3 GiB", "250 MiB", "977 kiB": a size for messages.
std::string memory_size_text(std::uint64_t bytes);

}  // namespace plensim::runtime
