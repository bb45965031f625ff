#include "model/platform/bram.h"

#include <array>
#include <limits>
#include <stdexcept>

namespace plensim::platform {

namespace {
constexpr std::array<bram_aspect, 7> ramb36_aspects{{{32768, 1, false},
                                                     {16384, 2, false},
                                                     {8192, 4, false},
                                                     {4096, 9, false},
                                                     {2048, 18, false},
                                                     {1024, 36, false},
                                                     {512, 72, true}}};
constexpr std::array<bram_aspect, 6> ramb18_aspects{{{16384, 1, false},
                                                     {8192, 2, false},
                                                     {4096, 4, false},
                                                     {2048, 9, false},
                                                     {1024, 18, false},
                                                     {512, 36, true}}};
}  // namespace

std::span<const bram_aspect> bram_aspects(bram_kind kind) {
  if (kind == bram_kind::ramb36) return ramb36_aspects;
  return ramb18_aspects;
}

unsigned bram18k_units(bram_kind kind) { return kind == bram_kind::ramb36 ? 2 : 1; }

bram_fit cheapest_bram_fit(std::uint64_t depth, unsigned width_bits, bool allow_sdp) {
  if (depth == 0 || width_bits == 0) throw std::invalid_argument("cheapest_bram_fit: empty memory");
  bram_fit best{bram_kind::ramb18, ramb18_aspects[0], 0, std::numeric_limits<unsigned>::max()};
  // RAMB18 first so that it wins ties (the smaller primitive).
  for (bram_kind kind : {bram_kind::ramb18, bram_kind::ramb36}) {
    for (const bram_aspect& a : bram_aspects(kind)) {
      if (a.sdp && !allow_sdp) continue;
      const std::uint64_t n = ((depth + a.depth - 1) / a.depth) * ((width_bits + a.width_bits - 1) / a.width_bits);
      const std::uint64_t cost = n * bram18k_units(kind);
      if (cost < best.bram18k) best = {kind, a, static_cast<unsigned>(n), static_cast<unsigned>(cost)};
    }
  }
  return best;
}

bram_primitive::bram_primitive(bram_params params) : p_(params), ports_(params.ports) {
  if (params.read_latency_cycles < 1 || params.read_latency_cycles > 2)
    throw std::invalid_argument("bram_primitive: read latency must be 1 or 2 cycles (UG573)");
}

bram_primitive::access bram_primitive::reserve(std::uint64_t cycle, bool write) {
  const std::uint64_t granted = ports_.reserve(cycle);
  // A write is visible to a read in the next cycle; a read returns after the read latency.
  return {granted, granted + (write ? 1 : p_.read_latency_cycles)};
}

}  // namespace plensim::platform
