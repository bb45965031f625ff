// PS interconnect: XPI sharing of HP1/HP2 and the HPM0 AXI-Lite path.
#include <catch2/catch.hpp>

#include <array>
#include <memory>

#include "model/platform/axi_interconnect.h"
#include "model/platform/axi_timer.h"
#include "model/platform/ddr4_controller.h"
#include "model/platform/hp_port.h"
#include "platform_test_util.h"
#include "../system/platform_expectations.h"
#include "tlm/address_router.h"
#include "tlm/protocol_checker.h"
#include <tlm_utils/tlm_quantumkeeper.h>

using namespace plensim;
using test::approx_ns;
using test::ns;

namespace {
// One PS (4 HP ports, interconnect, DDR) with traffic generators on two chosen HP ports:
// per port one reader and one writer thread, each streaming `bytes` in 4 KB PL bursts
// with temporal decoupling (quantum keeper).
struct ps_system {
  std::array<std::unique_ptr<platform::hp_port>, 4> hp;
  platform::axi_interconnect ic;
  platform::ddr4_controller ddr;
  std::vector<std::unique_ptr<axi::protocol_checker>> chk;
  std::vector<std::unique_ptr<test::test_initiator>> gen;
  sc_core::sc_time finished = sc_core::SC_ZERO_TIME;

  ps_system(const std::string& n, std::array<unsigned, 2> ports, std::uint64_t bytes)
      : ic((n + "_ic").c_str()), ddr((n + "_ddr").c_str()) {
    std::array sockets{&ic.s_axi_hp0_fpd, &ic.s_axi_hp1_fpd, &ic.s_axi_hp2_fpd, &ic.s_axi_hp3_fpd};
    for (unsigned i = 0; i < 4; ++i) {
      hp[i] = std::make_unique<platform::hp_port>((n + "_S_AXI_HP" + std::to_string(i) + "_FPD").c_str());
      chk.push_back(std::make_unique<axi::protocol_checker>((n + "_chk_ps" + std::to_string(i)).c_str(),
                                                            axi::protocol_checker_params{16, 16}));
      hp[i]->m_axi_ps.bind(chk.back()->target_socket);
      chk.back()->initiator_socket.bind(*sockets[i]);
    }
    ic.ddr.bind(ddr.target_socket);
    for (unsigned k = 0; k < 2; ++k) {
      // One PL master per port (one AXI socket) with a reader and a writer thread.
      const std::uint64_t base = std::uint64_t{k} << 25;  // 32 MiB apart
      auto stream = [this, bytes](test::test_initiator& self, std::uint64_t at, bool write) {
        tlm_utils::tlm_quantumkeeper qk;
        tlm_utils::tlm_quantumkeeper::set_global_quantum(sc_core::sc_time(1, sc_core::SC_US));
        qk.reset();
        std::vector<std::uint8_t> buf(4096, 0x5A);
        const auto ext = axi::make_incr(4096, 16);
        for (std::uint64_t off = 0; off < bytes; off += 4096) {
          auto r = self.transact(write ? tlm::TLM_WRITE_COMMAND : tlm::TLM_READ_COMMAND, at + off, buf.data(), 4096,
                                 &ext, qk.get_local_time());
          qk.set(r.delay);
          if (qk.need_sync()) qk.sync();
        }
        finished = std::max(finished, sc_core::sc_time_stamp() + qk.get_local_time());
      };
      auto body = [stream, base](test::test_initiator& self) {
        auto rd = sc_core::sc_spawn([&self, stream, base] { stream(self, base, false); });
        auto wr = sc_core::sc_spawn([&self, stream, base] { stream(self, base + (1u << 24), true); });
        sc_core::wait(rd.terminated_event() & wr.terminated_event());
      };
      const std::string gn = n + "_gen" + std::to_string(k);
      gen.push_back(std::make_unique<test::test_initiator>(gn.c_str(), body));
      chk.push_back(std::make_unique<axi::protocol_checker>((gn + "_chk").c_str(),
                                                            axi::protocol_checker_params{16, 256}));
      gen.back()->socket.bind(chk.back()->target_socket);
      chk.back()->initiator_socket.bind(hp[ports[k]]->s_axi);
    }
  }
  bool clean() const {
    for (const auto& c : chk)
      if (!c->violations().empty()) return false;
    return true;
  }
};
}  // namespace

