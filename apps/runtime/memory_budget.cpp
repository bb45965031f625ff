#include "apps/runtime/memory_budget.h"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

namespace plensim::runtime {
namespace {

constexpr std::uint64_t kKiB = 1024;

// The value of "Key:   123 kB" in a /proc file, in bytes.
std::optional<std::uint64_t> proc_kib_field(const std::string& file, const std::string& key) {
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind(key + ":", 0) != 0) continue;
        std::istringstream fields(line.substr(key.size() + 1));
        std::uint64_t kib = 0;
        if (fields >> kib) return kib * kKiB;
    }
    return std::nullopt;
}

// One number in a cgroup file ("max" means no limit).
std::optional<std::uint64_t> cgroup_number(const std::string& file) {
    std::ifstream in(file);
    std::string text;
    if (!(in >> text) || text == "max") return std::nullopt;
    try {
        return std::stoull(text);
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

// The memory cgroup limit files of this process, cgroup v2 ("0::/path" in /proc/self/cgroup)
// and v1 ("N:memory:/path"), each as (limit file, usage file). Inside a container the path may
// not exist under the mount, whose root is then the container's own cgroup.
std::vector<std::pair<std::string, std::string>> memory_cgroup_files() {
    std::vector<std::pair<std::string, std::string>> files;
    std::ifstream in("/proc/self/cgroup");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("0::", 0) == 0) {
            for (const std::string& dir : {"/sys/fs/cgroup" + line.substr(3), std::string("/sys/fs/cgroup")})
                files.emplace_back(dir + "/memory.max", dir + "/memory.current");
        } else if (const auto at = line.find(":memory:"); at != std::string::npos) {
            for (const std::string& dir : {"/sys/fs/cgroup/memory" + line.substr(at + 8), std::string("/sys/fs/cgroup/memory")})
                files.emplace_back(dir + "/memory.limit_in_bytes", dir + "/memory.usage_in_bytes");
        }
    }
    return files;
}

}  // namespace

std::optional<std::uint64_t> available_memory_bytes() {
    std::optional<std::uint64_t> best;
    auto limit_to = [&](std::uint64_t bytes) { best = best ? std::min(*best, bytes) : bytes; };

    const auto available = proc_kib_field("/proc/meminfo", "MemAvailable");
    if (available) limit_to(*available + proc_kib_field("/proc/meminfo", "SwapFree").value_or(0));

    for (const auto& [limit_file, usage_file] : memory_cgroup_files())
        if (const auto limit = cgroup_number(limit_file)) {
            // v1 writes "no limit" as a number near 2^63, which the min below makes harmless.
            const std::uint64_t usage = cgroup_number(usage_file).value_or(0);
            limit_to(*limit > usage ? *limit - usage : 0);
            break;
        }

    rlimit as{};
    if (::getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) {
        const std::uint64_t used = proc_kib_field("/proc/self/status", "VmSize").value_or(0);
        const auto cap = static_cast<std::uint64_t>(as.rlim_cur);
        limit_to(cap > used ? cap - used : 0);
    }
    return best;
}

std::string memory_size_text(std::uint64_t bytes) {
    const double mib = static_cast<double>(bytes) / (kKiB * kKiB);
    char text[32];
    if (mib >= 1024.0) std::snprintf(text, sizeof text, "%.1f GiB", mib / 1024.0);
    else if (mib >= 1.0) std::snprintf(text, sizeof text, "%.0f MiB", mib);
    else if (bytes >= kKiB) std::snprintf(text, sizeof text, "%.0f kiB", static_cast<double>(bytes) / kKiB);
    else std::snprintf(text, sizeof text, "%llu byte%s", static_cast<unsigned long long>(bytes), bytes == 1 ? "" : "s");   // not "0 kiB"
    return text;
}

}  // namespace plensim::runtime
