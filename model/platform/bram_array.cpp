#include "model/platform/bram_array.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "tlm/base_protocol.h"
#include "tlm/clock_edge.h"

namespace plensim::platform {

using sc_core::sc_time;
using sc_core::SC_NS;

bram_array::bram_array(sc_core::sc_module_name name, bram_array_params params)
    : sc_module(name), s_port("s_port"), p_(params), cycle_(1000.0 / params.clock_mhz, SC_NS) {
  if (p_.depth == 0 || p_.width_bits == 0 || p_.width_bits > 64)
    throw std::invalid_argument("bram_array: depth must be > 0 and width 1..64 bits");
  switch (p_.partition) {
    case array_partition::none: banks_ = 1; break;
    case array_partition::block:
    case array_partition::cyclic:
      if (p_.factor == 0) throw std::invalid_argument("bram_array: block/cyclic need a factor");
      banks_ = static_cast<unsigned>(std::min<std::uint64_t>(p_.factor, p_.depth));
      break;
    case array_partition::complete: banks_ = static_cast<unsigned>(p_.depth); break;
  }
  bank_depth_ = (p_.depth + banks_ - 1) / banks_;
  word_bytes_ = (p_.width_bits + 7) / 8;
  if (p_.partition != array_partition::complete)
    bank_ports_.assign(banks_, bram_primitive(bram_params{p_.ports, p_.read_latency_cycles}));
  data_.assign(p_.depth * word_bytes_, 0);
  s_port.register_b_transport(this, &bram_array::b_transport);
  s_port.register_transport_dbg(this, &bram_array::transport_dbg);
}

unsigned bram_array::bank_of(std::uint64_t index) const {
  switch (p_.partition) {
    case array_partition::none: return 0;
    case array_partition::block: return static_cast<unsigned>(index / bank_depth_);
    case array_partition::cyclic: return static_cast<unsigned>(index % banks_);
    case array_partition::complete: return static_cast<unsigned>(index);
  }
  return 0;
}

std::uint64_t bram_array::offset_in_bank(std::uint64_t index) const {
  switch (p_.partition) {
    case array_partition::none: return index;
    case array_partition::block: return index % bank_depth_;
    case array_partition::cyclic: return index / banks_;
    case array_partition::complete: return 0;
  }
  return index;
}

std::uint64_t register_bits_of(const bram_array_params& p) {
  return p.partition == array_partition::complete ? p.depth * p.width_bits : 0;
}

unsigned bram18k_of(const bram_array_params& p) {
  if (p.partition == array_partition::complete || p.depth == 0) return 0;  // registers
  const std::uint64_t banks = p.partition == array_partition::none ? 1 : std::min<std::uint64_t>(std::max(1u, p.factor), p.depth);
  const std::uint64_t bank_depth = (p.depth + banks - 1) / banks;
  return static_cast<unsigned>(banks * cheapest_bram_fit(bank_depth, p.width_bits, p.allow_sdp).bram18k);
}

unsigned bram_array::bram18k() const { return bram18k_of(p_); }
std::uint64_t bram_array::register_bits() const { return register_bits_of(p_); }

unsigned bram_array::ports_per_cycle() const {
  // Registers: every element is read on its own, all in one cycle.
  if (p_.partition == array_partition::complete) return static_cast<unsigned>(std::min<std::uint64_t>(p_.depth, std::numeric_limits<unsigned>::max()));
  return banks_ * p_.ports;  // per bank: 2 in true dual port (facts §2)
}

bram_array::access bram_array::reserve(std::uint64_t index, std::uint64_t cycle, bool write) {
  if (index >= p_.depth) throw std::out_of_range("bram_array: index beyond depth");
  const unsigned bank = bank_of(index);
  (write ? stats_.writes : stats_.reads)++;
  if (bank_ports_.empty()) return {cycle, cycle, bank};  // registers: no port limit, no latency
  const auto a = bank_ports_[bank].reserve(cycle, write);
  if (a.granted_cycle != cycle) {
    ++stats_.conflicted_accesses;
    stats_.conflict_cycles += a.granted_cycle - cycle;
  }
  return {a.granted_cycle, a.ready_cycle, bank};
}

std::uint64_t bram_array::peek(std::uint64_t index) const {
  std::uint64_t v = 0;
  std::memcpy(&v, data_.data() + index * word_bytes_, word_bytes_);
  return v;
}

void bram_array::poke(std::uint64_t index, std::uint64_t value) {
  if (p_.width_bits < 64) value &= (std::uint64_t{1} << p_.width_bits) - 1;
  std::memcpy(data_.data() + index * word_bytes_, &value, word_bytes_);
}

bram_array::access bram_array::read(std::uint64_t index, std::uint64_t cycle, std::uint64_t& value) {
  const access a = reserve(index, cycle, false);
  value = peek(index);
  return a;
}

bram_array::access bram_array::write(std::uint64_t index, std::uint64_t value, std::uint64_t cycle) {
  const access a = reserve(index, cycle, true);
  poke(index, value);
  return a;
}

void bram_array::b_transport(tlm::tlm_generic_payload& gp, sc_time& delay) {
  if (axi::refuse_unsupported_attributes(gp)) return;   // whole words, no WSTRB masks
  const std::uint64_t addr = gp.get_address();
  const std::uint64_t len = gp.get_data_length();
  if (len == 0 || addr + len > data_.size()) {
    gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  const sc_time now = sc_core::sc_time_stamp();
  std::uint64_t cycle = axi::edge_index_at_or_after(now + delay, cycle_);
  std::uint64_t ready = cycle;
  // One word per cycle through one port (as the AXI BRAM controller drives it).
  for (std::uint64_t i = addr / word_bytes_; i <= (addr + len - 1) / word_bytes_; ++i) {
    const access a = reserve(i, cycle, gp.is_write());
    ready = std::max(ready, a.ready_cycle);
    cycle = a.granted_cycle + 1;
  }
  transport_dbg(gp);
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
  delay = cycle_ * static_cast<double>(ready) - now;
}

unsigned bram_array::transport_dbg(tlm::tlm_generic_payload& gp) {
  const std::uint64_t addr = gp.get_address();
  const std::uint64_t len = gp.get_data_length();
  if (addr + len > data_.size()) {
    gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return 0;
  }
  if (gp.is_write())
    std::memcpy(data_.data() + addr, gp.get_data_ptr(), len);
  else if (gp.is_read())
    std::memcpy(gp.get_data_ptr(), data_.data() + addr, len);
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
  return static_cast<unsigned>(len);
}

}  // namespace plensim::platform
