#pragma once
// HLS tool defaults and adder-timing calibration read from the `hls` section of the platform
// configuration (configs/platform/zcu102.yaml; facts §8, UG1399).
#include <cstdint>

#include "model/config/config.h"
#include "model/hls/adder.h"

namespace plensim::hls {

struct HlsToolDefaults {
    std::int64_t maxi_latency_cycles = 64;   // UG1399: m_axi latency HLS schedules with
    int maxi_max_read_burst_beats = 16;
    int maxi_max_write_burst_beats = 16;
    int maxi_read_outstanding_txns = 16;
    int maxi_write_outstanding_txns = 16;
    int fifo_depth_default_entries = 2;
    int pipo_buffers_default_count = 2;
    HammingTimingParams hamming;             // clock from clock.pl_clock_mhz
};

// Reads hls.* and clock.pl_clock_mhz; InputError (file:line) for missing or invalid values.
HlsToolDefaults hls_defaults_from_config(const config::Config& cfg);

}  // namespace plensim::hls
