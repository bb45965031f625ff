// S_AXI_HPn_FPD port: slicing, outstanding limit, latency composition, no early BRESP.
#include <catch2/catch.hpp>

#include <memory>

#include "model/platform/axi_interconnect.h"
#include "model/platform/ddr4_controller.h"
#include "model/platform/hp_port.h"
#include "platform_test_util.h"
#include "tlm/protocol_checker.h"

using namespace plensim;
using test::approx_ns;
using test::ns;

namespace {
// PL master -> checker (AXI4) -> HP0 -> checker (AXI3) -> interconnect -> checker -> DDR.
struct hp_bench {
  platform::hp_port hp;
  platform::axi_interconnect ic{"ic"};
  platform::ddr4_controller ddr{"ddr"};
  axi::protocol_checker chk_pl{"chk_pl", {.bus_width_bytes = 16, .max_burst_beats = 256, .require_extension = true}};
  axi::protocol_checker chk_ps{"chk_ps", {.bus_width_bytes = 16, .max_burst_beats = 16, .require_extension = true}};
  axi::protocol_checker chk_ddr{"chk_ddr", {.bus_width_bytes = 16, .max_burst_beats = 16}};
  test::test_initiator pl;
  explicit hp_bench(std::function<void(test::test_initiator&)> body, platform::hp_port_params params = {})
      : hp("S_AXI_HP0_FPD", params), pl("pl", std::move(body)) {
    pl.socket.bind(chk_pl.target_socket);
    chk_pl.initiator_socket.bind(hp.s_axi);
    hp.m_axi_ps.bind(chk_ps.target_socket);
    chk_ps.initiator_socket.bind(ic.s_axi_hp0_fpd);
    ic.ddr.bind(chk_ddr.target_socket);
    chk_ddr.initiator_socket.bind(ddr.target_socket);
  }
  bool clean() const { return chk_pl.violations().empty() && chk_ps.violations().empty() && chk_ddr.violations().empty(); }
};
const platform::hp_port_params HP{};
const platform::ddr4_params D{};
const platform::axi_interconnect_params IC{};
}  // namespace

TEST_CASE("HP port slices a 256-beat PL burst into 16 AXI3 bursts", "[platform][hp]") {
  hp_bench b([](test::test_initiator& self) {
    const auto ext = axi::make_incr(4096, 16);
    self.read(0x100000, 4096, &ext);
  });
  sc_core::sc_start();
  // facts §4: 256 beats / 16 = 16 PS bursts, each seen by the AXI3 checker.
  CHECK(b.hp.stats().ps_bursts == 16);
  CHECK(b.chk_ps.transactions() == 16);
  CHECK(b.hp.stats().read_busy_cycles == 256);
  CHECK(b.clean());
}

namespace {
// One idle 256 B (16-beat) read from the AR issue to its last R beat, ns. It runs the simulation,
// so a test case calls it once.
double idle_slice_read_latency_ns() {
  double lat = 0;
  hp_bench b([&](test::test_initiator& self) {
    const auto ext = axi::make_incr(256, 16);
    lat = ns(self.read(0x100000, 256, &ext).delay);
  });
  sc_core::sc_start();
  CHECK(b.clean());
  return lat;
}
const double kCycleNs = 1000.0 / HP.clock_mhz;      // 5 ns
const double kXpiNs = 1000.0 / IC.xpi_clock_mhz;    // 1.875 ns
// An idle row-miss read's first DRAM data, from the AR issue: AFI request (8 PL cycles, 40),
// XPI arbitration (1.875), controller overhead (28.125), tRCD + CL (28.125) = 98.125 ns.
const double kFirstDataNs = HP.afi_request_latency_cycles * kCycleNs + IC.xpi_arbitration_cycles * kXpiNs +
                            D.ctrl_phy_overhead_ns + (D.trcd_cycles + D.cl_cycles) * D.tck_ns;
}  // namespace

TEST_CASE("HP port idle read latency is AFI + XPI + DRAM miss to the first data + one XPI beat + AFI + 16 beats", "[platform][hp]") {
  // The XPI's first beat one XPI cycle after the first data (100) -> +8 PL cycles back (140) ->
  // 16 R beats (80). The beats pass on as they come: the XPI's 16 beats (30 ns) and the DRAM's
  // 4 BL8 (20.625 ns) are faster than the 80 ns of R beats.
  const double expect = kFirstDataNs + kXpiNs + HP.afi_response_latency_cycles * kCycleNs + 16 * kCycleNs;
  REQUIRE(expect == Approx(220.0));
  CHECK(idle_slice_read_latency_ns() == approx_ns(expect));  // first beat at 145 ns (facts §4 estimate ~150 ns)
}

