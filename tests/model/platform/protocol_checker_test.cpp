#include <catch2/catch.hpp>

#include "model/platform/ddr4_controller.h"
#include "platform_test_util.h"
#include "tlm/axi_extension.h"
#include "tlm/protocol_checker.h"

using namespace plensim;

namespace {
struct payload : tlm::tlm_generic_payload {
  payload(std::uint64_t addr, unsigned len, std::uint8_t* data) {
    auto& gp = *this;
    gp.set_command(tlm::TLM_READ_COMMAND);
  gp.set_address(addr);
  gp.set_data_ptr(data);
  gp.set_data_length(len);
  gp.set_streaming_width(len);
  }
};
}  // namespace

TEST_CASE("protocol checker flags a burst that crosses 4 KB", "[platform][axi]") {
  axi::protocol_checker chk("chk", {.bus_width_bytes = 16, .max_burst_beats = 256});
  std::uint8_t data[512] = {};
  // 0x0F80 + 256 B ends at 0x107F: crosses 0x1000. 16 beats of 16 B is otherwise legal.
  payload gp(0x0F80, 256, data);
  axi::attach_axi(gp, axi::make_incr(256, 16));
  const auto v = chk.check_request(gp);
  REQUIRE(v.size() == 1);
  CHECK(v[0].find("4 KB") != std::string::npos);
}

TEST_CASE("protocol checker passes a legal burst", "[platform][axi]") {
  axi::protocol_checker chk("chk", {.bus_width_bytes = 16, .max_burst_beats = 16});
  std::uint8_t data[256] = {};
  payload gp(0x1000, 256, data);
  axi::attach_axi(gp, axi::make_incr(256, 16));
  CHECK(chk.check_request(gp).empty());
}

TEST_CASE("protocol checker flags a burst longer than the socket allows", "[platform][axi]") {
  // PS side is AXI3: 32 beats > 16.
  axi::protocol_checker chk("chk", {.bus_width_bytes = 16, .max_burst_beats = 16});
  std::uint8_t data[512] = {};
  payload gp(0, 512, data);
  axi::attach_axi(gp, axi::make_incr(512, 16));
  CHECK(chk.check_request(gp).size() == 1);
}

TEST_CASE("protocol checker flags a data length that disagrees with the burst length", "[platform][axi]") {
  axi::protocol_checker chk("chk");
  std::uint8_t data[256] = {};
  payload gp(0, 256, data);  // 256 B = 16 beats of 16 B
  auto ext = axi::make_incr(256, 16);
  ext.burst_len_beats = 8;
  axi::attach_axi(gp, ext);
  CHECK(chk.check_request(gp).size() == 1);
}

TEST_CASE("protocol checker flags an AXI-Lite access wider than 32 bit", "[platform][axi]") {
  axi::protocol_checker chk("chk", {.bus_width_bytes = 4, .lite = true});
  std::uint8_t data[8] = {};
  payload gp(0x10, 8, data);
  CHECK(chk.check_request(gp).size() == 1);
}

TEST_CASE("protocol checker flags an unaligned WRAP burst", "[platform][axi]") {
  axi::protocol_checker chk("chk");
  std::uint8_t data[64] = {};
  payload gp(0x08, 64, data);
  auto ext = axi::make_incr(64, 16);
  ext.burst = axi::burst_type::wrap;
  axi::attach_axi(gp, ext);
  CHECK(chk.check_request(gp).size() == 1);
}

namespace {
// A target that forgets to set the response status.
struct forgetful_target : sc_core::sc_module {
  tlm_utils::simple_target_socket<forgetful_target> socket;
  explicit forgetful_target(sc_core::sc_module_name n) : sc_module(n), socket("socket") {
    socket.register_b_transport(this, &forgetful_target::b_transport);
  }
  void b_transport(tlm::tlm_generic_payload&, sc_core::sc_time&) {}
};
}  // namespace

TEST_CASE("protocol checker flags a target that leaves the response unset", "[platform][axi]") {
  axi::protocol_checker chk("chk");
  forgetful_target target("target");
  test::test_initiator init("init", [](test::test_initiator& self) { self.read(0, 16); });
  init.socket.bind(chk.target_socket);
  chk.initiator_socket.bind(target.socket);
  sc_core::sc_start();
  REQUIRE(chk.violations().size() == 1);
  CHECK(chk.violations()[0].find("response") != std::string::npos);
}

TEST_CASE("protocol checker is transparent to a conforming target", "[platform][axi]") {
  axi::protocol_checker chk("chk", {.bus_width_bytes = 16, .max_burst_beats = 16});
  platform::ddr4_controller ddr("ddr");
  sc_core::sc_time d;
  test::test_initiator init("init", [&](test::test_initiator& self) {
    const auto ext = axi::make_incr(64, 16);
    d = self.read(0x40, 64, &ext).delay;
  });
  init.socket.bind(chk.target_socket);
  chk.initiator_socket.bind(ddr.target_socket);
  sc_core::sc_start();
  CHECK(chk.violations().empty());
  CHECK(chk.transactions() == 1);
  CHECK(d > sc_core::SC_ZERO_TIME);
}

TEST_CASE("protocol checker flags a streaming width of 0 and an empty byte-enable array (TLM-2.0 initiator rules)", "[platform][axi][tlm]") {
  axi::protocol_checker chk("chk", {.bus_width_bytes = 16, .max_burst_beats = 16});
  std::uint8_t data[64] = {}, enables[1] = {0xff};
  payload gp(0x1000, 64, data);
  axi::attach_axi(gp, axi::make_incr(64, 16));
  gp.set_streaming_width(0);
  gp.set_byte_enable_ptr(enables);
  gp.set_byte_enable_length(0);
  const auto v = chk.check_request(gp);
  REQUIRE(v.size() == 2);
  CHECK(v[0] == "streaming width 0 at 0x1000");
  CHECK(v[1] == "byte-enable array of length 0 at 0x1000");
}
