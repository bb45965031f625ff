#include "tlm/address_router.h"

#include <stdexcept>

namespace plensim::axi {

address_router::address_router(sc_core::sc_module_name name)
    : sc_module(name), target_socket("target_socket"), initiator_socket("initiator_socket") {
  target_socket.register_b_transport(this, &address_router::b_transport);
  target_socket.register_transport_dbg(this, &address_router::transport_dbg);
}

void address_router::map(unsigned socket_index, std::uint64_t base, std::uint64_t size_bytes,
                         std::string label) {
  if (size_bytes == 0) throw std::invalid_argument("address_router::map: empty range");
  const std::uint64_t last = base + (size_bytes - 1);   // inclusive, so a window may end at 2^64
  if (last < base) throw std::invalid_argument("address_router::map: range past the end of the 64-bit address space");
  for (const auto& r : ranges_)
    if (base <= r.base + (r.size_bytes - 1) && r.base <= last)
      throw std::invalid_argument("address_router::map: overlapping ranges");
  ranges_.push_back({socket_index, base, size_bytes, std::move(label)});
}

const address_router::range* address_router::decode(std::uint64_t addr, std::uint64_t len) const {
  // Offsets within the window, not end addresses, so nothing wraps at the top of the address space.
  for (const auto& r : ranges_)
    if (addr >= r.base && addr - r.base < r.size_bytes && len <= r.size_bytes - (addr - r.base)) return &r;
  return nullptr;
}

void address_router::b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) {
  const std::uint64_t addr = gp.get_address();
  const range* r = decode(addr, gp.get_data_length());
  if (r == nullptr || r->socket_index >= static_cast<unsigned>(initiator_socket.size())) {
    ++decode_errors_;
    gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  gp.set_address(addr - r->base);
  initiator_socket[r->socket_index]->b_transport(gp, delay);
  gp.set_address(addr);
}

unsigned address_router::transport_dbg(tlm::tlm_generic_payload& gp) {
  const std::uint64_t addr = gp.get_address();
  const range* r = decode(addr, gp.get_data_length());
  if (r == nullptr || r->socket_index >= static_cast<unsigned>(initiator_socket.size())) {
    gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return 0;
  }
  gp.set_address(addr - r->base);
  const unsigned n = initiator_socket[r->socket_index]->transport_dbg(gp);
  gp.set_address(addr);
  return n;
}

}  // namespace plensim::axi
