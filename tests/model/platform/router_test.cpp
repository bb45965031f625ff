#include <catch2/catch.hpp>

#include <cstring>

#include "model/platform/axi_timer.h"
#include "model/platform/bram_array.h"
#include "platform_test_util.h"
#include "tlm/address_router.h"
#include "tlm/protocol_checker.h"

using namespace plensim;

TEST_CASE("router sends an address to the mapped target as an offset", "[platform][axi]") {
  axi::address_router router("router");
  platform::axi_timer timer("timer");
  platform::bram_array bram("bram", {.depth = 1024, .width_bits = 32});
  axi::protocol_checker chk_in("chk_in", {.bus_width_bytes = 4, .lite = true});
  router.map(0, 0xA0000000, 0x10000, "timer");
  router.map(1, 0xA0010000, 0x1000, "bram");
  router.initiator_socket.bind(timer.s_axi);
  router.initiator_socket.bind(bram.s_port);
  bram.poke(3, 0xCAFEF00D);  // word 3 = byte offset 12
  std::uint32_t got = 0;
  test::test_initiator cpu("cpu", [&](test::test_initiator& self) {
    got = self.read32(0xA001000C, sc_core::SC_ZERO_TIME);
  });
  cpu.socket.bind(chk_in.target_socket);
  chk_in.initiator_socket.bind(router.target_socket);
  sc_core::sc_start();
  CHECK(got == 0xCAFEF00D);
  CHECK(chk_in.violations().empty());
}

TEST_CASE("router answers an unmapped address with TLM_ADDRESS_ERROR_RESPONSE", "[platform][axi]") {
  axi::address_router router("router");
  platform::axi_timer timer("timer");
  router.map(0, 0xA0000000, 0x10000, "timer");
  router.initiator_socket.bind(timer.s_axi);
  tlm::tlm_response_status status = tlm::TLM_OK_RESPONSE;
  test::test_initiator cpu("cpu", [&](test::test_initiator& self) {
    std::uint32_t v = 0;
    const auto ext = axi::make_lite();
    status = self.transact(tlm::TLM_READ_COMMAND, 0xB0000000, reinterpret_cast<std::uint8_t*>(&v), 4, &ext).status;
  });
  cpu.socket.bind(router.target_socket);
  sc_core::sc_start();
  CHECK(status == tlm::TLM_ADDRESS_ERROR_RESPONSE);
  CHECK(router.decode_errors() == 1);
}

TEST_CASE("router does not wrap an access at the top of the address space into a low window", "[platform][axi]") {
  axi::address_router router("router");
  platform::axi_timer timer("timer");
  router.map(0, 0, 0x1000, "timer");
  router.initiator_socket.bind(timer.s_axi);
  tlm::tlm_response_status status = tlm::TLM_OK_RESPONSE;
  test::test_initiator cpu("cpu", [&](test::test_initiator& self) {
    std::uint32_t v = 0;
    const auto ext = axi::make_lite();
    // 0xFFFF_FFFF_FFFF_FFFC + 4 is 0 modulo 2^64, inside [0, 0x1000) if end addresses wrapped
    status = self.transact(tlm::TLM_READ_COMMAND, 0xFFFFFFFFFFFFFFFCull, reinterpret_cast<std::uint8_t*>(&v), 4, &ext).status;
  });
  cpu.socket.bind(router.target_socket);
  sc_core::sc_start();
  CHECK(status == tlm::TLM_ADDRESS_ERROR_RESPONSE);
  CHECK(router.decode_errors() == 1);
}

TEST_CASE("router takes a window that ends at 2^64 and refuses one that overlaps it or runs past it", "[platform][axi]") {
  axi::address_router router("router");
  CHECK_NOTHROW(router.map(0, 0xFFFFFFFFFFFFF000ull, 0x1000, "top"));
  CHECK_THROWS_AS(router.map(1, 0xFFFFFFFFFFFFF800ull, 0x100, "inside"), std::invalid_argument);
  CHECK_THROWS_AS(router.map(1, 0xFFFFFFFFFFFFE000ull, 0x2000, "reaching it"), std::invalid_argument);
  CHECK_THROWS_AS(router.map(1, 0xFFFFFFFFFFFFFF00ull, 0x200, "past the end"), std::invalid_argument);
}
