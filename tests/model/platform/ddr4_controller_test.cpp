// DDR4 controller timing: every expected value is built from the facts-file parameters.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "model/config/config.h"
#include "model/platform/ddr4_controller.h"
#include "model/platform/platform_config.h"
#include "model/trace/tx_trace.h"
#include "platform_test_util.h"
#include "tlm/protocol_checker.h"

using namespace plensim;
using test::ns;

namespace {
// Test bench: initiator -> protocol checker (PS side: AXI3, 128 bit) -> DDR controller.
struct ddr_bench {
  platform::ddr4_controller ddr;
  axi::protocol_checker chk{"chk", {.bus_width_bytes = 16, .max_burst_beats = 16}};
  test::test_initiator cpu;
  ddr_bench(std::function<void(test::test_initiator&)> body, platform::ddr4_params p = {})
      : ddr("ddr", p), cpu("cpu", std::move(body)) {
    cpu.socket.bind(chk.target_socket);
    chk.initiator_socket.bind(ddr.target_socket);
  }
};
const platform::ddr4_params P{};
const double tck = P.tck_ns;
const double ovh = P.ctrl_phy_overhead_ns;
// Row addresses: row r of bank 0 is at r << 17 (see the mapping in ddr4_controller.h).
constexpr std::uint64_t row(std::uint64_t r) { return r << 17; }
constexpr std::uint64_t bank(std::uint64_t b) { return b << 13; }  // BG and bank bits
}  // namespace

TEST_CASE("DDR4 row miss on an idle bank costs overhead + (tRCD + CL + 4) tCK", "[platform][ddr]") {
  double lat = 0;
  ddr_bench b([&](test::test_initiator& self) { lat = ns(self.read(row(1), 64).delay); });
  sc_core::sc_start();
  // 28.125 + (15 + 15 + 4) x 0.9375 = 60 ns (facts §10 read_lat_idle)
  CHECK(lat == test::approx_ns(ovh + (P.trcd_cycles + P.cl_cycles + 4) * tck));
  CHECK(b.ddr.stats().row_misses == 1);
  CHECK(b.chk.violations().empty());
}

TEST_CASE("DDR4 with CL raised to 30 in the platform file makes an idle row miss 15 tCK slower", "[platform][ddr]") {
  // The controller + PHY overhead stays 28.125 ns: 28.125 + (15 + 30 + 4) x 0.9375 = 74.0625 ns,
  // against 60 ns at CL 15 (a DDR-timing sweep must see slower DRAM as slower reads)
  config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/platform/zcu102.yaml");
  cfg.set("ddr4_controller.cl_cycles", "30");
  const platform::ddr4_params slow = platform::ddr4_params_from_config(cfg);
  double lat = 0;
  ddr_bench b([&](test::test_initiator& self) { lat = ns(self.read(row(1), 64).delay); }, slow);
  sc_core::sc_start();
  CHECK(slow.ctrl_phy_overhead_ns == 28.125);
  CHECK(lat == test::approx_ns(74.0625));
}

TEST_CASE("DDR4 BC4 chops still hold the data bus for tCCD_S = 4 tCK each: a 64 B read takes 2 of them tCCD_L apart", "[platform][ddr]") {
  // BC4 moves 32 B per column command; 64 B = 2 chops in one bank, so tCCD_L (6) apart, the last
  // holding the bus 4 tCK (not 2): ovh + (15 + 15 + 6 + 4) x 0.9375 ns
  platform::ddr4_params bc4;
  bc4.burst_length_beats = 4;
  double lat = 0;
  ddr_bench b([&](test::test_initiator& self) { lat = ns(self.read(row(1), 64).delay); }, bc4);
  sc_core::sc_start();
  CHECK(lat == test::approx_ns(ovh + (P.trcd_cycles + P.cl_cycles + P.tccd_l_cycles + 4) * tck));
}

TEST_CASE("DDR4 request booked behind a later one of its bank gets no refreshed bank for free", "[platform][ddr]") {
  // Temporal decoupling: A is booked first at 16 us (after refresh 2), B then at 15 us (before it),
  // to another row of the same bank. B finds the bank as A left it (row open): a conflict after A,
  // so it completes after A, not 60 ns after its arrival as if refresh 1 had just closed the bank.
  double a_end = 0, b_end = 0;
  ddr_bench b([&](test::test_initiator& self) {
    const sc_core::sc_time at_a(16000, sc_core::SC_NS), at_b(15000, sc_core::SC_NS);
    a_end = ns(self.read(row(1), 64, nullptr, at_a).delay);
    b_end = ns(self.read(row(2), 64, nullptr, at_b).delay);
  });
  sc_core::sc_start();
  CHECK(a_end == test::approx_ns(16000 + ovh + (P.trcd_cycles + P.cl_cycles + 4) * tck));
  CHECK(b_end > a_end + (P.trp_cycles + P.trcd_cycles + P.cl_cycles) * tck);
  CHECK(b.ddr.stats().row_conflicts == 1);
}

