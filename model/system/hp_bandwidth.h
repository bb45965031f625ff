#pragma once
// Streaming bandwidth of the platform model: one traffic_generator per HP port, each streaming
// its own buffer, through the ports, the interconnect and the DDR4 controller of the platform
// file. The experiment type of the facts' measurements (facts §3: Manev et al. FPT'19, ~75 % of
// the DDR peak in aggregate; HP1 + HP2 slower together), so the model can be compared with them
// (bench/bench_hp_bandwidth, docs/timing-model.md "Streaming bandwidth").
#include <cstdint>
#include <vector>

#include "model/config/config.h"

namespace plensim::system {

struct hp_stream_experiment {
  std::vector<int> ports{0};               // S_AXI_HPn_FPD, n = 0..3, each at most once
  unsigned burst_bytes = 256;
  unsigned outstanding_bursts = 16;
  bool write = false;
  std::uint64_t bytes_per_port = 1u << 20;
  // Port k streams from k x this: 64 MiB gives each buffer rows of its own, the 8 KiB puts its
  // pages one bank group on from the port before (docs/timing-model.md §8).
  std::uint64_t buffer_spacing_bytes = (64u << 20) + (8u << 10);
};

struct hp_stream_result {
  double aggregate_gb_per_s = 0;           // all bytes over the time to the last completion
  std::vector<double> port_gb_per_s;       // per port, in the order of `ports`
  double mean_latency_ns = 0;              // a burst's issue to completion, over all ports
  double max_latency_ns = 0;
  double ddr_peak_gb_per_s = 0;            // 2 transfers per tCK x bus width
  double ddr_row_hit_rate = 0;
  double hp_clock_mhz = 0;                 // the HP ports' PL-side clock
  std::uint64_t failed_bursts = 0;
};

// Elaborates the platform of `cfg` with the generators and simulates to the end: one simulation
// per process (SystemC). InputError for a platform value the loaders refuse, std::invalid_argument
// for an experiment the AXI rules do not allow.
hp_stream_result run_hp_stream(const config::Config& cfg, const hp_stream_experiment& experiment);

}  // namespace plensim::system
