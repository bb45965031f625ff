// AXI rules that shape traffic, as pure functions (no SystemC time involved).
//  * PL side (AXI4, what an HLS m_axi emits): <= 256 beats, never across 4 KB (facts §8, XD099).
//  * PS side (AFI converts to AXI3): <= 16 beats, longer bursts are sliced (facts §0, §4, UG1085).
#pragma once

#include <cstdint>
#include <vector>

namespace plensim::axi {

struct burst {
  std::uint64_t addr = 0;         // first byte
  std::uint32_t beats = 0;        // number of beats
  std::uint32_t beat_bytes = 0;   // bytes per beat
  std::uint64_t bytes = 0;        // payload bytes (last beat may be partial)
  friend bool operator==(const burst&, const burst&) = default;
};

// Beats of `beat_bytes` that [addr, addr + bytes) touches: an unaligned start or end counts as a
// whole beat (AxLEN + 1 of an INCR burst). 0 for no bytes.
std::uint32_t beats_touched(std::uint64_t addr, std::uint64_t bytes, unsigned beat_bytes);

// True if [addr, addr + bytes) touches two `boundary_bytes`-aligned windows.
bool crosses_boundary(std::uint64_t addr, std::uint64_t bytes, std::uint64_t boundary_bytes = 4096);

// Split a request of `bytes` from `addr` into INCR bursts of <= max_beats beats of
// `beat_bytes`, none crossing a `boundary_bytes` boundary. Beats are aligned to the
// beat size (first beat may be narrow if addr is unaligned; its bytes count as one beat).
std::vector<burst> split_pl_request(std::uint64_t addr, std::uint64_t bytes, unsigned beat_bytes,
                                    unsigned max_beats = 256, std::uint64_t boundary_bytes = 4096);

// Slice one burst into consecutive bursts of <= max_beats beats (AFI AXI4 -> AXI3 slicing).
std::vector<burst> slice_burst(const burst& b, unsigned max_beats = 16);

}  // namespace plensim::axi
