#include "model/platform/traffic_generator.h"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <string>
#include <vector>

#include "tlm/axi_extension.h"

namespace plensim::platform {

using sc_core::sc_time;

traffic_generator::traffic_generator(sc_core::sc_module_name name, traffic_params params)
    : sc_module(name), m_axi("m_axi"), p_(params) {
  if (p_.beat_bytes == 0 || !std::has_single_bit(p_.beat_bytes))
    throw std::invalid_argument("traffic_generator: beat_bytes must be a power of two");
  if (!std::has_single_bit(p_.burst_bytes) || p_.burst_bytes < p_.beat_bytes || p_.burst_bytes > axi::axi_boundary_bytes)
    throw std::invalid_argument("traffic_generator: burst_bytes must be a power of two from one beat to " +
                                std::to_string(axi::axi_boundary_bytes) + ", got " + std::to_string(p_.burst_bytes));
  if (p_.burst_bytes / p_.beat_bytes > axi::axi4_max_incr_beats)
    throw std::invalid_argument("traffic_generator: a burst of " + std::to_string(p_.burst_bytes) + " B in " +
                                std::to_string(p_.beat_bytes) + " B beats is " + std::to_string(p_.burst_bytes / p_.beat_bytes) +
                                " beats, more than AXI4's " + std::to_string(axi::axi4_max_incr_beats));
  if (p_.base_address_bytes % p_.burst_bytes != 0)
    throw std::invalid_argument("traffic_generator: base_address_bytes must be aligned to burst_bytes");
  if (p_.outstanding_bursts == 0) throw std::invalid_argument("traffic_generator: outstanding_bursts must be at least 1");
  bursts_total_ = (p_.total_bytes + p_.burst_bytes - 1) / p_.burst_bytes;
  for (unsigned i = 0; i < p_.outstanding_bursts; ++i)
    sc_core::sc_spawn([this] { stream(); }, sc_core::sc_gen_unique_name("stream"));
}

void traffic_generator::stream() {
  std::vector<std::uint8_t> data(p_.burst_bytes, 0xA5);
  tlm::tlm_generic_payload gp;
  while (next_burst_ < bursts_total_) {
    const std::uint64_t burst = next_burst_++;
    const std::uint64_t offset = burst * p_.burst_bytes;
    const auto bytes = static_cast<unsigned>(std::min<std::uint64_t>(p_.burst_bytes, p_.total_bytes - offset));
    gp.set_command(p_.write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND);
    gp.set_address(p_.base_address_bytes + offset);
    gp.set_data_ptr(data.data());
    gp.set_data_length(bytes);
    gp.set_streaming_width(bytes);
    gp.set_byte_enable_ptr(nullptr);
    gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    axi::attach_axi(gp, axi::make_incr(bytes, p_.beat_bytes, p_.axi_id));
    sc_time delay = sc_core::SC_ZERO_TIME;
    m_axi->b_transport(gp, delay);
    if (gp.get_response_status() == tlm::TLM_OK_RESPONSE) {
      bytes_done_ += bytes;
      ++bursts_done_;
      latency_total_ += delay;
      max_latency_ = std::max(max_latency_, delay);
    } else {
      ++failed_;
    }
    wait(delay);   // this burst's slot is free again at its completion
    last_completion_ = std::max(last_completion_, sc_core::sc_time_stamp());
  }
}

double traffic_generator::bandwidth_gb_per_s() const {
  const double s = last_completion_.to_seconds();
  return s > 0 ? static_cast<double>(bytes_done_) / s / 1e9 : 0.0;
}

double traffic_generator::mean_latency_ns() const {
  return bursts_done_ ? latency_total_.to_seconds() * 1e9 / static_cast<double>(bursts_done_) : 0.0;
}

}  // namespace plensim::platform
