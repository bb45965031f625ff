// AXI Timer (PG079) over AXI4-Lite.
#include <catch2/catch.hpp>

#include "model/platform/axi_timer.h"
#include "platform_test_util.h"
#include "tlm/protocol_checker.h"

using namespace plensim;
namespace reg = platform::axi_timer_reg;
using sc_core::sc_time;
using sc_core::SC_NS;

namespace {
struct timer_bench {
  platform::axi_timer timer{"axi_timer_0"};
  axi::protocol_checker chk{"chk", {.bus_width_bytes = 4, .lite = true}};
  test::test_initiator cpu;
  explicit timer_bench(std::function<void(test::test_initiator&)> body) : cpu("cpu", std::move(body)) {
    cpu.socket.bind(chk.target_socket);
    chk.initiator_socket.bind(timer.s_axi);
  }
};
}  // namespace

TEST_CASE("AXI-Lite timer read counts PL cycles since the start", "[platform][timer]") {
  std::uint32_t count = 0;
  timer_bench b([&](test::test_initiator& self) {
    self.write32(reg::tlr0, 0, sc_time(0, SC_NS));
    self.write32(reg::tcsr0, reg::load, sc_time(0, SC_NS));  // TCR0 <- TLR0
    self.write32(reg::tcsr0, reg::ent, sc_time(0, SC_NS));   // start (takes effect after 2 cycles: 10 ns)
    count = self.read32(reg::tcr0, sc_time(1000, SC_NS));     // sampled at 1000 + 10 ns
  });
  sc_core::sc_start();
  // Start at tick 2 (10 ns), sample at tick 202 (1010 ns): 200 ticks of 5 ns (facts §7).
  CHECK(count == 200);
  CHECK(b.chk.violations().empty());
}

TEST_CASE("AXI-Lite timer stop freezes the count", "[platform][timer]") {
  std::uint32_t count = 0;
  timer_bench b([&](test::test_initiator& self) {
    self.write32(reg::tcsr0, reg::ent, sc_time(0, SC_NS));    // runs from tick 2
    self.write32(reg::tcsr0, 0, sc_time(500, SC_NS));         // stops at tick 102
    count = self.read32(reg::tcr0, sc_time(2000, SC_NS));
  });
  sc_core::sc_start();
  CHECK(count == 100);
}

TEST_CASE("AXI-Lite timer cascade forms a 64-bit counter", "[platform][timer]") {
  std::uint32_t lo = 0, hi = 0;
  timer_bench b([&](test::test_initiator& self) {
    self.write32(reg::tlr0, 0xFFFFFFFFu, sc_time(0, SC_NS));
    self.write32(reg::tlr1, 0x1u, sc_time(0, SC_NS));
    self.write32(reg::tcsr0, reg::casc | reg::load, sc_time(0, SC_NS));  // 0x1_FFFFFFFF
    self.write32(reg::tcsr0, reg::casc | reg::ent, sc_time(0, SC_NS));   // runs from tick 2
    lo = self.read32(reg::tcr0, sc_time(50, SC_NS));   // tick 12: +10
    hi = self.read32(reg::tcr1, sc_time(50, SC_NS));
  });
  sc_core::sc_start();
  // 0x1_FFFFFFFF + 10 = 0x2_00000009
  CHECK(lo == 9);
  CHECK(hi == 2);
}

TEST_CASE("AXI-Lite timer ENALL in TCSR0 starts both timers and reads back in both TCSRs", "[platform][timer]") {
  std::uint32_t count0 = 0, count1 = 0, tcsr1 = 0;
  timer_bench b([&](test::test_initiator& self) {
    self.write32(reg::tlr1, 100, sc_time(0, SC_NS));
    self.write32(reg::tcsr1, reg::load, sc_time(0, SC_NS));   // TCR1 <- 100
    self.write32(reg::tcsr1, 0, sc_time(0, SC_NS));
    self.write32(reg::tcsr0, reg::enall, sc_time(0, SC_NS));   // both run from tick 2 (10 ns)
    count0 = self.read32(reg::tcr0, sc_time(1000, SC_NS));      // tick 202
    count1 = self.read32(reg::tcr1, sc_time(1000, SC_NS));
    tcsr1 = self.read32(reg::tcsr1, sc_time(1000, SC_NS));
  });
  sc_core::sc_start();
  CHECK(count0 == 200);
  CHECK(count1 == 100 + 200);
  CHECK((tcsr1 & (reg::ent | reg::enall)) == (reg::ent | reg::enall));
}