TEST_CASE("DDR4 row hit costs overhead + (CL + 4) tCK", "[platform][ddr]") {
  double lat = 0;
  ddr_bench b([&](test::test_initiator& self) {
    const auto first = self.read(row(1), 64).delay;
    lat = ns(self.read(row(1) + 64, 64, nullptr, first).delay - first);  // same row, after the first
  });
  sc_core::sc_start();
  // 28.125 + (15 + 4) x 0.9375 = 45.9375 ns
  CHECK(lat == test::approx_ns(ovh + (P.cl_cycles + 4) * tck));
  CHECK(b.ddr.stats().row_hits == 1);
}

TEST_CASE("DDR4 row conflict costs overhead + (tRP + tRCD + CL + 4) tCK", "[platform][ddr]") {
  double lat = 0;
  ddr_bench b([&](test::test_initiator& self) {
    const auto first = self.read(row(1), 64).delay;
    lat = ns(self.read(row(2), 64, nullptr, first).delay - first);  // other row, same bank
  });
  sc_core::sc_start();
  // 28.125 + (15 + 15 + 15 + 4) x 0.9375 = 74.0625 ns (tRAS since the ACT at 28.125 is over at 61.1)
  CHECK(lat == test::approx_ns(ovh + (P.trp_cycles + P.trcd_cycles + P.cl_cycles + 4) * tck));
  CHECK(b.ddr.stats().row_conflicts == 1);
}

TEST_CASE("DDR4 row conflict waits for tRAS since the last ACT", "[platform][ddr]") {
  double end = 0;
  ddr_bench b([&](test::test_initiator& self) {
    self.read(row(1), 64);
    end = ns(self.read(row(2), 64).delay);  // issued at once: PRE must wait for tRAS
  });
  sc_core::sc_start();
  // ACT1 at 28.125; PRE tRAS later, 33 ns programmed as 36 tCK = 33.75 ns: at 61.875; then
  // (tRP + tRCD + CL + 4) tCK = 45.9375 -> 107.8125 ns
  CHECK(end == test::approx_ns(ovh + 36 * tck + (P.trp_cycles + P.trcd_cycles + P.cl_cycles + 4) * tck));
}

TEST_CASE("DDR4 row conflict waits for tRC since the last ACT when tRC exceeds tRAS + tRP", "[platform][ddr]") {
  // At the facts' timings tRC (51 tCK) is tRAS + tRP (36 + 15) and never binds; a part with tRC
  // 100 ns (107 tCK) makes the next ACT wait for it: ACT1 at ovh, PRE at tRAS (ready for ACT at
  // ovh + 51 tCK), ACT2 at ovh + 107 tCK, then tRCD + CL + 4.
  platform::ddr4_params slow;
  slow.trc_ns = 100.0;
  const double trc_cycles = platform::ddr4_clocks_of(slow, slow.trc_ns);
  REQUIRE(trc_cycles == 107);
  double end = 0;
  ddr_bench b(
      [&](test::test_initiator& self) {
        self.read(row(1), 64);
        end = ns(self.read(row(2), 64).delay);
      },
      slow);
  sc_core::sc_start();
  CHECK(end == test::approx_ns(ovh + (trc_cycles + P.trcd_cycles + P.cl_cycles + 4) * tck));
}

TEST_CASE("DDR4 timings given in ns are programmed in whole clocks, rounded up", "[platform][ddr]") {
  // JESD79-4: nCK = ceil(t / tCK). At tCK 0.9375 ns: tRAS 33 -> 36, tRC 47.06 -> 51, tRFC 350 -> 374;
  // tFAW 30, tWR 15 and tREFI 7800 are whole already (32, 16, 8320).
  CHECK(platform::ddr4_clocks_of(P, P.tras_ns) == 36);
  CHECK(platform::ddr4_clocks_of(P, P.trc_ns) == 51);
  CHECK(platform::ddr4_clocks_of(P, P.trfc_ns) == 374);
  CHECK(platform::ddr4_clocks_of(P, P.tfaw_ns) == 32);
  CHECK(platform::ddr4_clocks_of(P, P.twr_ns) == 16);
}

