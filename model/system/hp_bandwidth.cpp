#include "model/system/hp_bandwidth.h"

#include <algorithm>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>

#include "model/platform/traffic_generator.h"
#include "model/system/zcu102_platform.h"

namespace plensim::system {

hp_stream_result run_hp_stream(const config::Config& cfg, const hp_stream_experiment& e) {
  if (e.ports.empty()) throw std::invalid_argument("run_hp_stream: no HP port");
  if (std::set<int>(e.ports.begin(), e.ports.end()).size() != e.ports.size())
    throw std::invalid_argument("run_hp_stream: an HP port listed twice");
  zcu102_platform platform("zcu102", cfg);
  const platform::platform_params& p = platform.params();
  std::vector<std::unique_ptr<platform::traffic_generator>> generators;
  for (std::size_t k = 0; k < e.ports.size(); ++k) {
    platform::traffic_params t;
    t.base_address_bytes = k * e.buffer_spacing_bytes;
    t.total_bytes = e.bytes_per_port;
    t.burst_bytes = e.burst_bytes;
    t.beat_bytes = p.hp_port.data_width_bytes;
    t.outstanding_bursts = e.outstanding_bursts;
    t.write = e.write;
    generators.push_back(std::make_unique<platform::traffic_generator>(
        ("pl_master_hp" + std::to_string(e.ports[k])).c_str(), t));
    generators.back()->m_axi.bind(platform.hp_port_socket(e.ports[k]));
  }
  sc_core::sc_start();

  hp_stream_result r;
  sc_core::sc_time end = sc_core::SC_ZERO_TIME;
  std::uint64_t bytes = 0;
  double latency_sum_ns = 0;
  for (const auto& g : generators) {
    r.port_gb_per_s.push_back(g->bandwidth_gb_per_s());
    latency_sum_ns += g->mean_latency_ns();
    r.max_latency_ns = std::max(r.max_latency_ns, g->max_latency().to_seconds() * 1e9);
    r.failed_bursts += g->bursts_failed();
    bytes += g->bytes_transferred();
    end = std::max(end, g->elapsed());
  }
  r.mean_latency_ns = latency_sum_ns / static_cast<double>(generators.size());   // ports stream equal bytes
  r.aggregate_gb_per_s = end > sc_core::SC_ZERO_TIME ? static_cast<double>(bytes) / end.to_seconds() / 1e9 : 0.0;
  r.ddr_peak_gb_per_s = 2.0 * p.ddr4.bus_width_bytes / p.ddr4.tck_ns;
  r.hp_clock_mhz = p.hp_port.clock_mhz;
  const platform::ddr4_stats ddr = platform.stats().ddr;
  const std::uint64_t accesses = ddr.row_hits + ddr.row_misses + ddr.row_conflicts;
  r.ddr_row_hit_rate = accesses ? static_cast<double>(ddr.row_hits) / static_cast<double>(accesses) : 0.0;
  return r;
}

}  // namespace plensim::system
