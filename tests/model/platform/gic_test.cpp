// GIC-400 subset: PL->PS interrupt lines.
#include <catch2/catch.hpp>

#include "model/platform/gic.h"

using namespace plensim;
using sc_core::sc_time;
using sc_core::SC_NS;

TEST_CASE("GIC maps IRQ_F2P lines to IDs 121-128 and 136-143", "[platform][gic]") {
  // facts §6 / PG201
  CHECK(platform::gic::id_of_f2p(0) == 121);
  CHECK(platform::gic::id_of_f2p(7) == 128);
  CHECK(platform::gic::id_of_f2p(8) == 136);
  CHECK(platform::gic::id_of_f2p(15) == 143);
}

namespace {
struct gic_bench : sc_core::sc_module {
  platform::gic gic{"gic"};
  sc_core::sc_vector<sc_core::sc_signal<bool>> lines{"line", platform::gic_f2p_lines};
  double raised_ns = -1;
  unsigned acked = 0;
  bool pending_after_ack = true, asserted_after_eoi = true, asserted_before = true;
  bool enable_line;
  explicit gic_bench(sc_core::sc_module_name n, bool enable) : sc_module(n), enable_line(enable) {
    gic.irq_f2p.bind(lines);
    SC_HAS_PROCESS(gic_bench);
    SC_THREAD(pl);
    SC_THREAD(apu);
  }
  void pl() {  // accelerator raises ap_done IRQ on line 0 at 100 ns, drops it at 2 us
    wait(100, SC_NS);
    lines[0].write(true);
    wait(1900, SC_NS);
    lines[0].write(false);
  }
  void apu() {
    if (enable_line) gic.enable(platform::gic::id_of_f2p(0));
    asserted_before = gic.irq_asserted();
    wait(gic.irq_event() | timeout_);
    if (sc_core::sc_time_stamp() >= sc_time(5, sc_core::SC_US)) return;
    raised_ns = sc_core::sc_time_stamp().to_seconds() * 1e9;
    acked = gic.acknowledge();
    pending_after_ack = gic.pending(acked);
    wait(3, sc_core::SC_US);  // ISR clears the source (line low at 2 us)
    gic.end_of_interrupt(acked);
    asserted_after_eoi = gic.irq_asserted();
  }
  sc_core::sc_event timeout_;
  void start_of_simulation() override { timeout_.notify(5, sc_core::SC_US); }
};
}  // namespace

TEST_CASE("GIC raises an enabled PL interrupt after the IRQ latency and clears on acknowledge", "[platform][gic]") {
  gic_bench b("bench", true);
  sc_core::sc_start(10, sc_core::SC_US);
  // Line high at 100 ns + irq latency 500 ns (facts §6, L) = 600 ns.
  CHECK_FALSE(b.asserted_before);
  CHECK(b.raised_ns == Approx(100.0 + platform::gic_params{}.irq_latency_ns));
  CHECK(b.acked == 121);
  CHECK_FALSE(b.pending_after_ack);  // active, no longer pending
  CHECK_FALSE(b.asserted_after_eoi); // source cleared, EOI done
  CHECK(b.gic.interrupts_raised() == 1);
}

TEST_CASE("GIC ignores a disabled line", "[platform][gic]") {
  gic_bench b("bench", false);
  sc_core::sc_start(10, sc_core::SC_US);
  CHECK(b.raised_ns < 0);
  CHECK(b.gic.interrupts_raised() == 0);
}

namespace {
// Lines 0 and 1 high from 100 ns, both enabled; the APU acknowledges twice before and once after
// the EOI of the first, and also writes an EOI of the spurious ID.
struct two_line_bench : sc_core::sc_module {
  platform::gic gic{"gic"};
  sc_core::sc_vector<sc_core::sc_signal<bool>> lines{"line", platform::gic_f2p_lines};
  unsigned first = 0, while_active = 0, after_eoi = 0;
  explicit two_line_bench(sc_core::sc_module_name n) : sc_module(n) {
    gic.irq_f2p.bind(lines);
    SC_HAS_PROCESS(two_line_bench);
    SC_THREAD(run);
  }
  void run() {
    gic.enable(platform::gic::id_of_f2p(0));
    gic.enable(platform::gic::id_of_f2p(1));
    wait(100, SC_NS);
    lines[0].write(true);
    lines[1].write(true);
    wait(gic.irq_event());
    first = gic.acknowledge();
    while_active = gic.acknowledge();
    gic.end_of_interrupt(platform::gic_spurious_id);
    lines[0].write(false);   // the ISR cleared its source
    wait(sc_core::SC_ZERO_TIME);
    gic.end_of_interrupt(first);
    after_eoi = gic.acknowledge();
  }
};
}  // namespace

TEST_CASE("GIC acknowledges no second interrupt of the same priority while one is active", "[platform][gic]") {
  two_line_bench b("bench");
  sc_core::sc_start(10, sc_core::SC_US);
  CHECK(b.first == 121);
  CHECK(b.while_active == platform::gic_spurious_id);   // GICv2: the running priority masks it
  CHECK(b.after_eoi == 122);                            // after the EOI, line 1's ID
}