TEST_CASE("DDR4 tFAW delays the fifth ACT", "[platform][ddr]") {
  std::vector<double> end;
  ddr_bench b([&](test::test_initiator& self) {
    for (int i = 0; i < 5; ++i) end.push_back(ns(self.read(bank(i), 64).delay));  // 5 banks at t = 0
  });
  sc_core::sc_start();
  // Four ACTs at 28.125 ns; the fifth no earlier than 28.125 + tFAW (30) = 58.125 ns, its data
  // (tRCD + CL + 4) tCK later: 90 ns. Without tFAW it would queue on the bus and end at 75 ns.
  REQUIRE(end.size() == 5);
  CHECK(end[4] == test::approx_ns(ovh + P.tfaw_ns + (P.trcd_cycles + P.cl_cycles + 4) * tck));
  // The first four only share the data bus: 60, 63.75, 67.5, 71.25 ns.
  for (int i = 0; i < 4; ++i) CHECK(end[static_cast<std::size_t>(i)] == test::approx_ns(60.0 + 4 * tck * i));
}

TEST_CASE("DDR4 tFAW also holds an ACT booked before four ACTs that come just after it", "[platform][ddr]") {
  // Four reads to the four bank groups arrive at 100 ns: ACTs at 128.125 + 3.75 k (tRRD_S), k = 0..3.
  // A fifth read to bank group 0 is booked afterwards but arrives at 93.875 ns, ready to ACT at 122.
  // Those five ACTs would lie within 17.4 ns < tFAW (30 ns), so it goes tFAW after the first of the
  // four: ACT at 158.125, data (tRCD + CL + 4) tCK later, 190 ns (it ended at 153.875 before).
  double fifth = 0;
  ddr_bench b([&](test::test_initiator& self) {
    const sc_core::sc_time at(100, sc_core::SC_NS), early(93.875, sc_core::SC_NS);
    for (int i = 0; i < 4; ++i) self.read(bank(i), 64, nullptr, at);
    fifth = ns(self.read(bank(4), 64, nullptr, early).delay);
  });
  sc_core::sc_start();
  CHECK(fifth == test::approx_ns(128.125 + P.tfaw_ns + (P.trcd_cycles + P.cl_cycles + 4) * tck));
}

TEST_CASE("DDR4 tFAW holds against ACTs booked long ahead, however many are booked after them", "[platform][ddr]") {
  // As the test above, 100 us later: four ACTs at 100028.125 + 3.75 k ns. Then 64 reads booked
  // further ahead (101 to 164 us, one ACT each, in banks 5 to 15), before the fifth read, to bank
  // 4, arrives at 99993.875 ns (a controller queue of 128 entries, so that the reads booked ahead
  // leave it room). The controller forgets an ACT only once its tFAW window lies behind simulated
  // time (still 0 here), not to make room, so the fifth ACT still goes tFAW after the first of the
  // four: 100058.125, its data (tRCD + CL + 4) tCK later, 100090 ns.
  platform::ddr4_params deep_queue;
  deep_queue.queue_depth = 128;
  double fifth = 0;
  ddr_bench b([&](test::test_initiator& self) {
    const sc_core::sc_time at(100000, sc_core::SC_NS), early(99993.875, sc_core::SC_NS);
    for (int i = 0; i < 4; ++i) self.read(bank(i), 64, nullptr, at);
    for (int k = 0; k < 64; ++k)
      self.read(row(static_cast<std::uint64_t>(k) + 1) + bank(static_cast<std::uint64_t>(5 + k % 11)), 64, nullptr,
                sc_core::sc_time(101000 + 1000 * k, sc_core::SC_NS));
    fifth = ns(self.read(bank(4), 64, nullptr, early).delay);
  }, deep_queue);
  sc_core::sc_start();
  CHECK(fifth == test::approx_ns(100028.125 + P.tfaw_ns + (P.trcd_cycles + P.cl_cycles + 4) * tck));
}

TEST_CASE("DDR4 refresh blocks every bank for tRFC", "[platform][ddr]") {
  double end = 0;
  ddr_bench b([&](test::test_initiator& self) {
    end = ns(self.read(bank(3), 64, nullptr, sc_core::sc_time(P.trefi_ns + 10, sc_core::SC_NS)).delay);
  });
  sc_core::sc_start();
  // Arrives at tREFI + 10 ns; front end done at +38.1, inside the refresh [7800, 8150.625) (tRFC
  // 350 ns = 374 tCK): ACT at 8150.625, data (tRCD + CL + 4) tCK later = 8182.5 ns.
  CHECK(end == test::approx_ns(P.trefi_ns + 374 * tck + (P.trcd_cycles + P.cl_cycles + 4) * tck));
  CHECK(b.ddr.stats().refresh_stalls == 1);
}

