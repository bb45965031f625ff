#include "model/platform/axi_bram_controller.h"

#include "tlm/base_protocol.h"

namespace plensim::platform {

axi_bram_controller::axi_bram_controller(sc_core::sc_module_name name, axi_bram_controller_params params)
    : sc_module(name),
      s_axi("s_axi"),
      bram_port("bram_port"),
      p_(params),
      cycle_(1000.0 / params.clock_mhz, sc_core::SC_NS) {
  s_axi.register_b_transport(this, &axi_bram_controller::b_transport);
  s_axi.register_transport_dbg(this, &axi_bram_controller::transport_dbg);
}

void axi_bram_controller::b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) {
  if (axi::refuse_unsupported_attributes(gp)) return;   // not an access: not counted
  delay += cycle_ * (gp.is_read() ? p_.read_latency_cycles : p_.write_latency_cycles);
  bram_port->b_transport(gp, delay);  // the array books its port cycle by cycle
  (gp.is_read() ? stats_.reads : stats_.writes)++;
  stats_.bytes += gp.get_data_length();
}

}  // namespace plensim::platform
