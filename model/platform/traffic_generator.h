// A PL master that streams one direction of traffic through an HP port: consecutive bursts of one
// size over a buffer, up to `outstanding_bursts` in flight, all of one AXI ID (as an HLS m_axi
// adapter issues them). For bandwidth experiments on the platform model, against the facts'
// measurements (facts §3: ~75 % of the DDR peak; bench/bench_hp_bandwidth, docs/timing-model.md).
#pragma once

#include <cstdint>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

namespace plensim::platform {

struct traffic_params {
  std::uint64_t base_address_bytes = 0;
  std::uint64_t total_bytes = 1u << 20;
  unsigned burst_bytes = 256;          // a power of two from one beat to 4096 (no burst crosses 4 KB), at most 256 beats
  unsigned beat_bytes = 16;            // the m_axi data width (HP ports: 128 bit)
  unsigned outstanding_bursts = 16;    // HLS m_axi num_read/write_outstanding default (facts §8)
  bool write = false;
  std::uint32_t axi_id = 0;
};

class traffic_generator : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<traffic_generator> m_axi;   // to an HP port

  // std::invalid_argument for a burst size the AXI rules do not allow or no outstanding burst.
  traffic_generator(sc_core::sc_module_name name, traffic_params params);

  const traffic_params& params() const { return p_; }
  std::uint64_t bytes_transferred() const { return bytes_done_; }
  std::uint64_t bursts_failed() const { return failed_; }
  // From the first burst's issue (time 0) to the last one's completion.
  sc_core::sc_time elapsed() const { return last_completion_; }
  double bandwidth_gb_per_s() const;
  // Issue to completion of a burst (its b_transport's annotated delay), over the bursts done.
  double mean_latency_ns() const;
  sc_core::sc_time max_latency() const { return max_latency_; }

 private:
  void stream();   // one process per outstanding burst: take the next burst, wait for it, repeat

  traffic_params p_;
  std::uint64_t bursts_total_ = 0, next_burst_ = 0, bytes_done_ = 0, failed_ = 0;
  sc_core::sc_time last_completion_ = sc_core::SC_ZERO_TIME;
  sc_core::sc_time latency_total_ = sc_core::SC_ZERO_TIME, max_latency_ = sc_core::SC_ZERO_TIME;
  std::uint64_t bursts_done_ = 0;
};

}  // namespace plensim::platform