TEST_CASE("DDR4 an access whose row cannot be precharged before a refresh waits for the refresh", "[platform][ddr]") {
  // Arrives at 7740 ns: ACT at 7768.125, data would end at 7800.0, just in time, but REF needs the
  // bank precharged tRP before it and PRE may come only tRAS (33.75 ns) after the ACT, at 7801.875.
  // So it goes after the refresh: ACT at 8150.625, data (tRCD + CL + 4) tCK later = 8182.5 ns.
  double end = 0;
  ddr_bench b([&](test::test_initiator& self) {
    end = ns(self.read(row(1), 64, nullptr, sc_core::sc_time(7740, sc_core::SC_NS)).delay);
  });
  sc_core::sc_start();
  CHECK(end == test::approx_ns(P.trefi_ns + 374 * tck + (P.trcd_cycles + P.cl_cycles + 4) * tck));
  CHECK(b.ddr.stats().refresh_stalls == 1);
}

TEST_CASE("DDR4 a write whose recovery and precharge do not fit before a refresh goes after it", "[platform][ddr]") {
  // A row hit written at 7754 ns would put its data on the bus from 7795.25 to 7799.0, before the
  // refresh at 7800, but PRE must wait tWR (15 ns) after the data and REF another tRP: 7828.06.
  // So it goes after the refresh, which closed the row: a miss, ACT at 8150.625, data
  // (tRCD + CWL + 4) tCK later = 8181.5625 ns.
  double end = 0;
  std::vector<std::uint8_t> data(64, 0xab);
  ddr_bench b([&](test::test_initiator& self) {
    self.read(row(1), 64);
    end = ns(self.write(row(1) + 64, data, nullptr, sc_core::sc_time(7754, sc_core::SC_NS)).delay);
  });
  sc_core::sc_start();
  CHECK(end == test::approx_ns(P.trefi_ns + 374 * tck + (P.trcd_cycles + P.cwl_cycles + 4) * tck));
  CHECK(b.ddr.stats().row_hits == 0);
  CHECK(b.ddr.stats().refresh_stalls == 1);
}

TEST_CASE("DDR4 refresh closes the open rows", "[platform][ddr]") {
  double lat = 0;
  ddr_bench b([&](test::test_initiator& self) {
    self.read(row(1), 64);
    const sc_core::sc_time t(P.trefi_ns + P.trfc_ns + 100, sc_core::SC_NS);
    lat = ns(self.read(row(1) + 64, 64, nullptr, t).delay - t);  // same row, after a refresh
  });
  sc_core::sc_start();
  // The row was closed by the refresh: a miss (60 ns), not a hit (45.9 ns).
  CHECK(lat == test::approx_ns(ovh + (P.trcd_cycles + P.cl_cycles + 4) * tck));
  CHECK(b.ddr.stats().row_hits == 0);
}

TEST_CASE("DDR4 full controller queue delays the next request", "[platform][ddr]") {
  platform::ddr4_params p;
  p.queue_depth = 2;
  double third = 0;
  sc_core::sc_time wait;
  ddr_bench b(
      [&](test::test_initiator& self) {
        self.read(bank(0), 64);
        self.read(bank(1), 64);
        third = ns(self.read(bank(2), 64).delay);
      },
      p);
  sc_core::sc_start();
  // The first request frees its slot at 60 ns; the third then takes a 60 ns miss: 120 ns.
  CHECK(third == test::approx_ns(2 * (ovh + (P.trcd_cycles + P.cl_cycles + 4) * tck)));
  CHECK(ns(b.ddr.stats().queue_delay_max) == test::approx_ns(60.0));
}

TEST_CASE("DDR4 address mapping: column, bank group, bank, row", "[platform][ddr]") {
  platform::ddr4_controller ddr("ddr");
  // 8 KiB pages (1024 columns x 8 B): the next page is the next bank group.
  CHECK(ddr.decode(0x0000).bank == 0);
  CHECK(ddr.decode(0x1FF8).column == 1023);
  CHECK(ddr.decode(0x2000).bank == 4);     // BG 1, bank 0 -> index 1 x 4 + 0
  CHECK(ddr.decode(0x8000).bank == 1);     // BG 0, bank 1
  CHECK(ddr.decode(0x20000).row == 1);     // 16 banks x 8 KiB = 128 KiB per row index
  CHECK(ddr.capacity_bytes() == (std::uint64_t{4} << 30));  // facts §3: 4 GB
}

TEST_CASE("DDR4 statistics count bytes and data-bus time", "[platform][ddr]") {
  ddr_bench b([&](test::test_initiator& self) {
    self.read(row(1), 256);
    self.write(row(1) + 256, std::vector<std::uint8_t>(128, 7));
  });
  sc_core::sc_start();
  const auto& s = b.ddr.stats();
  CHECK(s.bytes_read == 256);
  CHECK(s.bytes_written == 128);
  CHECK(s.burst_bytes_read == 256);   // aligned: 4 whole BL8 bursts of 64 B
  CHECK(s.burst_bytes_written == 128);
  // 4 + 2 BL8 bursts x 4 tCK on the data bus
  CHECK(ns(s.data_bus_busy) == test::approx_ns(6 * 4 * tck));
}

