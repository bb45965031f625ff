#include "model/hls/hls_config.h"

namespace plensim::hls {

HlsToolDefaults hls_defaults_from_config(const config::Config& cfg) {
    using config::at_least;
    using config::between;
    HlsToolDefaults d;
    d.maxi_latency_cycles = cfg.get_cycles("hls.maxi_latency_cycles");
    // AXI4 allows at most 256 beats per burst (facts §8).
    d.maxi_max_read_burst_beats = cfg.get<int>("hls.maxi_max_read_burst_beats", between(1, 256));
    d.maxi_max_write_burst_beats = cfg.get<int>("hls.maxi_max_write_burst_beats", between(1, 256));
    d.maxi_read_outstanding_txns = cfg.get<int>("hls.maxi_read_outstanding_txns", at_least(1));
    d.maxi_write_outstanding_txns = cfg.get<int>("hls.maxi_write_outstanding_txns", at_least(1));
    d.fifo_depth_default_entries = cfg.get<int>("hls.fifo_depth_default_entries", at_least(1));
    d.pipo_buffers_default_count = cfg.get<int>("hls.pipo_buffers_default_count", at_least(2));
    d.hamming.clock_mhz = cfg.get_mhz("clock.pl_clock_mhz");
    d.hamming.clock_uncertainty_fraction =
        cfg.get<double>("hls.clock_uncertainty_fraction", config::Range<double>(0.0, 0.99));
    d.hamming.adder_level_delay_ns = cfg.get_ns("hls.adder_level_delay_ns");
    d.hamming.chain_delay_per_bit_ns = cfg.get_ns("hls.chain_delay_per_bit_ns");
    return d;
}

}  // namespace plensim::hls