TEST_CASE("HP port passes a slice's R beats on before its last PS beat has arrived", "[platform][hp]") {
  // Store-and-forward would start the 16 R beats only after the XPI's last beat: 128.125 ns
  // (first data 98.125 + 16 XPI beats of 1.875) + 40 ns back, then 80 ns of beats = 248.125 ns.
  const double store_and_forward = kFirstDataNs + 16 * kXpiNs + HP.afi_response_latency_cycles * kCycleNs + 16 * kCycleNs;
  REQUIRE(store_and_forward == Approx(248.125));
  CHECK(idle_slice_read_latency_ns() < store_and_forward - 20.0);
}

TEST_CASE("HP port: the 9th concurrent read waits for a completion", "[platform][hp]") {
  std::vector<test::test_initiator::result> r;
  hp_bench b([&](test::test_initiator& self) {
    const auto ext = axi::make_incr(256, 16);
    for (int i = 0; i < 9; ++i) r.push_back(self.read(0x100000 + 256 * i, 256, &ext));  // all at t = 0
  });
  sc_core::sc_start();
  REQUIRE(r.size() == 9);
  // facts §4: 8-deep read command queue. Requests 1..8 are accepted at 0; the 9th only when
  // the earliest of them completes (the 1st: R beats leave in order), at the PL edge it completes
  // on: 220 ns (the idle read above; the completion comes out 1 ps late from the 533.33 MHz XPI
  // period's rounding, within the thousandth of a cycle that counts as on the edge).
  for (int i = 0; i < 8; ++i) CHECK(r[static_cast<std::size_t>(i)].ext.issue_time == sc_core::SC_ZERO_TIME);
  CHECK(ns(r[0].delay) == Approx(220.0).margin(0.005));
  CHECK(r[8].ext.issue_time == sc_core::sc_time(220, sc_core::SC_NS));
  CHECK(r[8].ext.issue_time > sc_core::SC_ZERO_TIME);
  CHECK(b.hp.stats().max_outstanding_reads == 8);
  CHECK(b.clean());
}

TEST_CASE("HP port takes a command that arrives between PL clock edges at the next edge", "[platform][hp]") {
  // ARVALID is sampled on a rising edge of the 200 MHz PL clock (5 ns): a read handed over at
  // 2 ns is accepted at 5 ns, and its completion is the idle read's 220 ns later, 225 ns.
  test::test_initiator::result r;
  hp_bench b([&](test::test_initiator& self) {
    const auto ext = axi::make_incr(256, 16);
    r = self.read(0x100000, 256, &ext, sc_core::sc_time(2, sc_core::SC_NS));
  });
  sc_core::sc_start();
  CHECK(r.ext.issue_time == sc_core::sc_time(5, sc_core::SC_NS));
  CHECK(ns(r.delay) == Approx(225.0).margin(0.005));
  CHECK(b.clean());
}

TEST_CASE("HP port: a command a few ps after an edge is taken on that edge and counts no accept wait", "[platform][hp]") {
  // 5.002 ns lies within the edge tolerance (a thousandth of the 5 ns cycle, 5 ps) of the 5 ns
  // edge: it is taken there, and the command-queue wait is 0, not 5 ns - 5.002 ns wrapped around.
  test::test_initiator::result r;
  hp_bench b([&](test::test_initiator& self) {
    const auto ext = axi::make_incr(256, 16);
    r = self.read(0x100000, 256, &ext, sc_core::sc_time(5002, sc_core::SC_PS));
  });
  sc_core::sc_start();
  CHECK(r.ext.issue_time == sc_core::sc_time(5, sc_core::SC_NS));
  CHECK(b.hp.stats().accept_wait_total == sc_core::SC_ZERO_TIME);
}