TEST_CASE("AXI-Lite timer ENALL written in TCSR1 starts timer 0 too", "[platform][timer]") {
  std::uint32_t count0 = 0;
  timer_bench b([&](test::test_initiator& self) {
    self.write32(reg::tcsr1, reg::enall, sc_time(0, SC_NS));   // from tick 2
    count0 = self.read32(reg::tcr0, sc_time(500, SC_NS));       // tick 102
  });
  sc_core::sc_start();
  CHECK(count0 == 100);
}

TEST_CASE("AXI-Lite timer in generate mode without ARHT holds at the terminal count and sets TINT", "[platform][timer]") {
  std::uint32_t count = 0, tcsr = 0, tcsr_cleared = 0;
  timer_bench b([&](test::test_initiator& self) {
    self.write32(reg::tlr0, 0xFFFFFFF0u, sc_time(0, SC_NS));
    self.write32(reg::tcsr0, reg::load, sc_time(0, SC_NS));
    self.write32(reg::tcsr0, reg::ent, sc_time(0, SC_NS));     // from tick 2: 0xFFFFFFFF at tick 17, carry at 18
    count = self.read32(reg::tcr0, sc_time(1000, SC_NS));
    tcsr = self.read32(reg::tcsr0, sc_time(1000, SC_NS));
    self.write32(reg::tcsr0, reg::ent | reg::tint, sc_time(1000, SC_NS));   // write 1 to clear
    tcsr_cleared = self.read32(reg::tcsr0, sc_time(1000, SC_NS));
  });
  sc_core::sc_start();
  CHECK(count == 0xFFFFFFFFu);   // PG079 generate mode, ARHT 0: the counter stops at the carry
  CHECK((tcsr & reg::tint) != 0);
  CHECK((tcsr_cleared & reg::tint) == 0);
}

TEST_CASE("AXI-Lite timer in generate mode with ARHT reloads TLR at the carry and counts on", "[platform][timer]") {
  std::uint32_t count = 0;
  timer_bench b([&](test::test_initiator& self) {
    self.write32(reg::tlr0, 0xFFFFFFF0u, sc_time(0, SC_NS));
    self.write32(reg::tcsr0, reg::load, sc_time(0, SC_NS));
    self.write32(reg::tcsr0, reg::ent | reg::arht, sc_time(0, SC_NS));
    count = self.read32(reg::tcr0, sc_time(200, SC_NS));   // tick 42 = 40 ticks after the start
  });
  sc_core::sc_start();
  // A period of 16 ticks (0xFFFFFFF0..0xFFFFFFFF): 40 ticks = 2 periods + 8
  CHECK(count == 0xFFFFFFF0u + 8);
}

TEST_CASE("AXI-Lite timer counting down without ARHT holds at 0 after the borrow", "[platform][timer]") {
  std::uint32_t count = 0;
  timer_bench b([&](test::test_initiator& self) {
    self.write32(reg::tlr0, 3, sc_time(0, SC_NS));
    self.write32(reg::tcsr0, reg::load | reg::udt, sc_time(0, SC_NS));
    self.write32(reg::tcsr0, reg::ent | reg::udt, sc_time(0, SC_NS));
    count = self.read32(reg::tcr0, sc_time(500, SC_NS));
  });
  sc_core::sc_start();
  CHECK(count == 0);
}

TEST_CASE("AXI-Lite timer with LOAD set takes a new TLR into the counter", "[platform][timer]") {
  std::uint32_t count = 0;
  timer_bench b([&](test::test_initiator& self) {
    self.write32(reg::tcsr0, reg::load, sc_time(0, SC_NS));
    self.write32(reg::tlr0, 5000, sc_time(0, SC_NS));   // PG079: LOAD loads TLR while it is set
    self.write32(reg::tcsr0, reg::ent, sc_time(0, SC_NS));
    count = self.read32(reg::tcr0, sc_time(0, SC_NS));
  });
  sc_core::sc_start();
  CHECK(count == 5000);
}
