#pragma once
// The PS side of the ZCU102 design (paper §6, Fig. 17) as one module, built from the platform
// file (model/platform/platform_config.h):
//
//   PL master --> hp_port_socket(n) --[protocol_checker]--> S_AXI_HPn_FPD (hp_port) --+
//                                                                                    | [protocol_checker, AXI3]
//                                                                                    v
//   apu (APU driver) --> axi_interconnect.apu_hpm0      axi_interconnect (XPIs) --> ddr4_controller
//                              |
//                       M_AXI_HPM0_FPD --[protocol_checker]--> address_router (address_map.*)
//                                                    |-- axi_timer            (built here)
//                                                    |-- Plen-Module control  (bind_plen_control)
//                                                    '-- AXI BRAM controller  (bind_bram_controller)
//   irq_line(0..15) = IRQ_F2P[15:0] (sc_signal<bool>, driven by the PL) --> gic
//
// The protocol checkers are there when zcu102_options::check_protocol is set (the default);
// they only observe. HP ports the design leaves unused need no binding.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

#include "model/trace/vcd_sink.h"
#include "model/config/config.h"
#include "model/platform/axi_interconnect.h"
#include "model/platform/axi_timer.h"
#include "model/platform/ddr4_controller.h"
#include "model/platform/gic.h"
#include "model/platform/hp_port.h"
#include "model/platform/platform_config.h"
#include "tlm/address_router.h"
#include "tlm/protocol_checker.h"

namespace plensim::system {

struct zcu102_options {
  bool check_protocol = true;         // a protocol_checker in front of each HP port and on HPM0
  bool report_protocol_errors = false;  // also SC_REPORT_ERROR on each violation
};

// Everything the report needs, copied out of the modules.
struct zcu102_stats {
  platform::ddr4_stats ddr;
  std::array<platform::hp_port_stats, platform::hp_port_count> hp{};
  platform::axi_interconnect_stats interconnect;
  std::uint64_t interrupts_raised = 0;    // gic
  std::uint64_t hpm0_decode_errors = 0;   // accesses to no mapped PL slave (DECERR)
  std::uint64_t protocol_violations = 0;  // over all checkers
  std::string first_protocol_violation;    // the first checker's first, "" when there is none
};

class zcu102_platform : public sc_core::sc_module {
 public:
  // APU master for a PS driver module: call apu->b_transport() from the driver's thread with
  // HPM0 addresses (address_map.*); bound to the interconnect's apu_hpm0.
  tlm_utils::simple_initiator_socket<zcu102_platform> apu;

  zcu102_platform(sc_core::sc_module_name name, const config::Config& cfg, zcu102_options options = {});
  zcu102_platform(sc_core::sc_module_name name, const platform::platform_params& params,
                  zcu102_options options = {});

  // S_AXI_HPn_FPD (n = 0..3) for the PL master's m_axi initiator socket.
  tlm::tlm_target_socket<>& hp_port_socket(int n);
  // IRQ_F2P[n] (n = 0..15), level, driven by the PL (e.g. the Plen-Module's interrupt output).
  sc_core::sc_signal<bool>& irq_line(int n);
  // PL AXI slaves on M_AXI_HPM0_FPD at address_map.plen_control_* / axi_bram_controller_*.
  // Bind each at most once, during elaboration; an unbound range answers DECERR.
  void bind_plen_control(tlm::tlm_target_socket<>& s_axi_control);
  void bind_bram_controller(tlm::tlm_target_socket<>& s_axi);

  // Untimed DDR access (image in, results out) through the controller's debug transport.
  // std::out_of_range when the range is outside the DDR.
  void ddr_write_dbg(std::uint64_t addr, const void* data, std::size_t size_bytes);
  void ddr_read_dbg(std::uint64_t addr, void* data, std::size_t size_bytes);

  const platform::platform_params& params() const { return p_; }
  zcu102_stats stats() const;
  // VCD hooks of the modules (DDR banks, HP port occupancy) and the IRQ_F2P lines; nullptr = off.
  void trace(trace::vcd_sink* vcd);

  // The modules, for the driver (gic) and detailed reports.
  platform::gic& gic() { return gic_; }
  platform::axi_timer& timer() { return timer_; }
  const platform::ddr4_controller& ddr() const { return ddr_; }
  const platform::axi_interconnect& interconnect() const { return ic_; }
  const platform::hp_port& hp_port(int n) const;
  const axi::address_router& hpm0_router() const { return router_; }
  // nullptr without check_protocol.
  const axi::protocol_checker* hp_port_checker(int n) const;
  const axi::protocol_checker* hp_port_ps_checker(int n) const;   // on the port's PS side
  const axi::protocol_checker* hpm0_checker() const { return hpm0_chk_.get(); }

 private:
  void before_end_of_elaboration() override;
  void bind_pl_slave(tlm::tlm_target_socket<>& socket, const platform::address_range& range,
                     const std::string& label, bool& bound);
  void transport_dbg(tlm::tlm_command cmd, std::uint64_t addr, unsigned char* data, std::size_t size_bytes);
  static unsigned index(int n, unsigned count, const char* what);
  // A checker with the platform's parameters for its socket, reporting as the options say.
  std::unique_ptr<axi::protocol_checker> make_checker(const std::string& name, axi::protocol_checker_params params) const;

  platform::platform_params p_;
  zcu102_options options_;
  platform::ddr4_controller ddr_;
  platform::axi_interconnect ic_;
  std::array<std::unique_ptr<platform::hp_port>, platform::hp_port_count> hp_;
  std::array<std::unique_ptr<axi::protocol_checker>, platform::hp_port_count> hp_chk_;
  // Between each HP port and the interconnect: the AXI3 bursts the port slices (16 beats, 128 bit).
  std::array<std::unique_ptr<axi::protocol_checker>, platform::hp_port_count> hp_ps_chk_;
  // The platform's S_AXI_HPn_FPD sockets, bound hierarchically to the checker (or the port);
  // a tie-off binds those the design leaves unused.
  std::array<std::unique_ptr<tlm::tlm_target_socket<>>, platform::hp_port_count> hp_s_axi_;
  std::array<std::unique_ptr<tlm_utils::simple_initiator_socket_optional<zcu102_platform>>, platform::hp_port_count>
      hp_tie_off_;
  std::unique_ptr<axi::protocol_checker> hpm0_chk_;
  axi::address_router router_;
  platform::axi_timer timer_;
  platform::gic gic_;
  sc_core::sc_vector<sc_core::sc_signal<bool>> irq_f2p_;
  unsigned router_ports_ = 0;
  bool plen_control_bound_ = false, bram_controller_bound_ = false;
};

}  // namespace plensim::system