TEST_CASE("HP1+HP2 sharing one XPI get lower throughput than HP0+HP3 for the same traffic", "[platform][interconnect]") {
  constexpr std::uint64_t bytes = 256 * 1024;  // per thread; 2 ports x (read + write)
  ps_system shared("shared", {1, 2}, bytes);
  ps_system separate("separate", {0, 3}, bytes);
  sc_core::sc_start();
  const double total = 4.0 * bytes;
  const double gbps_shared = total / ns(shared.finished);
  const double gbps_separate = total / ns(separate.finished);
  // Separate XPIs: each port is limited by its own PL side, 2 x 3.2 GB/s per direction pair,
  // i.e. at most 12.8 GB/s here. Shared: 4 streams through one XPI of 16 B x 533.33 MHz
  // = 8.53 GB/s minus one arbitration cycle per 256 B burst: 16/17 x 8.53 = 8.03 GB/s at most.
  const double xpi_cap = test::xpi_slice_gb_per_s(shared.hp[1]->params(), shared.ic.params());
  REQUIRE(xpi_cap == Approx(16.0 * 0.53333 * 16.0 / 17.0));   // the modules' defaults, as above
  INFO("shared " << gbps_shared << " GB/s, separate " << gbps_separate << " GB/s");
  CHECK(gbps_shared <= xpi_cap * 1.001);
  CHECK(gbps_shared > xpi_cap * 0.8);  // and the shared XPI is actually saturated
  CHECK(gbps_separate > gbps_shared * 1.2);
  CHECK(gbps_separate <= 4 * 3.2);
  CHECK(shared.clean());
  CHECK(separate.clean());
}

namespace {
struct hpm0_bench {
  platform::axi_interconnect ic{"ic"};
  platform::ddr4_controller ddr{"ddr"};
  axi::address_router router{"pl_map"};
  platform::axi_timer timer{"axi_timer_0"};
  axi::protocol_checker chk{"chk_lite", {.bus_width_bytes = 4, .lite = true}};
  test::test_initiator apu;
  explicit hpm0_bench(std::function<void(test::test_initiator&)> body) : apu("apu", std::move(body)) {
    ic.ddr.bind(ddr.target_socket);
    apu.socket.bind(ic.apu_hpm0);
    ic.m_axi_hpm0_fpd.bind(chk.target_socket);
    chk.initiator_socket.bind(router.target_socket);
    router.map(0, 0xA0000000, 0x10000, "axi_timer_0");
    router.initiator_socket.bind(timer.s_axi);
  }
};
}  // namespace

TEST_CASE("HPM0 AXI-Lite read takes the measured path latency plus the slave's cycles", "[platform][interconnect]") {
  double lat = 0;
  hpm0_bench b([&](test::test_initiator& self) {
    sc_core::sc_time d;
    self.read32(0xA0000004, sc_core::SC_ZERO_TIME, &d);
    lat = ns(d);
  });
  sc_core::sc_start();
  // facts §5: ~300 ns CPU read; + 2 timer cycles of 5 ns.
  const platform::axi_interconnect_params p;
  CHECK(lat == approx_ns(p.hpm0_read_latency_ns + 2 * 5.0));
  CHECK(b.chk.violations().empty());
}

TEST_CASE("HPM0 back-to-back reads leave 14 PL cycles of dead time", "[platform][interconnect]") {
  double first = 0, second = 0;
  hpm0_bench b([&](test::test_initiator& self) {
    sc_core::sc_time d1, d2;
    self.read32(0xA0000004, sc_core::SC_ZERO_TIME, &d1);
    self.read32(0xA0000004, d1, &d2);  // issued as soon as the first returns
    first = ns(d1);
    second = ns(d2);
  });
  sc_core::sc_start();
  // facts §5: the second read starts 14 x 5 ns = 70 ns after the first completes.
  CHECK(second - first == approx_ns(first + 70.0));
}

