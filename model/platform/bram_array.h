// An HLS array (depth x word width) mapped onto block RAM with array_partition semantics
// (UG1399 "pragma HLS array_partition", facts §8): none / block / cyclic (factor) / complete.
// Every bank is its own memory with 2 ports (so ports scale with the factor) and costs at
// least one RAMB18; complete partitioning gives registers (0 BRAM, no port limit).
//
// Two ways in:
//  * direct C++ calls for the accelerator's own accesses (cycle in, ready cycle out);
//    a third access to one bank in one cycle is pushed to the next cycle (the port
//    conflict that raises II);
//  * TLM b_transport on `s_port` (for the axi_bram_controller), byte address = index x word_bytes.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "model/platform/bram.h"

namespace plensim::platform {

enum class array_partition { none, block, cyclic, complete };

struct bram_array_params {
  std::uint64_t depth = 1024;           // elements
  unsigned width_bits = 8;              // element width
  array_partition partition = array_partition::none;
  unsigned factor = 1;                  // banks for block / cyclic
  unsigned read_latency_cycles = 1;     // facts §2: 1, or 2 with OREG
  unsigned ports = 2;                   // per bank: UG573 true dual port
  bool allow_sdp = false;               // one read + one write port shapes (512x36 / 512x72)
  double clock_mhz = 200.0;             // facts §10 hp.clk: PL clock, for TLM accesses
};

// BRAM_18K that an array of these parameters binds to (HLS report; the banks of a partition, each
// in its cheapest aspect ratio, 0 for registers). bram_array::bram18k() is this of its parameters.
unsigned bram18k_of(const bram_array_params& p);
// Flip-flops an array of these parameters binds to: every bit of a completely partitioned array
// (HLS holds it in registers), 0 for one in block RAM.
std::uint64_t register_bits_of(const bram_array_params& p);

struct bram_array_stats {
  std::uint64_t reads = 0, writes = 0;
  std::uint64_t conflicted_accesses = 0;  // accesses that did not get their requested cycle
  std::uint64_t conflict_cycles = 0;      // sum of the delays
};

class bram_array : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<bram_array> s_port;  // for the AXI BRAM controller

  bram_array(sc_core::sc_module_name name, bram_array_params params);

  // Geometry.
  unsigned banks() const { return banks_; }
  std::uint64_t bank_depth() const { return bank_depth_; }
  unsigned bank_of(std::uint64_t index) const;
  std::uint64_t offset_in_bank(std::uint64_t index) const;
  unsigned bram18k() const;                 // BRAM_18K used, as in the HLS report
  std::uint64_t register_bits() const;      // flip-flops used when held in registers (register_bits_of)
  unsigned ports_per_cycle() const;         // simultaneous accesses over all banks
  unsigned word_bytes() const { return word_bytes_; }

  // Timed accesses (cycles of the array's clock).
  struct access {
    std::uint64_t granted_cycle;
    std::uint64_t ready_cycle;
    unsigned bank;
  };
  access reserve(std::uint64_t index, std::uint64_t cycle, bool write);  // timing only
  access read(std::uint64_t index, std::uint64_t cycle, std::uint64_t& value);
  access write(std::uint64_t index, std::uint64_t value, std::uint64_t cycle);
  // Untimed data access (initialisation, checking).
  std::uint64_t peek(std::uint64_t index) const;
  void poke(std::uint64_t index, std::uint64_t value);

  const bram_array_params& params() const { return p_; }
  const bram_array_stats& stats() const { return stats_; }

 private:
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  unsigned transport_dbg(tlm::tlm_generic_payload& gp);

  bram_array_params p_;
  unsigned banks_;
  std::uint64_t bank_depth_;
  unsigned word_bytes_;
  sc_core::sc_time cycle_;
  std::vector<bram_primitive> bank_ports_;  // empty when completely partitioned
  std::vector<std::uint8_t> data_;
  bram_array_stats stats_;
};

}  // namespace plensim::platform
