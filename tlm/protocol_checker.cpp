#include "tlm/protocol_checker.h"

#include <bit>
#include <sstream>

#include "tlm/axi_extension.h"
#include "tlm/burst_rules.h"

namespace plensim::axi {

protocol_checker::protocol_checker(sc_core::sc_module_name name, protocol_checker_params params)
    : sc_module(name), target_socket("target_socket"), initiator_socket("initiator_socket"), params_(params) {
  target_socket.register_b_transport(this, &protocol_checker::b_transport);
  target_socket.register_transport_dbg(this, &protocol_checker::transport_dbg);
}

std::vector<std::string> protocol_checker::check_request(tlm::tlm_generic_payload& gp) const {
  std::vector<std::string> v;
  const std::uint64_t addr = gp.get_address();
  const std::uint64_t len = gp.get_data_length();
  auto hex = [](std::uint64_t x) {
    std::ostringstream s;
    s << "0x" << std::hex << x;
    return s.str();
  };
  if (len == 0) v.push_back("zero-length transaction at " + hex(addr));
  // Initiator rules of the TLM-2.0 base protocol (IEEE 1666-2011 §14.13-14.15): a streaming width
  // of at least 1, and a byte-enable array, when given, of at least one byte. (A target of this
  // model refuses byte enables and streaming bursts, tlm/base_protocol.h; this says why.)
  if (gp.get_streaming_width() == 0) v.push_back("streaming width 0 at " + hex(addr));
  if (gp.get_byte_enable_ptr() != nullptr && gp.get_byte_enable_length() == 0)
    v.push_back("byte-enable array of length 0 at " + hex(addr));

  axi_extension derived;
  axi_extension* ext = find_axi(gp);
  if (ext == nullptr) {
    if (params_.require_extension) v.push_back("missing axi_extension at " + hex(addr));
    derived = params_.lite ? make_lite() : make_incr(len + addr % params_.bus_width_bytes, params_.bus_width_bytes);
    ext = &derived;
  }

  if (params_.lite || ext->lite) {
    // AXI4-Lite: every transaction is one 32-bit, 32-bit-aligned beat (AXI spec, AXI4-Lite).
    if (ext->burst_len_beats != 1) v.push_back("AXI-Lite burst length != 1 at " + hex(addr));
    if (len != axi_lite_width_bytes) v.push_back("AXI-Lite data length != 4 bytes at " + hex(addr));
    if (addr % axi_lite_width_bytes != 0) v.push_back("AXI-Lite unaligned address " + hex(addr));
    return v;
  }

  const unsigned size = ext->beat_size_bytes;
  const unsigned beats = ext->burst_len_beats;
  if (size == 0 || !std::has_single_bit(size) || size > params_.bus_width_bytes)
    v.push_back("illegal beat size " + std::to_string(size) + " B at " + hex(addr));
  if (beats == 0 || beats > params_.max_burst_beats)
    v.push_back("burst length " + std::to_string(beats) + " outside 1.." + std::to_string(params_.max_burst_beats));
  if (size == 0 || beats == 0 || len == 0) return v;

  switch (ext->burst) {
    case burst_type::incr: {
      const std::uint64_t touched = beats_touched(addr, len, size);
      if (touched != beats)
        v.push_back("data length " + std::to_string(len) + " B needs " + std::to_string(touched) +
                    " beats, AxLEN says " + std::to_string(beats));
      if (crosses_boundary(addr, len, axi_boundary_bytes))
        v.push_back("burst crosses a 4 KB boundary at " + hex(addr) + " (+" + std::to_string(len) + " B)");
      break;
    }
    case burst_type::wrap:
      if (beats != 2 && beats != 4 && beats != 8 && beats != 16)
        v.push_back("WRAP burst length must be 2, 4, 8 or 16");
      if (addr % size != 0) v.push_back("WRAP burst start not aligned to beat size at " + hex(addr));
      if (len != std::uint64_t{beats} * size) v.push_back("WRAP burst data length != beats x size");
      break;
    case burst_type::fixed:
      if (beats > axi3_max_beats) v.push_back("FIXED burst longer than 16 beats");
      if (len > std::uint64_t{beats} * size) v.push_back("FIXED burst data longer than beats x size");
      break;
  }
  return v;
}

void protocol_checker::flag(const std::string& what) {
  const std::string msg = std::string(name()) + ": " + what;
  violations_.push_back(msg);
  if (params_.report_errors) SC_REPORT_ERROR("plensim/axi/protocol_checker", msg.c_str());
}

void protocol_checker::b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) {
  ++transactions_;
  for (const auto& v : check_request(gp)) flag(v);
  gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);  // so an unset response is detectable
  initiator_socket->b_transport(gp, delay);
  if (gp.get_response_status() == tlm::TLM_INCOMPLETE_RESPONSE)
    flag("target returned without setting a response status");
}

unsigned protocol_checker::transport_dbg(tlm::tlm_generic_payload& gp) {
  return initiator_socket->transport_dbg(gp);
}

}  // namespace plensim::axi