TEST_CASE("HPM0: a read called after a later one waits behind it, not in the gap before it", "[platform][interconnect]") {
  double later = 0, earlier = 0;
  hpm0_bench b([&](test::test_initiator& self) {
    sc_core::sc_time d1, d2;
    self.read32(0xA0000004, sc_core::sc_time(1000, sc_core::SC_NS), &d1);   // booked first, at 1000 ns
    self.read32(0xA0000004, sc_core::SC_ZERO_TIME, &d2);                    // then one at 0
    later = ns(d1);
    earlier = ns(d2);
  });
  sc_core::sc_start();
  // facts §5: a read takes 300 ns + 2 timer cycles (310 ns), then 14 PL cycles (70 ns) of dead
  // time. The first ends at 1310 ns; the second starts at 1380 ns and ends at 1690 ns, although
  // 0..380 ns was free: the channel's hold is known only after the slave answers.
  const platform::axi_interconnect_params p;
  const double read_ns = p.hpm0_read_latency_ns + 2 * 5.0;
  const double dead_ns = p.hpm0_read_gap_cycles * 5.0;
  CHECK(later == approx_ns(1000.0 + read_ns));
  CHECK(earlier == approx_ns(1000.0 + read_ns + dead_ns + read_ns));
}

namespace {
struct xpi_bench {
  platform::axi_interconnect ic{"ic"};
  platform::ddr4_controller ddr{"ddr"};
  test::test_initiator pl;
  explicit xpi_bench(std::function<void(test::test_initiator&)> body) : pl("pl", std::move(body)) {
    ic.ddr.bind(ddr.target_socket);
    pl.socket.bind(ic.s_axi_hp0_fpd);
  }
};
// One idle read of `bytes` (beats of `beat_bytes`) on HP0's XPI straight into the DDR: its result.
// It runs the simulation, so a test case calls it once.
test::test_initiator::result idle_xpi_read(unsigned bytes, unsigned beat_bytes) {
  test::test_initiator::result r;
  xpi_bench b([&](test::test_initiator& self) {
    const auto ext = axi::make_incr(bytes, beat_bytes);
    r = self.read(0x100000, bytes, &ext);
  });
  sc_core::sc_start();
  return r;
}
}  // namespace

TEST_CASE("An idle 256 B read leaves the XPI 16 XPI beats after the DRAM's first data, and says when its first beat left", "[platform][interconnect]") {
  const test::test_initiator::result r = idle_xpi_read(256, 16);
  const platform::axi_interconnect_params ic;
  const platform::ddr4_params d;
  const double xpi = 1000.0 / ic.xpi_clock_mhz;   // 1.875 ns
  // Arbitration 1.875 -> DDR overhead 28.125 -> row miss tRCD + CL 28.125: first data at 58.125.
  // The DRAM's 4 BL8 of one bank end at 78.75, but the XPI needs 16 beats of 1.875 ns for 256 B,
  // so its last beat leaves at 58.125 + 30 = 88.125; its first one XPI beat after the first data.
  const double first_data = ic.xpi_arbitration_cycles * xpi + d.ctrl_phy_overhead_ns + (d.trcd_cycles + d.cl_cycles) * d.tck_ns;
  REQUIRE(first_data == Approx(58.125));
  CHECK(ns(r.delay) == approx_ns(first_data + 16 * xpi));
  REQUIRE(r.ext.has_first_data);
  CHECK(ns(r.ext.first_data_time) == approx_ns(first_data + xpi));
}

TEST_CASE("A one-beat read leaves the XPI with the DRAM's data, its first beat its last", "[platform][interconnect]") {
  const test::test_initiator::result r = idle_xpi_read(4, 4);
  const platform::axi_interconnect_params ic;
  const platform::ddr4_params d;
  const double xpi = 1000.0 / ic.xpi_clock_mhz;
  // One BL8 (4 tCK = 3.75 ns) after the first data; the XPI's beat plus its arbitration cycle
  // (3.75 ns) fit in that, so the read ends with the DRAM: 58.125 + 3.75 = 61.875 ns.
  const double dram_done = ic.xpi_arbitration_cycles * xpi + d.ctrl_phy_overhead_ns +
                           (d.trcd_cycles + d.cl_cycles + d.burst_length_beats / 2.0) * d.tck_ns;
  CHECK(ns(r.delay) == approx_ns(dram_done));
  REQUIRE(r.ext.has_first_data);
  CHECK(r.ext.first_data_time == r.delay);
}
