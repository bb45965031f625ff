// UltraScale+ block RAM primitives RAMB18 / RAMB36 (facts §2; UG573, conversion methodology).
// A primitive (or a cascade of them acting as one memory) has 2 independent ports, each
// doing 1 read or write per cycle; reads return after 1 cycle, 2 with the output register.
#pragma once

#include <cstdint>
#include <span>

#include "tlm/resource_calendar.h"

namespace plensim::platform {

enum class bram_kind { ramb18, ramb36 };

struct bram_aspect {
  unsigned depth;
  unsigned width_bits;
  bool sdp;  // simple dual port only (one read + one write port)
};

// Aspect ratios (facts §2): RAMB36 32Kx1 16Kx2 8Kx4 4Kx9 2Kx18 1Kx36, SDP 512x72;
// RAMB18 = half depth: 16Kx1 8Kx2 4Kx4 2Kx9 1Kx18, SDP 512x36.
std::span<const bram_aspect> bram_aspects(bram_kind kind);
// Size in BRAM_18K units, as HLS reports them (facts §0: 1 RAMB36 = 2 RAMB18).
unsigned bram18k_units(bram_kind kind);

struct bram_fit {
  bram_kind kind;
  bram_aspect aspect;
  unsigned primitives;  // of `kind`
  unsigned bram18k;     // primitives x bram18k_units(kind)
};
// Cheapest tiling of a depth x width memory over all aspect ratios of both primitives
// (ceil(depth / d) x ceil(width / w) primitives each). SDP shapes only if allow_sdp.
bram_fit cheapest_bram_fit(std::uint64_t depth, unsigned width_bits, bool allow_sdp = false);

struct bram_params {
  unsigned ports = 2;                // facts §2 / §10 bram.ports (TDP)
  unsigned read_latency_cycles = 1;  // facts §2: 1, or 2 with the optional output register
};

// One memory bank (a primitive, or primitives cascaded behind the same two ports) with
// per-cycle port reservation.
class bram_primitive {
 public:
  explicit bram_primitive(bram_params params = {});
  struct access {
    std::uint64_t granted_cycle;  // cycle the port does the access (>= requested)
    std::uint64_t ready_cycle;    // read data valid / write visible
  };
  // Book one port for one access at `cycle` or, if both ports are taken, the next free cycle.
  access reserve(std::uint64_t cycle, bool write);
  unsigned ports_used(std::uint64_t cycle) const { return ports_.used_in(cycle); }
  std::uint64_t accesses() const { return ports_.accesses(); }
  std::uint64_t conflict_cycles() const { return ports_.conflict_cycles(); }
  const bram_params& params() const { return p_; }

 private:
  bram_params p_;
  axi::cycle_port_calendar ports_;
};

}  // namespace plensim::platform
