// BRAM primitives and HLS arrays: resource count, bank mapping, port conflicts.
#include <catch2/catch.hpp>

#include "model/platform/axi_bram_controller.h"
#include "model/platform/bram.h"
#include "model/platform/bram_array.h"
#include "platform_test_util.h"
#include "tlm/protocol_checker.h"

using namespace plensim;
using platform::array_partition;
using platform::bram_array;

TEST_CASE("BRAM cyclic partition factor 4 gives 4 banks and 8 ports per cycle", "[platform][bram]") {
  bram_array a("a", {.depth = 1024, .width_bits = 8, .partition = array_partition::cyclic, .factor = 4});
  CHECK(a.banks() == 4);
  CHECK(a.ports_per_cycle() == 8);  // 2 ports per bank (facts §2, UG1399)
  CHECK(a.bank_of(5) == 1);         // cyclic: i mod 4
  CHECK(a.offset_in_bank(5) == 1);  // i / 4
}

TEST_CASE("BRAM block partition maps contiguous ranges to banks", "[platform][bram]") {
  bram_array a("a", {.depth = 1000, .width_bits = 8, .partition = array_partition::block, .factor = 4});
  CHECK(a.bank_depth() == 250);
  CHECK(a.bank_of(249) == 0);
  CHECK(a.bank_of(250) == 1);
  CHECK(a.offset_in_bank(251) == 1);
}

TEST_CASE("BRAM_18K count of a 512x92 8-bit array is 23", "[platform][bram]") {
  // 512 x 92 = 47,104 bytes, 8 bit wide. Cheapest RAMB18 shape is 2Kx9:
  // ceil(47104 / 2048) = 23 (4Kx4 needs 12 x 2 = 24, 16Kx1 3 x 8 = 24, RAMB36 4Kx9 12 x 2 = 24).
  bram_array a("a", {.depth = 512 * 92, .width_bits = 8});
  CHECK(a.bram18k() == 23);
}

TEST_CASE("BRAM every partition bank costs at least one RAMB18", "[platform][bram]") {
  // 64 x 8 bit fits one RAMB18; cyclic 8 makes 8 banks of 8 words -> 8 BRAM_18K.
  bram_array a("a", {.depth = 64, .width_bits = 8, .partition = array_partition::cyclic, .factor = 8});
  CHECK(a.bram18k() == 8);
}

TEST_CASE("BRAM complete partition uses registers and no BRAM", "[platform][bram]") {
  bram_array a("a", {.depth = 16, .width_bits = 32, .partition = array_partition::complete});
  CHECK(a.banks() == 16);
  CHECK(a.bram18k() == 0);
}

TEST_CASE("BRAM cheapest fit picks 1Kx18 twice for a 1024x32 array", "[platform][bram]") {
  // 1Kx18 RAMB18: 1 x ceil(32/18) = 2; RAMB36 1Kx36: 1 x 2 units = 2 (tie -> RAMB18).
  const auto fit = platform::cheapest_bram_fit(1024, 32);
  CHECK(fit.bram18k == 2);
  CHECK(fit.kind == platform::bram_kind::ramb18);
  // With SDP allowed a 512x72 shape serves 512x64 in one RAMB36 = 2 units, 512x36 x2 RAMB18 = 2 too.
  CHECK(platform::cheapest_bram_fit(512, 64, true).bram18k == 2);
}

TEST_CASE("BRAM port conflict delays the third access to one bank in a cycle", "[platform][bram]") {
  bram_array a("a", {.depth = 1024, .width_bits = 8, .partition = array_partition::cyclic, .factor = 2});
  // Indices 0, 2, 4 all live in bank 0 (cyclic 2); two ports per bank per cycle.
  const auto a0 = a.reserve(0, 10, false);
  const auto a1 = a.reserve(2, 10, false);
  const auto a2 = a.reserve(4, 10, false);
  const auto b0 = a.reserve(1, 10, false);  // bank 1 is free
  CHECK(a0.granted_cycle == 10);
  CHECK(a1.granted_cycle == 10);
  CHECK(a2.granted_cycle == 11);  // pushed one cycle: the conflict that raises II
  CHECK(a2.ready_cycle == 12);    // + 1 cycle read latency (facts §2)
  CHECK(b0.granted_cycle == 10);
  CHECK(a.stats().conflicted_accesses == 1);
}

TEST_CASE("BRAM output register makes the read latency 2 cycles", "[platform][bram]") {
  platform::bram_primitive p({.ports = 2, .read_latency_cycles = 2});
  const auto r = p.reserve(5, false);
  CHECK(r.ready_cycle == 7);
}

TEST_CASE("AXI BRAM controller reads what the accelerator wrote", "[platform][bram]") {
  bram_array arr("arr", {.depth = 256, .width_bits = 32});
  platform::axi_bram_controller ctl("ctl");
  axi::protocol_checker chk("chk", {.bus_width_bytes = 4, .max_burst_beats = 256});
  std::vector<std::uint8_t> got;
  double lat = 0;
  // Accelerator side: direct calls at cycles 0..3.
  for (std::uint64_t i = 0; i < 4; ++i) arr.write(i, 0x11111111u * (i + 1), i);
  test::test_initiator apu("apu", [&](test::test_initiator& self) {
    const auto ext = axi::make_incr(16, 4);
    lat = test::ns(self.read(0, 16, &ext).delay);
    got = self.buffer;
  });
  apu.socket.bind(chk.target_socket);
  chk.initiator_socket.bind(ctl.s_axi);
  ctl.bram_port.bind(arr.s_port);
  sc_core::sc_start();
  REQUIRE(got.size() == 16);
  CHECK(got[0] == 0x11);
  CHECK(got[12] == 0x44);
  // 2 controller cycles, then 4 words one per cycle (cycles 2..5), last ready at 6: 30 ns.
  CHECK(lat == test::approx_ns(30.0));
  CHECK(chk.violations().empty());
}