TEST_CASE("DDR4 statistics count the whole bursts a short or unaligned request moves", "[platform][ddr]") {
  ddr_bench b([&](test::test_initiator& self) {
    self.read(row(1), 4);                // one census word: one BL8 of 64 B
    self.read(row(2) + 60, 8);           // across a burst boundary: two BL8s
    self.write(row(3) + 8, std::vector<std::uint8_t>(16, 1));   // inside one burst
  });
  sc_core::sc_start();
  const auto& s = b.ddr.stats();
  CHECK(s.bytes_read == 12);
  CHECK(s.burst_bytes_read == 3 * 64);
  CHECK(s.bytes_written == 16);
  CHECK(s.burst_bytes_written == 64);
}

TEST_CASE("DDR4 stores written data", "[platform][ddr]") {
  std::vector<std::uint8_t> got;
  ddr_bench b([&](test::test_initiator& self) {
    self.write(0x12340, {1, 2, 3, 4, 5, 6, 7, 8});
    self.read(0x12340, 8);
    got = self.buffer;
  });
  sc_core::sc_start();
  CHECK(got == std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7, 8});
}

// JESD79-4 spacing rules (ddr4_params: tCCD_S/L, tRRD_S/L, tWTR_S/L, tRTP at DDR4-2133P, x8).
namespace {
constexpr std::uint64_t group0_bank1 = bank(4);   // bank-group bits 14:13 = 0, bank bits 16:15 = 1
constexpr std::uint64_t group1_bank0 = bank(1);
const sc_core::sc_time later(1, sc_core::SC_US);   // after the priming reads, every row open

// End (ns) of a 64 B read of `second` issued at `later` right after one of bank 0, both row hits.
double second_hit_end(std::uint64_t second, double& first_end) {
  double end = 0;
  ddr_bench b([&](test::test_initiator& self) {
    self.read(bank(0), 64);
    self.read(second, 64);
    first_end = ns(self.read(bank(0) + 64, 64, nullptr, later).delay);
    end = ns(self.read(second + 64, 64, nullptr, later).delay);
  });
  sc_core::sc_start();
  return end;
}
}  // namespace

TEST_CASE("DDR4 column commands to one bank group are tCCD_L apart", "[platform][ddr]") {
  double first = 0;
  const double second = second_hit_end(group0_bank1, first);
  // hit at 1000 + ovh: data (CL + 4) tCK later; the same group's next column 6 tCK after the first
  CHECK(first == test::approx_ns(1000.0 + ovh + (P.cl_cycles + 4) * tck));
  CHECK(second == test::approx_ns(first + P.tccd_l_cycles * tck));
}

TEST_CASE("DDR4 column commands to another bank group are only the bus's 4 tCK apart (tCCD_S)", "[platform][ddr]") {
  double first = 0;
  const double second = second_hit_end(group1_bank0, first);
  CHECK(second == test::approx_ns(first + P.tccd_s_cycles * tck));
}

TEST_CASE("DDR4 ACTs to two banks of one bank group are tRRD_L apart", "[platform][ddr]") {
  std::vector<double> end;
  ddr_bench b([&](test::test_initiator& self) {
    end.push_back(ns(self.read(bank(0), 64).delay));        // miss: ACT at ovh
    end.push_back(ns(self.read(group0_bank1, 64).delay));   // miss: ACT tRRD_L = 6 tCK later
  });
  sc_core::sc_start();
  REQUIRE(end.size() == 2);
  CHECK(end[0] == test::approx_ns(ovh + (P.trcd_cycles + P.cl_cycles + 4) * tck));
  CHECK(end[1] == test::approx_ns(end[0] + P.trrd_l_cycles * tck));   // not the bus's 4 tCK
}

namespace {
// Where (ns) the transaction trace's slice of the access at `address` begins, when `body` runs on
// a traced controller.
std::optional<double> traced_slice_start_ns(std::function<void(test::test_initiator&)> body, const std::string& address) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("plensim_ddr_trace_" + std::to_string(::getpid()) + ".json");
  {
    trace::tx_recorder rec(path.string());
    ddr_bench b(std::move(body));
    b.ddr.record_transactions(&rec);
    sc_core::sc_start();
    rec.commit(sc_core::sc_time_stamp());
  }
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  std::filesystem::remove(path);
  std::optional<double> start_ns;
  for (const auto& e : j["traceEvents"])
    if (e["ph"] == "X" && e["args"]["address"] == address) start_ns = e["ts"].get<double>() * 1000.0;
  return start_ns;
}
}  // namespace

