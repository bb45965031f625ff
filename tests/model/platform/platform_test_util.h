// Test helpers for the platform modules: an initiator that runs a test body in an SC_THREAD.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

#include "tlm/axi_extension.h"

namespace plensim::test {

class test_initiator : public sc_core::sc_module {
 public:
  tlm_utils::simple_initiator_socket<test_initiator> socket;
  std::function<void(test_initiator&)> body;

  test_initiator(sc_core::sc_module_name name, std::function<void(test_initiator&)> fn)
      : sc_module(name), socket("socket"), body(std::move(fn)) {
    SC_HAS_PROCESS(test_initiator);
    SC_THREAD(run);
  }

  struct result {
    sc_core::sc_time delay;  // annotated completion delay returned by the target
    tlm::tlm_response_status status;
    plensim::axi::axi_extension ext;  // extension after the call (issue_time etc.)
  };

  // One blocking transaction issued at local offset `delay`.
  result transact(tlm::tlm_command cmd, std::uint64_t addr, std::uint8_t* data, unsigned len,
                  const plensim::axi::axi_extension* ext = nullptr,
                  sc_core::sc_time delay = sc_core::SC_ZERO_TIME) {
    tlm::tlm_generic_payload gp;
    gp.set_command(cmd);
    gp.set_address(addr);
    gp.set_data_ptr(data);
    gp.set_data_length(len);
    gp.set_streaming_width(len);
    gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    if (ext) plensim::axi::attach_axi(gp, *ext);
    socket->b_transport(gp, delay);
    result r{delay, gp.get_response_status(), {}};
    if (auto* e = plensim::axi::find_axi(gp)) r.ext = *e;
    return r;
  }

  result read(std::uint64_t addr, unsigned len, const plensim::axi::axi_extension* ext = nullptr,
              sc_core::sc_time delay = sc_core::SC_ZERO_TIME) {
    buffer.assign(len, 0);
    return transact(tlm::TLM_READ_COMMAND, addr, buffer.data(), len, ext, delay);
  }
  result write(std::uint64_t addr, std::vector<std::uint8_t> data, const plensim::axi::axi_extension* ext = nullptr,
               sc_core::sc_time delay = sc_core::SC_ZERO_TIME) {
    buffer = std::move(data);
    return transact(tlm::TLM_WRITE_COMMAND, addr, buffer.data(), static_cast<unsigned>(buffer.size()), ext, delay);
  }
  std::uint32_t read32(std::uint64_t addr, sc_core::sc_time delay, sc_core::sc_time* done = nullptr) {
    std::uint32_t v = 0;
    const auto ext = plensim::axi::make_lite();
    auto r = transact(tlm::TLM_READ_COMMAND, addr, reinterpret_cast<std::uint8_t*>(&v), 4, &ext, delay);
    if (done) *done = r.delay;
    return v;
  }
  sc_core::sc_time write32(std::uint64_t addr, std::uint32_t v, sc_core::sc_time delay) {
    const auto ext = plensim::axi::make_lite();
    return transact(tlm::TLM_WRITE_COMMAND, addr, reinterpret_cast<std::uint8_t*>(&v), 4, &ext, delay).delay;
  }

  std::vector<std::uint8_t> buffer;

 private:
  void run() {
    if (body) body(*this);
  }
};

inline double ns(const sc_core::sc_time& t) { return t.to_seconds() * 1e9; }

// sc_time has 1 ps resolution: every tCK-derived term (0.9375 ns multiples) rounds by
// up to 0.5 ps, so expected nanosecond values are compared within 5 ps.
inline Catch::Detail::Approx approx_ns(double v) { return Catch::Detail::Approx(v).margin(0.005); }

}  // namespace plensim::test
