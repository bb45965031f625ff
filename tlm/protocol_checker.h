// Pass-through AXI protocol checker: put it between any initiator and target socket.
// It checks each transaction against the AXI rules before forwarding (burst length and
// size against the data length, 4 KB crossing, WRAP alignment, AXI4-Lite single 32-bit
// beat), the TLM-2.0 initiator rules for the streaming width and the byte-enable array, and,
// after the target returns, that a response status was set.
// Violations are recorded (and optionally raised as SC_REPORT_ERROR); traffic is unchanged.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

namespace plensim::axi {

struct protocol_checker_params {
  unsigned bus_width_bytes = 16;  // widest legal beat (facts §4: HP ports 128 bit)
  unsigned max_burst_beats = 256; // AXI4 INCR limit; 16 on PS-side (AXI3) sockets (facts §4)
  bool lite = false;              // socket is AXI4-Lite (facts §10 axil.width 32 bit)
  bool require_extension = false; // without one, a payload is taken as INCR at bus width
  bool report_errors = false;     // also SC_REPORT_ERROR on each violation
};

class protocol_checker : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<protocol_checker> target_socket;       // from the initiator
  tlm_utils::simple_initiator_socket<protocol_checker> initiator_socket; // to the target

  protocol_checker(sc_core::sc_module_name name, protocol_checker_params params = {});

  // Rule check of one payload before it is sent (pure; used by b_transport).
  std::vector<std::string> check_request(tlm::tlm_generic_payload& gp) const;

  const std::vector<std::string>& violations() const { return violations_; }
  std::uint64_t transactions() const { return transactions_; }
  const protocol_checker_params& params() const { return params_; }

 private:
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  unsigned transport_dbg(tlm::tlm_generic_payload& gp);
  void flag(const std::string& what);

  protocol_checker_params params_;
  std::vector<std::string> violations_;
  std::uint64_t transactions_ = 0;
};

}  // namespace plensim::axi
