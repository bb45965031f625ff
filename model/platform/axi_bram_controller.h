// AXI BRAM Controller (PG078): AXI4 slave in front of a bram_array, so the APU can read
// results the accelerator left in BRAM (paper §6, Figure 17). One BRAM port, one word per
// cycle; the controller's pipeline adds a fixed number of PL cycles.
#pragma once

#include <cstdint>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

namespace plensim::platform {

struct axi_bram_controller_params {
  double clock_mhz = 200.0;             // facts §10 hp.clk: PL clock
  unsigned read_latency_cycles = 2;     // AXI AR -> BRAM address; calibration candidate (not in facts)
  unsigned write_latency_cycles = 1;    // calibration candidate (not in facts)
};

struct axi_bram_controller_stats {
  std::uint64_t reads = 0, writes = 0, bytes = 0;
};

class axi_bram_controller : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<axi_bram_controller> s_axi;         // AXI4 (or Lite) from HPM0
  tlm_utils::simple_initiator_socket<axi_bram_controller> bram_port;  // to bram_array::s_port

  axi_bram_controller(sc_core::sc_module_name name, axi_bram_controller_params params = {});
  const axi_bram_controller_stats& stats() const { return stats_; }

 private:
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  unsigned transport_dbg(tlm::tlm_generic_payload& gp) { return bram_port->transport_dbg(gp); }

  axi_bram_controller_params p_;
  sc_core::sc_time cycle_;
  axi_bram_controller_stats stats_;
};

}  // namespace plensim::platform