TEST_CASE("HP port write completes only with the DDR write response (no early BRESP)", "[platform][hp]") {
  double lat = 0;
  hp_bench b([&](test::test_initiator& self) {
    const auto ext = axi::make_incr(256, 16);
    lat = ns(self.write(0x100000, std::vector<std::uint8_t>(256, 1), &ext).delay);
  });
  sc_core::sc_start();
  const double cyc = 1000.0 / HP.clock_mhz;
  const double xpi = 1000.0 / IC.xpi_clock_mhz;
  // 16 W beats (80) -> AW +8 cycles (40) -> XPI carries 256 B: (16 + 1) x 1.875 -> DDR: overhead,
  // miss tRCD + CWL, 4 BL8 of one bank = 3 x tCCD_L + 4 = 22 tCK -> BRESP back +8 cycles (40):
  // 267.8 ns, handed to the PL on its next clock edge, 270 ns
  const double bresp_back = 16 * cyc + HP.afi_request_latency_cycles * cyc + (16 + IC.xpi_arbitration_cycles) * xpi +
                            D.ctrl_phy_overhead_ns + (D.trcd_cycles + D.cwl_cycles + 3 * D.tccd_l_cycles + 4) * D.tck_ns +
                            HP.afi_response_latency_cycles * cyc;
  REQUIRE(bresp_back == Approx(267.81).margin(0.01));
  CHECK(lat == approx_ns(270.0));
  CHECK(b.ddr.stats().bytes_written == 256);
  CHECK(b.clean());
}

TEST_CASE("HP port streams a 4 KB read at close to 1 beat per PL cycle", "[platform][hp]") {
  double lat = 0;
  hp_bench b([&](test::test_initiator& self) {
    const auto ext = axi::make_incr(4096, 16);
    lat = ns(self.read(0x200000, 4096, &ext).delay);
  });
  sc_core::sc_start();
  // 256 beats at 5 ns = 1280 ns of R channel; the first slice's latency (220 ns idle, above)
  // minus its own 80 ns of beats comes on top once: 1420 ns. Slicing must not add per-slice gaps.
  CHECK(lat >= 1280.0 + 140.0);
  CHECK(lat < 1280.0 + 200.0);
  CHECK(b.hp.stats().bytes_read == 4096);
}

namespace {
// DDR4 address map (ddr4_controller.h): bank group in bits 14:13, row from bit 17.
constexpr std::uint64_t kBank0Row0 = 0x0, kBank0Row1 = 0x20000, kGroup1Row0 = 0x2000;

// Two 64-byte reads issued back to back at 1 us, after rows 0 of bank 0 and of bank group 1 were
// opened: the first conflicts in bank 0 (PRE + ACT + CL), the second hits the open row of group 1
// (CL only), so its data is ready first.
std::vector<test::test_initiator::result> conflict_then_hit(std::uint32_t first_id, std::uint32_t second_id,
                                                            platform::hp_port_stats& stats) {
  std::vector<test::test_initiator::result> r;
  hp_bench b([&](test::test_initiator& self) {
    const auto prime_bank0 = axi::make_incr(64, 16, 7), prime_group1 = axi::make_incr(64, 16, 8);
    self.read(kBank0Row0, 64, &prime_bank0);
    self.read(kGroup1Row0, 64, &prime_group1);
    const sc_core::sc_time later(1, sc_core::SC_US);
    const auto first = axi::make_incr(64, 16, first_id), second = axi::make_incr(64, 16, second_id);
    r.push_back(self.read(kBank0Row1, 64, &first, later));
    r.push_back(self.read(kGroup1Row0 + 64, 64, &second, later));
  });
  sc_core::sc_start();
  CHECK(b.clean());
  stats = b.hp.stats();
  return r;
}
}  // namespace

TEST_CASE("HP port: a read of another ID returns before an earlier read that waits for its row", "[platform][hp][id]") {
  platform::hp_port_stats stats;
  const auto r = conflict_then_hit(0, 1, stats);
  REQUIRE(r.size() == 2);
  // the row hit saves tRP + tRCD = 30 tCK (28.1 ns) on the conflict; its 4 R beats go first
  CHECK(r[1].delay < r[0].delay);
  CHECK(stats.responses_held_for_order == 0);
}

TEST_CASE("HP port: a read of the same ID returns only after the earlier read's last beat", "[platform][hp][id]") {
  platform::hp_port_stats stats;
  const auto r = conflict_then_hit(0, 0, stats);
  REQUIRE(r.size() == 2);
  // AXI ordering (IHI0022): read data of one ID in issue order, so the hit's 4 beats (20 ns) follow
  // the conflict's last beat
  const sc_core::sc_time beat(1000.0 / HP.clock_mhz, sc_core::SC_NS);
  CHECK(r[1].delay == r[0].delay + 4 * beat);
  CHECK(stats.responses_held_for_order == 1);
  CHECK(stats.order_hold_total > sc_core::SC_ZERO_TIME);
}