TEST_CASE("DDR4 a row miss held back by tRRD_L shows in the transaction trace from its ACT, not its arrival", "[platform][ddr][trace]") {
  const std::optional<double> second_start_ns = traced_slice_start_ns(
      [](test::test_initiator& self) {
        self.read(bank(0), 64);
        self.read(group0_bank1, 64);   // arrives with the first; its ACT tRRD_L = 6 tCK after the first's
      },
      "0x8000");
  REQUIRE(second_start_ns.has_value());
  // Both arrive at 0; the first's ACT is at the controller overhead, the second's tRRD_L later.
  CHECK(*second_start_ns == Approx(ovh + P.trrd_l_cycles * tck).margin(1e-3));
}

TEST_CASE("DDR4 a read after a write to its bank group waits tWTR_L after the write's data", "[platform][ddr]") {
  double write_end = 0, read_end = 0;
  ddr_bench b([&](test::test_initiator& self) {
    self.read(bank(0), 64);   // opens row 0 of bank 0
    write_end = ns(self.write(bank(0) + 64, std::vector<std::uint8_t>(64, 1), nullptr, later).delay);
    read_end = ns(self.read(bank(0) + 128, 64, nullptr, later).delay);
  });
  sc_core::sc_start();
  // write hit: column at 1000 + ovh, data CWL + 4 tCK later; the read's column tWTR_L (8 tCK)
  // after that, its data CL + 4 tCK later
  CHECK(write_end == test::approx_ns(1000.0 + ovh + (P.cwl_cycles + 4) * tck));
  CHECK(read_end == test::approx_ns(write_end + (P.twtr_l_cycles + P.cl_cycles + 4) * tck));
}

TEST_CASE("DDR4 a read after a write of four bursts waits tWTR_L after the last burst's data", "[platform][ddr]") {
  double write_end = 0, read_end = 0;
  ddr_bench b([&](test::test_initiator& self) {
    self.read(bank(0), 64);   // opens row 0 of bank 0
    write_end = ns(self.write(bank(0) + 64, std::vector<std::uint8_t>(256, 1), nullptr, later).delay);
    read_end = ns(self.read(bank(0) + 512, 64, nullptr, later).delay);
  });
  sc_core::sc_start();
  // 256 B = 4 BL8 columns of one bank group, tCCD_L apart: the last at 1000 + ovh + 3 tCCD_L, its
  // data CWL + 4 tCK later. tWTR_L runs from that last data, not from the first burst's.
  CHECK(write_end == test::approx_ns(1000.0 + ovh + (3 * P.tccd_l_cycles + P.cwl_cycles + 4) * tck));
  CHECK(read_end == test::approx_ns(write_end + (P.twtr_l_cycles + P.cl_cycles + 4) * tck));
}

TEST_CASE("DDR4 a read after a write to another bank group waits only tWTR_S", "[platform][ddr]") {
  double write_end = 0, read_end = 0;
  ddr_bench b([&](test::test_initiator& self) {
    self.read(bank(0), 64);
    self.read(group1_bank0, 64);
    write_end = ns(self.write(bank(0) + 64, std::vector<std::uint8_t>(64, 1), nullptr, later).delay);
    read_end = ns(self.read(group1_bank0 + 64, 64, nullptr, later).delay);
  });
  sc_core::sc_start();
  CHECK(read_end == test::approx_ns(write_end + (P.twtr_s_cycles + P.cl_cycles + 4) * tck));
}

TEST_CASE("DDR4 a row conflict after a read precharges tRTP after the read's last column, not after its data", "[platform][ddr]") {
  double end = 0;
  ddr_bench b([&](test::test_initiator& self) {
    self.read(row(1), 256);                 // miss: ACT at ovh, 4 BL8 columns tCCD_L apart from ovh + tRCD
    end = ns(self.read(row(2), 64).delay);  // conflict in the same bank, issued at once
  });
  sc_core::sc_start();
  // PRE at ACT + (tRCD + 3 tCCD_L + tRTP) tCK = 41 tCK = 38.4 ns (past tRAS, 33 ns; the data of
  // the first read ends only at ACT + 52 tCK), then (tRP + tRCD + CL + 4) tCK
  const double pre = ovh + (P.trcd_cycles + 3 * P.tccd_l_cycles + P.trtp_cycles) * tck;
  REQUIRE(pre - ovh > P.tras_ns);
  CHECK(end == test::approx_ns(pre + (P.trp_cycles + P.trcd_cycles + P.cl_cycles + 4) * tck));
}

