#pragma once
// HLS tool defaults and adder-timing calibration read from the `hls` section of the platform
// configuration (configs/platform/zcu102.yaml; facts §8, UG1399).
#include <cstdint>

#include "model/config/config.h"
#include "model/hls/adder.h"

namespace plensim::hls {

struct HlsToolDefaults {
    std::int64_t maxi_latency_cycles = 64;   // UG1399: m_axi latency HLS schedules with
    std::int64_t s_axilite_access_latency_cycles = 2;   // the control registers' slave handshake (calibrated, L)
    HammingTimingParams hamming;             // clock from clock.pl_clock_mhz
};

// Reads hls.* and clock.pl_clock_mhz; InputError (file:line) for missing or invalid values.
HlsToolDefaults hls_defaults_from_config(const config::Config& cfg);

}  // namespace plensim::hls
