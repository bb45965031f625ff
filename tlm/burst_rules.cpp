#include "tlm/burst_rules.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace plensim::axi {

bool crosses_boundary(std::uint64_t addr, std::uint64_t bytes, std::uint64_t boundary_bytes) {
  if (bytes == 0) return false;
  return addr / boundary_bytes != (addr + bytes - 1) / boundary_bytes;
}

std::uint32_t beats_touched(std::uint64_t addr, std::uint64_t bytes, unsigned beat_bytes) {
  if (bytes == 0) return 0;
  const std::uint64_t first = addr / beat_bytes;
  const std::uint64_t last = (addr + bytes - 1) / beat_bytes;
  return static_cast<std::uint32_t>(last - first + 1);
}

std::vector<burst> split_pl_request(std::uint64_t addr, std::uint64_t bytes, unsigned beat_bytes,
                                    unsigned max_beats, std::uint64_t boundary_bytes) {
  if (beat_bytes == 0 || max_beats == 0 || boundary_bytes == 0)
    throw std::invalid_argument("split_pl_request: zero beat size, burst limit or boundary");
  if (bytes > std::numeric_limits<std::uint64_t>::max() - addr)
    throw std::invalid_argument("split_pl_request: the request wraps past the end of the 64-bit address space");
  // Limits past the top of the address space stand for "no limit" (a + left is below it).
  const auto saturating_add = [](std::uint64_t x, std::uint64_t y) {
    return y > std::numeric_limits<std::uint64_t>::max() - x ? std::numeric_limits<std::uint64_t>::max() : x + y;
  };
  std::vector<burst> out;
  std::uint64_t a = addr;
  std::uint64_t left = bytes;
  while (left > 0) {
    const std::uint64_t aligned = a - a % beat_bytes;  // beats are beat-size aligned
    const std::uint64_t by_len = saturating_add(aligned, std::uint64_t{max_beats} * beat_bytes);
    const std::uint64_t by_boundary = saturating_add(a - a % boundary_bytes, boundary_bytes);
    const std::uint64_t end = std::min({a + left, by_len, by_boundary});
    const std::uint64_t n = end - a;
    out.push_back(burst{a, beats_touched(a, n, beat_bytes), beat_bytes, n});
    a = end;
    left -= n;
  }
  return out;
}

std::vector<burst> slice_burst(const burst& b, unsigned max_beats) {
  if (max_beats == 0) throw std::invalid_argument("slice_burst: zero burst limit");
  std::vector<burst> out;
  std::uint64_t a = b.addr;
  std::uint64_t left = b.bytes;
  while (left > 0) {
    const std::uint64_t aligned = a - a % b.beat_bytes;
    const std::uint64_t end = std::min(a + left, aligned + std::uint64_t{max_beats} * b.beat_bytes);
    const std::uint64_t n = end - a;
    out.push_back(burst{a, beats_touched(a, n, b.beat_bytes), b.beat_bytes, n});
    a = end;
    left -= n;
  }
  return out;
}

}  // namespace plensim::axi