namespace {
// Ends (ns) of a 64 B read hit in bank 0 and a 64 B write hit in bank group 1, issued with these
// delays after the priming reads; `write_booked_first` books the write before the read.
struct read_write_ends {
  double read = 0, write = 0;
};
read_write_ends read_and_write(sc_core::sc_time read_delay, sc_core::sc_time write_delay, bool write_booked_first,
                               const platform::ddr4_params& p = P) {
  read_write_ends e;
  ddr_bench b(
      [&](test::test_initiator& self) {
        self.read(bank(0), 64);
        self.read(group1_bank0, 64);
        auto write = [&] { e.write = ns(self.write(group1_bank0 + 64, std::vector<std::uint8_t>(64, 1), nullptr, write_delay).delay); };
        if (write_booked_first) write();
        e.read = ns(self.read(bank(0) + 64, 64, nullptr, read_delay).delay);
        if (!write_booked_first) write();
      },
      p);
  sc_core::sc_start();
  return e;
}
const sc_core::sc_time one_tck(tck, sc_core::SC_NS);
}  // namespace

TEST_CASE("DDR4 a write after a read waits tRTW after the read's column, not just for the bus", "[platform][ddr]") {
  const read_write_ends e = read_and_write(later, later, false);
  // read hit: column at 1000 + ovh, data CL + 4 tCK later. The write (other bank group) could put
  // its data on the bus right after the read's, column (CL + 4 - CWL) = 5 tCK after the read's;
  // tRTW = CL + 4 - CWL + 2 = 7 tCK holds it 2 tCK longer. Its data then ends CWL + 4 tCK later.
  const double read_column = 1000.0 + ovh;
  CHECK(e.read == test::approx_ns(read_column + (P.cl_cycles + 4) * tck));
  REQUIRE(platform::ddr4_read_to_write_cycles(P) == 7.0);
  CHECK(e.write == test::approx_ns(read_column + (7 + P.cwl_cycles + 4) * tck));
}

TEST_CASE("DDR4 a read booked after a write but due just before it goes after the write's data (tRTW and tWTR)", "[platform][ddr]") {
  const read_write_ends e = read_and_write(later - 6 * one_tck, later, true);   // temporal decoupling
  // 6 tCK before the write's column, the read's data would end 1 tCK before the write's starts
  // (CL + 4 - 6 = 13 < CWL = 14): room on the bus, but closer than tRTW = 7 tCK. The booked write
  // keeps its place, and the read's column goes tWTR_S after the write's data.
  CHECK(e.write == test::approx_ns(1000.0 + ovh + (P.cwl_cycles + 4) * tck));
  CHECK(e.read == test::approx_ns(e.write + (P.twtr_s_cycles + P.cl_cycles + 4) * tck));
}

TEST_CASE("DDR4 a write booked after a read but due just before it goes tRTW after the read (no room for tWTR)", "[platform][ddr]") {
  const read_write_ends e = read_and_write(later, later - 3 * one_tck, false);
  // 3 tCK before the read, the write's data would end CWL + 4 - 3 = 15 tCK after the read's
  // column, so the read's column would not be tWTR_S after it: the write goes tRTW = 7 tCK after.
  const double read_column = 1000.0 + ovh;
  CHECK(e.read == test::approx_ns(read_column + (P.cl_cycles + 4) * tck));
  CHECK(e.write == test::approx_ns(read_column + (7 + P.cwl_cycles + 4) * tck));
}

TEST_CASE("DDR4 a read-to-write turnaround of 0 lets the write's data follow the read's on the bus", "[platform][ddr]") {
  platform::ddr4_params p = P;
  p.read_to_write_turnaround_cycles = 0;   // tRTW = CL + 4 - CWL = 5 tCK: exactly the bus's limit
  const read_write_ends e = read_and_write(later, later, false, p);
  // the write's data starts where the read's ends: (CL + 4) tCK after the read's column
  CHECK(e.write == test::approx_ns(1000.0 + ovh + (P.cl_cycles + 4 + 4) * tck));
}

TEST_CASE("DDR4 tRRD_L longer than tFAW still holds against an ACT older than tFAW", "[platform][ddr]") {
  // The booked ACTs are forgotten only once neither window can reach them: an ACT tFAW in the past
  // still holds a same-group ACT tRRD_L after it.
  platform::ddr4_params p;
  p.ctrl_phy_overhead_ns = 0;
  p.refresh_enabled = false;
  p.tfaw_ns = p.tck_ns;    // 1 tCK
  p.trrd_l_cycles = 40;
  double end = 0;
  ddr_bench b(
      [&](test::test_initiator& self) {
        self.read(bank(0), 64);   // A: group 0, ACT at 0
        sc_core::wait(sc_core::sc_time(2 * p.tck_ns, sc_core::SC_NS));   // A now lies tFAW behind
        // Eight ACTs in groups 1-3, booked at 2 tCK: at 4, 8, 12 tCK (tRRD_S), then 44, 48, 52, 84,
        // 88 (tRRD_L within each group), so that nine are booked.
        for (const std::uint64_t other : {bank(1), bank(2), bank(3), bank(5), bank(6), bank(7), bank(9), bank(10)})
          self.read(other, 64);
        end = ns(self.read(group0_bank1, 64).delay);   // group 0 again
      },
      p);
  sc_core::sc_start();
  // Its ACT tRRD_L = 40 tCK after A's (not at 16 tCK, after the three other groups' first ACTs),
  // its data (tRCD + CL + 4) tCK after that; the delay counts from the 2 tCK waited.
  CHECK(end == test::approx_ns((40 + p.trcd_cycles + p.cl_cycles + 4 - 2) * p.tck_ns));
}

