#pragma once
// Platform file (configs/platform/zcu102.yaml) -> the platform modules' *_params structs.
// One loader per module, each reading the section named like the module; every field comes
// from the file (no fallback to the struct default), validated, so a bad value is an
// InputError "file:line: key 'section.key': ...". Two shared rules:
//  * PL-side clocks (hp_port, axi_interconnect.pl_clock_mhz, axi_timer, axi_bram_controller)
//    are clock.pl_clock_mhz unless the module's section sets its own clock_mhz (the Plen-Module's
//    BRAM buffers run at it always), each at most clock.pl_clock_max_mhz (pl_clock.h);
//  * keys that document what a module implements but cannot change (gic.pl_irq_gic_ids,
//    bram.max_width_tdp_bits, axi_timer.counter_width_bits, ...) are checked against the model.
// platform_params_from_config() runs every loader; after it (and hls::hls_defaults_from_config)
// Config::check_all_used() passes on the platform file.
#include <cstdint>

#include "model/config/config.h"
#include "model/platform/axi_bram_controller.h"
#include "model/platform/axi_interconnect.h"
#include "model/platform/axi_timer.h"
#include "model/platform/bram.h"
#include "model/platform/bram_array.h"
#include "model/platform/ddr4_controller.h"
#include "model/platform/gic.h"
#include "model/platform/hp_port.h"
#include "tlm/protocol_checker.h"

namespace plensim::platform {

// An address or size as the error messages give it: "0x1f".
std::string hex_text(std::uint64_t v);

// --- per-module loaders -------------------------------------------------------------------

// ddr4_controller.* (ctrl_phy_overhead_ns: the fixed controller + PHY part of every access).
ddr4_params ddr4_params_from_config(const config::Config& cfg);
// hp_port.* (+ clock.pl_clock_mhz).
hp_port_params hp_port_params_from_config(const config::Config& cfg);
// PL-side checker of an HP port: hp_port.data_width_bytes, hp_port.pl_max_burst_beats (AXI4).
axi::protocol_checker_params hp_port_checker_params_from_config(const config::Config& cfg);
// The PS side of an HP port: 128-bit AXI3 bursts of at most hp_port.ps_max_burst_beats (facts §4).
axi::protocol_checker_params hp_port_ps_checker_params(const hp_port_params& hp);
// axi_interconnect.* (+ clock.pl_clock_mhz).
axi_interconnect_params axi_interconnect_params_from_config(const config::Config& cfg);
// Checker on M_AXI_HPM0_FPD: axi_interconnect.hpm0_data_width_bytes, hpm0_max_burst_beats.
axi::protocol_checker_params hpm0_checker_params_from_config(const config::Config& cfg);
// axi_timer.* (+ clock.pl_clock_mhz).
axi_timer_params axi_timer_params_from_config(const config::Config& cfg);
// gic.*: irq_latency_ns = the ISR entry latency of gic.software_stack.
gic_params gic_params_from_config(const config::Config& cfg);
// axi_bram_controller.* (+ clock.pl_clock_mhz).
axi_bram_controller_params axi_bram_controller_params_from_config(const config::Config& cfg);
// bram.*: ports and read latency (read_latency_cycles, +1 with output_register), the same for
// every buffer of the Plen-Module (its schedule and its bram_arrays).
bram_params bram_params_from_config(const config::Config& cfg);

// --- platform facts that are not a module's parameters ------------------------------------

struct bram_device_params {   // bram.*: device resources and energy, for the report
  unsigned ramb36_count = 912;          // facts §0 / §1
  double energy_per_access_pj = 15.0;   // facts §9 (L)
  unsigned bram18k_available() const { return 2 * ramb36_count; }
};
bram_device_params bram_device_params_from_config(const config::Config& cfg);

struct dsp_device_params {    // dsp.*: device resources, for the fit check and the report
  unsigned dsp48e2_count = 2520;        // facts §1
};
dsp_device_params dsp_device_params_from_config(const config::Config& cfg);

struct fabric_device_params {   // fabric.*: CLB resources, for the fit check of buffers held in registers
  std::uint64_t ff_count = 548160;      // facts §1: CLB FFs
};
fabric_device_params fabric_device_params_from_config(const config::Config& cfg);

struct axi_lite_params {      // axi_lite.*: HLS s_axilite register map (UG1399, facts §5)
  std::uint64_t ctrl_offset_bytes = 0x00;
  std::uint64_t gie_offset_bytes = 0x04;
  std::uint64_t ier_offset_bytes = 0x08;
  std::uint64_t isr_offset_bytes = 0x0C;
  std::uint64_t args_offset_bytes = 0x10;
  std::uint64_t arg_stride_bytes = 8;
  std::uint64_t arg_offset_bytes(unsigned n) const { return args_offset_bytes + n * arg_stride_bytes; }
};
axi_lite_params axi_lite_params_from_config(const config::Config& cfg);

struct address_range {
  std::uint64_t base_bytes = 0;
  std::uint64_t size_bytes = 0;
  bool contains(std::uint64_t addr) const { return addr >= base_bytes && addr - base_bytes < size_bytes; }
};
struct address_map_params {   // address_map.*: PL AXI slaves on M_AXI_HPM0_FPD (paper Fig. 17)
  address_range hpm0_window{0xA0000000, 0x10000000};  // UG1085
  address_range axi_timer{0xA0000000, 0x10000};
  address_range plen_control{0xA0010000, 0x10000};
  address_range axi_bram_controller{0xA0080000, 0x80000};
};
// Sizes must be powers of two with aligned bases, inside the HPM0 window, not overlapping.
address_map_params address_map_params_from_config(const config::Config& cfg);

struct ps_driver_params_memory {   // ps_driver.*: where the APU's driver puts a frame's buffers in PS DDR
  std::uint64_t frame_buffers_base_bytes = 0x10000000;      // the raw image's; the depth map and census scratch follow
  std::uint64_t frame_buffer_alignment_bytes = 0x1000000;   // each buffer starts on such a boundary (16 MiB)
};
// The alignment a power of two from 4 KiB (a page) to 1 GiB; the base a multiple of it.
ps_driver_params_memory ps_driver_memory_params_from_config(const config::Config& cfg);

struct power_params {         // power.*: facts §9, for the power report
  double ps_w = 3.0;                    // L
  double device_static_w = 0.75;        // L
  double ddr_energy_pj_per_bit = 15.0;  // M/L
  // PL dynamic energy per cycle in which a Plen-Module stage is busy (logic, DSPs, clock tree).
  // Calibrated on the final design's 7.1 W (docs/paper.md); L.
  double pl_active_cycle_energy_pj = 0.0;
};
power_params power_params_from_config(const config::Config& cfg);

// --- everything ---------------------------------------------------------------------------

struct platform_params {
  ddr4_params ddr4;
  hp_port_params hp_port;                     // the same for HP0..HP3
  axi::protocol_checker_params hp_port_checker;
  axi::protocol_checker_params hp_port_ps_checker;   // each HP port's PS side: its AXI3 slices
  axi_interconnect_params axi_interconnect;
  axi::protocol_checker_params hpm0_checker;
  axi_timer_params axi_timer;
  gic_params gic;
  axi_bram_controller_params axi_bram_controller;
  bram_params bram;
  bram_device_params bram_device;
  dsp_device_params dsp_device;
  fabric_device_params fabric_device;
  axi_lite_params axi_lite;
  address_map_params address_map;
  ps_driver_params_memory ps_driver_memory;
  power_params power;
};
platform_params platform_params_from_config(const config::Config& cfg);

}  // namespace plensim::platform
