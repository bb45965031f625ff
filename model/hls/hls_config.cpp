#include "model/hls/hls_config.h"
#include "model/platform/pl_clock.h"

namespace plensim::hls {

HlsToolDefaults hls_defaults_from_config(const config::Config& cfg) {
    HlsToolDefaults d;
    // The m_axi latency pragma: beyond the operators' 1024 cycles it is a typo, and it must fit the
    // schedule's int cycle counts.
    d.maxi_latency_cycles = cfg.get_cycles("hls.maxi_latency_cycles", config::between<std::int64_t>(0, config::Config::kMaxLatencyCycles));
    d.s_axilite_access_latency_cycles =
        cfg.get_cycles("hls.s_axilite_access_latency_cycles", config::between<std::int64_t>(0, config::Config::kMaxLatencyCycles));
    d.hamming.clock_mhz = platform::checked_pl_clock_mhz(cfg, "clock.pl_clock_mhz");
    d.hamming.clock_uncertainty_fraction =
        cfg.get<double>("hls.clock_uncertainty_fraction", config::Range<double>(0.0, 0.99));
    d.hamming.adder_level_delay_ns = cfg.get_ns("hls.adder_level_delay_ns");
    d.hamming.chain_delay_per_bit_ns = cfg.get_ns("hls.chain_delay_per_bit_ns");
    d.hamming.compare_select_delay_ns = cfg.get_ns("hls.compare_select_delay_ns");
    return d;
}

}  // namespace plensim::hls