TEST_CASE("DDR4 tREFI is programmed in whole clocks, rounded down (the longest average interval)", "[platform][ddr]") {
  // tREFI 7800.5 ns at tCK 0.9375 ns is 8320.5 tCK: programmed 8320 tCK = 7800 ns, so the first
  // refresh is [7800, 8150.625) and a read through the front end at 8150.825 ns finds the banks
  // free (unrounded, [7800.5, 8151.125), it would wait 0.3 ns).
  platform::ddr4_params p;
  p.trefi_ns = 7800.5;
  const double front_end_done_ns = 7800.0 + 374 * tck + 0.2;
  double end = 0;
  ddr_bench b([&](test::test_initiator& self) {
    end = ns(self.read(bank(3), 64, nullptr, sc_core::sc_time(front_end_done_ns - ovh, sc_core::SC_NS)).delay);
  }, p);
  sc_core::sc_start();
  CHECK(end == test::approx_ns(front_end_done_ns + (p.trcd_cycles + p.cl_cycles + 4) * tck));
}

TEST_CASE("DDR4 a row hit held back by tWTR shows in the transaction trace from its column command", "[platform][ddr][trace]") {
  double write_end = 0;
  const std::optional<double> hit_start_ns = traced_slice_start_ns(
      [&](test::test_initiator& self) {
        self.read(bank(0), 64);   // opens row 0 of bank 0
        write_end = ns(self.write(bank(0) + 64, std::vector<std::uint8_t>(64, 1), nullptr, later).delay);
        self.read(bank(0) + 128, 64, nullptr, later);   // a hit, its column tWTR_L after the write's data
      },
      "0x80");
  REQUIRE(hit_start_ns.has_value());
  // The slice starts at the column command (the write's data end + tWTR_L), not at the bank's
  // next column slot, which lies inside the write.
  CHECK(*hit_start_ns == Approx(write_end + P.twtr_l_cycles * tck).margin(1e-3));
}

TEST_CASE("DDR4 ACTs to two bank groups are tRRD_S apart", "[platform][ddr]") {
  // tRRD_S set to 6 tCK, longer than the data bus's 4 tCK per BL8, so that it is what spaces them.
  platform::ddr4_params p;
  p.trrd_s_cycles = 6;
  std::vector<double> end;
  ddr_bench b(
      [&](test::test_initiator& self) {
        end.push_back(ns(self.read(bank(0), 64).delay));        // miss: ACT at ovh
        end.push_back(ns(self.read(group1_bank0, 64).delay));   // miss in another group: ACT tRRD_S later
      },
      p);
  sc_core::sc_start();
  REQUIRE(end.size() == 2);
  CHECK(end[1] == test::approx_ns(end[0] + p.trrd_s_cycles * tck));
}

TEST_CASE("DDR4 a row conflict after a write precharges tWR after the write's data", "[platform][ddr]") {
  // Write to row 0 of bank 0 (a miss): ACT at ovh, data (tRCD + CWL + 4) tCK later. A read of row 1
  // right after: its PRE waits tWR (15 ns = 16 tCK) after that data, beyond tRAS (36 tCK); then
  // tRP, tRCD and CL + 4: ovh + (15 + 14 + 4 + 16 + 15 + 15 + 15 + 4) tCK = ovh + 98 tCK.
  double read_end = 0;
  ddr_bench b([&](test::test_initiator& self) {
    self.write(bank(0), std::vector<std::uint8_t>(64, 1));
    read_end = ns(self.read(bank(0) + row(1), 64).delay);
  });
  sc_core::sc_start();
  const double twr_cycles = platform::ddr4_clocks_of(P, P.twr_ns);
  CHECK(read_end == test::approx_ns(ovh + (P.trcd_cycles + P.cwl_cycles + 4 + twr_cycles + P.trp_cycles + P.trcd_cycles +
                                           P.cl_cycles + 4) * tck));
}
