// PS-side interconnect of the ZCU102 model (UG1085 "PL-PS Interface Specifics"; facts §3, §5).
//
//  s_axi_hp0_fpd ..                     -> XPI port (DDRC AXI port) -> ddr (DDR4 controller)
//  s_axi_hp3_fpd      HP0 -> S3, HP1+HP2 -> S4 (shared), HP3 -> S5  (facts §3 "Port mapping")
//  apu_hpm0  (from the APU model)       -> m_axi_hpm0_fpd (to an address_router of PL AXI-Lite slaves)
//
// Each XPI port is one reservation calendar (commands and data of both directions pass the
// one port, so the ports behind one XPI contend). Arbitration at an XPI:
//  * between its HP ports: first come first served by local time; with equal load the
//    streams alternate burst by burst, i.e. round robin;
//  * reads before writes under congestion (facts §3 "Arbitration"): a read may take any
//    free gap (also ahead of writes booked later in time); a write that finds the XPI busy
//    never overtakes a read that arrived no later than itself.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include "tlm/resource_calendar.h"

namespace plensim::platform {

inline constexpr unsigned hp_port_count = 4;
inline constexpr unsigned xpi_port_count = 6;  // DDRC AXI ports S0..S5 (UG1085)

struct axi_interconnect_params {
  std::array<unsigned, hp_port_count> xpi_of_hp = {3, 4, 4, 5};  // facts §3 / UG1085: HP1+HP2 share XPI4
  // XPI data path. Calibration candidates (not in facts): 128-bit DDRC port clocked at the
  // FPD switch rate (facts §3 TOPSW_MAIN 533.33 MHz), one arbitration cycle per burst.
  double xpi_clock_mhz = 533.33;
  unsigned xpi_data_width_bytes = 16;
  unsigned xpi_arbitration_cycles = 1;
  // HPM0 AXI-Lite path, APU -> PL slave and back (facts §5 / §10, M: 304 ns read / 314 ns
  // write measured end to end; the slave's own cycles come on top). Writes are posted: the CPU
  // hands one to the interface in a PL cycle and goes on, and it reaches its slave the write
  // latency later; a read reaches its slave only after the writes before it.
  double hpm0_read_latency_ns = 300.0;
  double hpm0_write_latency_ns = 310.0;
  double pl_clock_mhz = 200.0;            // facts §10 hp.clk / design PL clock
  unsigned hpm0_read_gap_cycles = 14;     // facts §5: 14 PL clocks dead time between CPU reads (M)
};

struct axi_interconnect_stats {
  std::array<std::uint64_t, hp_port_count> bursts{};
  std::array<std::uint64_t, hp_port_count> bytes{};
  std::array<sc_core::sc_time, xpi_port_count> xpi_busy{};
  std::array<sc_core::sc_time, xpi_port_count> xpi_wait{};  // time bursts waited for their XPI
  std::uint64_t hpm0_reads = 0, hpm0_writes = 0;
};

class axi_interconnect : public sc_core::sc_module {
 public:
  // Unused ports may stay unbound (a design that enables only some HP ports).
  using hp_socket = tlm_utils::simple_target_socket_tagged_optional<axi_interconnect>;
  hp_socket s_axi_hp0_fpd;
  hp_socket s_axi_hp1_fpd;
  hp_socket s_axi_hp2_fpd;
  hp_socket s_axi_hp3_fpd;
  tlm_utils::simple_initiator_socket<axi_interconnect> ddr;  // to ddr4_controller
  tlm_utils::simple_target_socket_optional<axi_interconnect> apu_hpm0;           // from the APU model
  tlm_utils::simple_initiator_socket_optional<axi_interconnect> m_axi_hpm0_fpd;  // to the PL AXI-Lite map

  axi_interconnect(sc_core::sc_module_name name, axi_interconnect_params params = {});

  const axi_interconnect_params& params() const { return p_; }
  const axi_interconnect_stats& stats() const;

 private:
  void hp_b_transport(int hp, tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  unsigned hp_transport_dbg(int hp, tlm::tlm_generic_payload& gp);
  void hpm0_b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  unsigned hpm0_transport_dbg(tlm::tlm_generic_payload& gp);
  sc_core::sc_time book_xpi(unsigned xpi, bool read, const sc_core::sc_time& t, const sc_core::sc_time& d);

  axi_interconnect_params p_;
  sc_core::sc_time xpi_cycle_;
  sc_core::sc_time pl_cycle_;   // the HPM0 interface's clock (axi_interconnect.pl_clock_mhz)
  std::array<axi::reservation_calendar, xpi_port_count> xpi_;
  struct read_booking {
    sc_core::sc_time arrival, end;
  };
  std::array<std::vector<read_booking>, xpi_port_count> xpi_reads_;  // for the write rule
  axi::reservation_calendar hpm0_read_chan_;  // CPU reads are serialised (device memory)
  sc_core::sc_time hpm0_write_handed_until_;   // posted writes: the interface takes one a PL cycle
  sc_core::sc_time hpm0_write_landed_;         // the last write's completion at its slave
  mutable axi_interconnect_stats stats_;
};

}  // namespace plensim::platform
