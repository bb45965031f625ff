// Expected platform figures built from the platform parameters, shared by the system tests.
#pragma once

#include "model/platform/platform_config.h"

namespace plensim::test {

// Idle latency of one PS-sized (16-beat) read slice through an HP port (tests/model/platform/
// hp_port_test.cpp): AFI request, XPI arbitration, DDR overhead + row miss to the first data, the
// XPI's first beat, AFI response, then the slice's R beats on the PL side (passed on as they
// come: the XPI and the DRAM deliver a slice faster than the PL takes it).
inline double idle_slice_read_ns(const platform::platform_params& p) {
  const double cyc = 1000.0 / p.hp_port.clock_mhz;
  const double xpi = 1000.0 / p.axi_interconnect.xpi_clock_mhz;
  return p.hp_port.afi_request_latency_cycles * cyc + p.axi_interconnect.xpi_arbitration_cycles * xpi +
         p.ddr4.ctrl_phy_overhead_ns + (p.ddr4.trcd_cycles + p.ddr4.cl_cycles) * p.ddr4.tck_ns + xpi +
         p.hp_port.afi_response_latency_cycles * cyc + p.hp_port.ps_max_burst_beats * cyc;
}

// What one XPI carries of 16-beat slices, GB/s: its width per cycle, less one arbitration cycle
// per slice (docs/timing-model.md §3 step 6).
inline double xpi_slice_gb_per_s(const platform::hp_port_params& hp, const platform::axi_interconnect_params& ic) {
  const double slice_cycles = static_cast<double>(hp.ps_max_burst_beats * hp.data_width_bytes) / ic.xpi_data_width_bytes;
  return ic.xpi_data_width_bytes * ic.xpi_clock_mhz / 1000.0 * slice_cycles / (slice_cycles + ic.xpi_arbitration_cycles);
}
inline double xpi_slice_gb_per_s(const platform::platform_params& p) {
  return xpi_slice_gb_per_s(p.hp_port, p.axi_interconnect);
}

}  // namespace plensim::test