TEST_CASE("HP port: the slices of one long read on an idle port are not counted as held for AXI order", "[platform][hp][id]") {
  // 4 KB in 16 B beats: 16 PS slices of 16 beats, whose R beats queue on the R channel one slice
  // after the other. No other read of the ID is in flight, so nothing is held for order.
  platform::hp_port_stats stats;
  hp_bench b([&](test::test_initiator& self) {
    const auto ext = axi::make_incr(4096, 16, 0);
    self.read(kBank0Row0, 4096, &ext);
  });
  sc_core::sc_start();
  CHECK(b.clean());
  CHECK(b.hp.stats().ps_bursts == 16);
  CHECK(b.hp.stats().responses_held_for_order == 0);
  CHECK(b.hp.stats().order_hold_total == sc_core::SC_ZERO_TIME);
}

TEST_CASE("HP port: a burst whose beat size is 0 gets a burst error instead of a division by zero", "[platform][hp]") {
  tlm::tlm_response_status status = tlm::TLM_INCOMPLETE_RESPONSE;
  hp_bench b([&](test::test_initiator& self) {
    auto ext = axi::make_incr(64, 16, 0);
    ext.beat_size_bytes = 0;
    status = self.read(kBank0Row0, 64, &ext).status;
  });
  sc_core::sc_start();
  CHECK(status == tlm::TLM_BURST_ERROR_RESPONSE);
  CHECK_FALSE(b.clean());   // the PL-side checker names the malformed burst
}

namespace {
// A 1 KB read in 4 B beats (256 PL beats) with the given AxCACHE: the port's statistics, and
// how long HP0's XPI carried it.
struct narrow_read_result {
  platform::hp_port_stats port;
  sc_core::sc_time xpi_busy;
};
narrow_read_result narrow_read(std::uint8_t cache) {
  narrow_read_result r;
  hp_bench b([&](test::test_initiator& self) {
    auto ext = axi::make_incr(1024, 4, 0);
    ext.cache = cache;
    self.read(kBank0Row0, 1024, &ext);
  });
  sc_core::sc_start();
  CHECK(b.clean());
  r.port = b.hp.stats();
  r.xpi_busy = b.ic.stats().xpi_busy[platform::axi_interconnect_params{}.xpi_of_hp[0]];
  return r;
}
// XPI time of `bursts` bursts of 16 beats each: a beat and the arbitration per burst, in XPI cycles.
sc_core::sc_time xpi_time(int bursts) {
  const platform::axi_interconnect_params ic;
  return sc_core::sc_time(1000.0 / ic.xpi_clock_mhz, sc_core::SC_NS) * static_cast<double>(bursts * (16 + ic.xpi_arbitration_cycles));
}
}  // namespace

TEST_CASE("HP port: a modifiable narrow burst is packed into the PS side's 128-bit beats (upsizing)", "[platform][hp]") {
  // AxCACHE[1] = 1 (facts §4): 1024 B are 64 PS beats of 16 B, so 4 AXI3 bursts of 16 on the XPI;
  // the PL side still takes its 256 beats of 4 B.
  const narrow_read_result r = narrow_read(0b0011);
  CHECK(r.port.ps_bursts == 4);
  CHECK(r.port.read_busy_cycles == 256);
  CHECK(r.xpi_busy == xpi_time(4));
}

TEST_CASE("HP port: a narrow burst that may not be modified takes a PS beat per PL beat (expansion)", "[platform][hp]") {
  // AxCACHE[1] = 0: each 4 B beat is a 128-bit PS beat of its own, 256 of them in 16 AXI3 bursts.
  const narrow_read_result r = narrow_read(0b0000);
  CHECK(r.port.ps_bursts == 16);
  CHECK(r.port.read_busy_cycles == 256);
  CHECK(r.xpi_busy == xpi_time(16));
}

TEST_CASE("HP port: a read that crosses a 16 B line takes the two XPI beats it touches", "[platform][hp]") {
  // 8 B at offset 12 in 16 B beats: bytes 12-15 and 16-19, two beats (not 8 / 16 rounded up to one).
  hp_bench b([&](test::test_initiator& self) {
    const auto ext = axi::make_incr(8, 16, 0);
    self.read(kBank0Row0 + 12, 8, &ext);
  });
  sc_core::sc_start();
  const platform::axi_interconnect_params ic;
  CHECK(b.ic.stats().xpi_busy[ic.xpi_of_hp[0]] ==
        sc_core::sc_time(1000.0 / ic.xpi_clock_mhz, sc_core::SC_NS) * static_cast<double>(2 + ic.xpi_arbitration_cycles));
}

