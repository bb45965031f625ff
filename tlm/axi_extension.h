// AXI4 / AXI4-Lite transaction attributes carried on a TLM-2.0 generic payload.
// The generic payload has no notion of bursts or IDs; the model needs them to apply
// the AXI burst rules (tlm/burst_rules.h) and for per-port bookkeeping.
#pragma once

#include <cstdint>
#include <string>

#include <systemc>
#include <tlm>

#include "tlm/burst_rules.h"

namespace plensim::axi {

// AXI AxBURST encoding (AMBA AXI spec IHI0022, "Burst type").
enum class burst_type : std::uint8_t { fixed = 0, incr = 1, wrap = 2 };

// AXI4 allows 1..256 beats for INCR, 1..16 for FIXED/WRAP (AXI3 everywhere: 1..16).
inline constexpr unsigned axi4_max_incr_beats = 256;
inline constexpr unsigned axi3_max_beats = 16;
inline constexpr std::uint64_t axi_boundary_bytes = 4096;  // bursts never cross 4 KB
inline constexpr unsigned axi_lite_width_bytes = 4;        // facts §10 axil.width 32 bit

struct axi_extension : tlm::tlm_extension<axi_extension> {
  std::uint32_t id = 0;               // AxID
  std::uint32_t burst_len_beats = 1;  // AxLEN + 1
  std::uint32_t beat_size_bytes = 4;  // 2^AxSIZE
  burst_type burst = burst_type::incr;
  std::uint8_t cache = 0b0011;        // AxCACHE; bit1 (modifiable) enables HP upsizing (facts §4)
  std::uint8_t prot = 0;              // AxPROT
  bool lite = false;                  // AXI4-Lite: single 32-bit beat
  // Model bookkeeping, not AXI signals:
  // name() of the port that accepted the command: a pointer, since a string copy per burst was a
  // measurable share of the DDR-census runs (the port module outlives every transaction).
  const char* issuing_port = nullptr;
  sc_core::sc_time issue_time = sc_core::SC_ZERO_TIME;  // when the port accepted it
  // Reads: when the first data beat leaves the target that answered (the DDR's first data, then
  // the XPI's first beat), so that the next hop can pass beats on as they come (cut-through).
  // Unset (has_first_data false): the data is taken as arriving with the last beat.
  sc_core::sc_time first_data_time = sc_core::SC_ZERO_TIME;
  bool has_first_data = false;

  tlm::tlm_extension_base* clone() const override { return new axi_extension(*this); }
  void copy_from(const tlm::tlm_extension_base& other) override {
    *this = static_cast<const axi_extension&>(other);
  }
};

// Attributes of an INCR burst of `bytes` at `beat_size_bytes` per beat (last beat may be partial).
axi_extension make_incr(std::uint64_t bytes, unsigned beat_size_bytes, std::uint32_t id = 0);
// INCR burst descriptor of `b` (split_pl_request, slice_burst): AxLEN from the beats its
// addresses touch, so an unaligned start is one beat longer than bytes / beat.
axi_extension make_incr(const burst& b, std::uint32_t id = 0);
// AXI4-Lite single 32-bit beat.
axi_extension make_lite();

// Extension of `gp`, or nullptr.
axi_extension* find_axi(tlm::tlm_generic_payload& gp);

// Attach a copy of `ext` to `gp` (the payload owns and frees it; replaces any present).
axi_extension& attach_axi(tlm::tlm_generic_payload& gp, const axi_extension& ext);

}  // namespace plensim::axi
