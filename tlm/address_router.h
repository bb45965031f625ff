// Address-map router: one target socket in, N initiator sockets out, chosen by address
// range. The forwarded address is the offset inside the range (restored on return), like an
// AXI interconnect master port with a base address. Unmapped addresses get
// TLM_ADDRESS_ERROR_RESPONSE (AXI DECERR). Adds no delay: latency belongs to the fabric model.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/multi_passthrough_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

namespace plensim::axi {

class address_router : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<address_router> target_socket;
  tlm_utils::multi_passthrough_initiator_socket<address_router> initiator_socket;

  explicit address_router(sc_core::sc_module_name name);

  // Route [base, base + size_bytes) to initiator_socket[socket_index] (binding order).
  void map(unsigned socket_index, std::uint64_t base, std::uint64_t size_bytes, std::string label = {});

  struct range {
    unsigned socket_index;
    std::uint64_t base;
    std::uint64_t size_bytes;
    std::string label;
  };
  const std::vector<range>& ranges() const { return ranges_; }
  std::uint64_t decode_errors() const { return decode_errors_; }

 private:
  const range* decode(std::uint64_t addr, std::uint64_t len) const;
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  unsigned transport_dbg(tlm::tlm_generic_payload& gp);

  std::vector<range> ranges_;
  std::uint64_t decode_errors_ = 0;
};

}  // namespace plensim::axi