TEST_CASE("HP port: a write response of the same ID comes after the earlier write's", "[platform][hp][id]") {
  std::vector<test::test_initiator::result> r;
  hp_bench b([&](test::test_initiator& self) {
    const auto long_ext = axi::make_incr(4096, 16, 3);
    const auto short_ext = axi::make_incr(16, 16, 3);
    r.push_back(self.write(0x100000, std::vector<std::uint8_t>(4096, 1), &long_ext));
    r.push_back(self.write(0x200000, std::vector<std::uint8_t>(16, 2), &short_ext));
  });
  sc_core::sc_start();
  REQUIRE(r.size() == 2);
  CHECK(r[1].delay >= r[0].delay);   // BRESP in issue order for one ID
  CHECK(b.clean());
}

namespace {
// 256-byte reads with the given IDs, all issued at t = 0 to addresses 64 KiB apart, on a port
// that allows max_ids unique IDs in flight.
std::vector<test::test_initiator::result> reads_with_ids(unsigned max_ids, const std::vector<std::uint32_t>& ids) {
  std::vector<test::test_initiator::result> r;
  platform::hp_port_params params;
  params.max_ids = max_ids;
  hp_bench b(
      [&](test::test_initiator& self) {
        for (std::size_t i = 0; i < ids.size(); ++i) {
          const auto ext = axi::make_incr(256, 16, ids[i]);
          r.push_back(self.read(0x100000 + 0x10000 * i, 256, &ext));
        }
      },
      params);
  sc_core::sc_start();
  CHECK(b.clean());
  return r;
}
}  // namespace

TEST_CASE("HP port: with max_ids 2 a read of a third ID waits for the first of the two to complete", "[platform][hp][id]") {
  const auto r = reads_with_ids(2, {0, 1, 2});
  REQUIRE(r.size() == 3);
  CHECK(r[0].ext.issue_time == sc_core::SC_ZERO_TIME);
  CHECK(r[1].ext.issue_time == sc_core::SC_ZERO_TIME);
  // facts §4 limits the unique IDs in flight; the third ID is accepted at the PL edge on which
  // the first read completes (220 ns, as the 9th read of the command-queue test)
  CHECK(ns(std::min(r[0].delay, r[1].delay)) == Approx(220.0).margin(0.005));
  CHECK(r[2].ext.issue_time == sc_core::sc_time(220, sc_core::SC_NS));
}

TEST_CASE("HP port: with max_ids 1 a read of the ID already in flight is accepted at once", "[platform][hp][id]") {
  const auto r = reads_with_ids(1, {5, 5});
  REQUIRE(r.size() == 2);
  CHECK(r[1].ext.issue_time == sc_core::SC_ZERO_TIME);
}

TEST_CASE("HP port: a command that waits for a queue entry is admitted only if its ID may be in flight at the grant", "[platform][hp][id]") {
  // Two queue entries, one ID in flight at a time. A and B (ID 0) take both entries at 0; E (ID 5),
  // called at 230 ns, waits for B, the last of ID 0, and takes A's entry. F (ID 0) is called after
  // E but at 10 ns: ID 0 is in flight then, but the first free entry is B's, at B's completion,
  // when E's ID is the one in flight. F is accepted only when E completes (facts §4: max_ids).
  std::vector<test::test_initiator::result> r;
  platform::hp_port_params params;
  params.read_cmd_queue_depth = 2;
  params.max_ids = 1;
  hp_bench b(
      [&](test::test_initiator& self) {
        const auto id0 = axi::make_incr(256, 16, 0);
        const auto id5 = axi::make_incr(256, 16, 5);
        r.push_back(self.read(0x100000, 256, &id0));
        r.push_back(self.read(0x110000, 256, &id0));
        r.push_back(self.read(0x120000, 256, &id5, sc_core::sc_time(230, sc_core::SC_NS)));
        r.push_back(self.read(0x130000, 256, &id0, sc_core::sc_time(10, sc_core::SC_NS)));
      },
      params);
  sc_core::sc_start();
  REQUIRE(r.size() == 4);
  CHECK(r[1].ext.issue_time == sc_core::SC_ZERO_TIME);
  CHECK(ns(r[2].ext.issue_time) == approx_ns(ns(r[1].delay)));   // E: when B completes
  CHECK(ns(r[3].ext.issue_time) == approx_ns(ns(r[2].delay)));   // F: when E completes, not at B's
  CHECK(r[3].ext.issue_time > r[1].delay);
  CHECK(b.clean());
}
