// The PS side of Fig. 17 as one module (model/system/zcu102_platform.h), built from the platform file.
#include <unistd.h>

#include <catch2/catch.hpp>

#include <string>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <vector>

#include "model/config/config.h"
#include "model/platform/axi_bram_controller.h"
#include "model/platform/bram_array.h"
#include "model/system/zcu102_platform.h"
#include "tlm/axi_extension.h"
#include "../platform/platform_test_util.h"
#include "platform_expectations.h"

using namespace plensim;
using system::zcu102_platform;
using test::approx_ns;
using test::ns;

namespace {
const std::string kPlatformFile = std::string(PLENSIM_SOURCE_DIR) + "/configs/platform/zcu102.yaml";

config::Config platform_config() { return config::Config::load(kPlatformFile); }

std::vector<std::uint8_t> pattern(std::size_t n, unsigned seed) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>((i * 7 + seed) & 0xff);
  return v;
}

// One AXI-Lite access through the platform's apu socket (as the PS driver issues it).
struct lite_result {
  std::uint32_t data = 0;
  sc_core::sc_time delay;
  tlm::tlm_response_status status = tlm::TLM_INCOMPLETE_RESPONSE;
};
lite_result apu_access(zcu102_platform& plat, tlm::tlm_command cmd, std::uint64_t addr, std::uint32_t data,
                       sc_core::sc_time delay = sc_core::SC_ZERO_TIME) {
  lite_result r;
  r.data = data;
  tlm::tlm_generic_payload gp;
  gp.set_command(cmd);
  gp.set_address(addr);
  gp.set_data_ptr(reinterpret_cast<unsigned char*>(&r.data));
  gp.set_data_length(4);
  gp.set_streaming_width(4);
  gp.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  axi::attach_axi(gp, axi::make_lite());
  plat.apu->b_transport(gp, delay);
  r.delay = delay;
  r.status = gp.get_response_status();
  return r;
}

}  // namespace

TEST_CASE("system: zcu102 platform elaborates from the platform file with nothing bound, and DDR debug access round-trips",
          "[system]") {
  zcu102_platform plat("zcu102", platform_config());
  // Untimed access works during elaboration (image loading before sc_start) ...
  const auto image = pattern(10000, 3);
  plat.ddr_write_dbg(0x1000'0000, image.data(), image.size());
  sc_core::sc_start();  // no HP port, Plen-Module or BRAM controller bound: still elaborates
  // ... and after the run (reading results), whole or from the middle.
  std::vector<std::uint8_t> back(image.size(), 0);
  plat.ddr_read_dbg(0x1000'0000, back.data(), back.size());
  CHECK(back == image);
  std::vector<std::uint8_t> part(16, 0);
  plat.ddr_read_dbg(0x1000'0000 + 5000, part.data(), part.size());
  CHECK(std::equal(part.begin(), part.end(), image.begin() + 5000));
  const auto s = plat.stats();
  CHECK(s.ddr.reads + s.ddr.writes == 0);  // debug accesses are not traffic
  CHECK(s.protocol_violations == 0);
}

TEST_CASE("system: zcu102 platform: a debug access that runs past the DDR's end is out of range", "[system]") {
  zcu102_platform plat("zcu102", platform_config());
  const auto image = pattern(16, 3);
  // 16 bytes from 8 before the end: the last 8 lie beyond the 4 GiB of 2^15 rows x 2^10 columns x 8 B x 16 banks
  CHECK_THROWS_AS(plat.ddr_write_dbg(plat.ddr().capacity_bytes() - 8, image.data(), 16), std::out_of_range);
  CHECK_NOTHROW(plat.ddr_write_dbg(plat.ddr().capacity_bytes() - 16, image.data(), 16));   // the last 16 bytes fit
}

TEST_CASE("system: zcu102 platform with nothing bound routes HPM0 to the timer only and checks every HP port", "[system]") {
  zcu102_platform plat("zcu102", platform_config());
  CHECK(plat.hpm0_router().ranges().size() == 1);  // the timer only: no Plen-Module or BRAM controller bound
  CHECK(plat.hpm0_router().ranges()[0].base == plat.params().address_map.axi_timer.base_bytes);
  for (int n = 0; n < 4; ++n) CHECK(plat.hp_port_checker(n) != nullptr);   // an AXI protocol checker on HP0..HP3
  for (int n = 0; n < 4; ++n) CHECK(plat.hp_port_ps_checker(n) != nullptr);   // and on each one's PS (AXI3) side
}

TEST_CASE("system: zcu102 platform: an AXI-Lite write through the apu socket is posted, and a read after it reaches the timer after it", "[system]") {
  zcu102_platform plat("zcu102", platform_config());
  lite_result write, read, unmapped;
  sc_core::sc_spawn([&] {
    const std::uint64_t tlr0 = plat.params().address_map.axi_timer.base_bytes + platform::axi_timer_reg::tlr0;
    write = apu_access(plat, tlm::TLM_WRITE_COMMAND, tlr0, 0x1234'5678);
    sc_core::wait(write.delay);
    read = apu_access(plat, tlm::TLM_READ_COMMAND, tlr0, 0);
    sc_core::wait(read.delay);
    // Plen-Module control not bound in this test: DECERR.
    unmapped = apu_access(plat, tlm::TLM_READ_COMMAND, plat.params().address_map.plen_control.base_bytes, 0);
  });
  sc_core::sc_start();
  const auto& p = plat.params();
  const double timer_cycle_ns = 1000.0 / p.axi_timer.clock_mhz;
  // facts §5: the write is posted, so the CPU waits only while the interface takes it, a PL cycle
  // (5 ns); it reaches the timer 310 ns after, done 2 timer cycles later (320 ns). The read, called
  // at 5 ns, reaches the timer after the write (device memory keeps their order): it starts its
  // 300 ns path at 20 ns, ends at 320 + 10 = 330 ns, 325 ns after its call.
  const double pl_cycle_ns = 1000.0 / p.axi_interconnect.pl_clock_mhz;
  const double timer_access_ns = p.axi_timer.access_latency_cycles * timer_cycle_ns;
  CHECK(ns(write.delay) == approx_ns(pl_cycle_ns));
  CHECK(ns(read.delay) == approx_ns(p.axi_interconnect.hpm0_write_latency_ns + 2 * timer_access_ns - pl_cycle_ns));
  CHECK(read.status == tlm::TLM_OK_RESPONSE);
  CHECK(read.data == 0x1234'5678u);
  CHECK(unmapped.status == tlm::TLM_ADDRESS_ERROR_RESPONSE);
  const auto s = plat.stats();
  CHECK(s.interconnect.hpm0_reads == 2);
  CHECK(s.interconnect.hpm0_writes == 1);
  CHECK(s.hpm0_decode_errors == 1);
  CHECK(s.protocol_violations == 0);
}

TEST_CASE("system: zcu102 platform: PL slaves bound on the HPM0 map answer at their base addresses", "[system]") {
  const config::Config cfg = platform_config();
  zcu102_platform plat("zcu102", cfg);
  const auto& p = plat.params();
  // The AXI BRAM controller in front of a result BRAM (paper §6), with the platform's defaults.
  platform::bram_array_params bp;
  bp.read_latency_cycles = p.bram.read_latency_cycles;
  bp.ports = p.bram.ports;
  bp.depth = 1024;
  bp.width_bits = 32;
  platform::bram_array results("results", bp);
  platform::axi_bram_controller bram_ctrl("axi_bram_ctrl_0", p.axi_bram_controller);
  bram_ctrl.bram_port.bind(results.s_port);
  plat.bind_bram_controller(bram_ctrl.s_axi);
  // A stand-in for the Plen-Module's s_axi_control: any AXI-Lite target socket binds.
  platform::axi_timer stand_in("plen_control_stand_in", p.axi_timer);
  plat.bind_plen_control(stand_in.s_axi);
  CHECK_THROWS_AS(plat.bind_plen_control(stand_in.s_axi), std::logic_error);
  results.poke(7, 0xCAFE'F00D);

  lite_result word, ctrl, timer_tlr0;
  sc_core::sc_spawn([&] {
    word = apu_access(plat, tlm::TLM_READ_COMMAND, p.address_map.axi_bram_controller.base_bytes + 7 * 4, 0);
    sc_core::wait(word.delay);
    const std::uint64_t tlr0 = p.address_map.plen_control.base_bytes + platform::axi_timer_reg::tlr0;
    const auto w = apu_access(plat, tlm::TLM_WRITE_COMMAND, tlr0, 42);
    sc_core::wait(w.delay);
    ctrl = apu_access(plat, tlm::TLM_READ_COMMAND, tlr0, 0);
    sc_core::wait(ctrl.delay);
    timer_tlr0 = apu_access(plat, tlm::TLM_READ_COMMAND, p.address_map.axi_timer.base_bytes + platform::axi_timer_reg::tlr0,
                            0xFFFF'FFFF);
  });
  sc_core::sc_start();
  CHECK(word.status == tlm::TLM_OK_RESPONSE);
  CHECK(word.data == 0xCAFE'F00Du);
  // 300 ns over HPM0 (60 PL cycles, so the BRAM access starts on a clock edge), then the
  // controller's 2 cycles and the BRAM's 1 read cycle: 315 ns.
  const double cyc = 1000.0 / p.axi_bram_controller.clock_mhz;
  CHECK(ns(word.delay) == approx_ns(p.axi_interconnect.hpm0_read_latency_ns +
                                    (p.axi_bram_controller.read_latency_cycles + bp.read_latency_cycles) * cyc));
  CHECK(ctrl.status == tlm::TLM_OK_RESPONSE);
  CHECK(ctrl.data == 42u);
  CHECK(timer_tlr0.data == 0u);  // the write went to the stand-in, not to the AXI Timer at its own base
  CHECK(plat.hpm0_router().ranges().size() == 3);
  CHECK(plat.stats().hpm0_decode_errors == 0);
  CHECK(plat.stats().protocol_violations == 0);
}

TEST_CASE("system: zcu102 platform: a 4 KB read through hp_port_socket(0) streams at the HP port's latency", "[system]") {
  zcu102_platform plat("zcu102", platform_config());
  const auto image = pattern(4096, 11);
  plat.ddr_write_dbg(0x20'0000, image.data(), image.size());
  double lat = 0;
  std::vector<std::uint8_t> got;
  test::test_initiator pl("pl", [&](test::test_initiator& self) {
    const auto ext = axi::make_incr(4096, 16);
    const auto r = self.read(0x20'0000, 4096, &ext);
    lat = ns(r.delay);
    got = self.buffer;
  });
  pl.socket.bind(plat.hp_port_socket(0));  // HP1..HP3 stay unbound
  plat.trace(nullptr);
  const auto vcd = std::filesystem::temp_directory_path() / ("plensim_zcu102_platform_trace_" + std::to_string(::getpid()));
  sc_core::sc_trace_file* tf = sc_core::sc_create_vcd_trace_file(vcd.c_str());
  trace::vcd_sink sink(tf);
  plat.trace(&sink);
  sc_core::sc_start(2, sc_core::SC_US);  // the read is loosely timed; run on so the VCD has time steps
  sc_core::sc_close_vcd_trace_file(tf);
  CHECK(std::filesystem::file_size(vcd.string() + ".vcd") > 0);
  std::filesystem::remove(vcd.string() + ".vcd");

  const auto& p = plat.params();
  // 256 beats = 16 AXI3 slices. The first slice costs the idle latency (165 ns with the
  // platform file's fitted AFI latency of 2 + 3 cycles); every later slice's data is back before
  // the R channel is free, so the remaining 15 x 16 beats follow at 1 beat per PL cycle.
  const double cyc = 1000.0 / p.hp_port.clock_mhz;
  const unsigned slices = 4096 / (p.hp_port.ps_max_burst_beats * p.hp_port.data_width_bytes);
  const double expect = test::idle_slice_read_ns(p) + (slices - 1) * p.hp_port.ps_max_burst_beats * cyc;
  CHECK(lat == approx_ns(expect));
  CHECK(got == image);
  const auto s = plat.stats();
  CHECK(s.hp[0].bytes_read == 4096);
  CHECK(s.hp[0].ps_bursts == slices);
  CHECK(s.ddr.bytes_read == 4096);
  CHECK(plat.hp_port_checker(0)->transactions() == 1);
  CHECK(plat.hp_port_ps_checker(0)->transactions() == slices);   // each AXI3 slice checked on the PS side
  CHECK(s.protocol_violations == 0);
}

TEST_CASE("system: zcu102 platform: HP1 and HP2 share one XPI, HP0 and HP3 do not", "[system]") {
  const config::Config cfg = platform_config();
  zcu102_platform shared("shared", cfg);
  zcu102_platform separate("separate", cfg, {.check_protocol = false});  // also: sockets without checkers
  const auto& xpi = shared.params().axi_interconnect.xpi_of_hp;
  CHECK(xpi[1] == xpi[2]);  // facts §3 / UG1085: XPI4
  CHECK(xpi[0] != xpi[1]);
  CHECK(xpi[3] != xpi[1]);
  CHECK(xpi[0] != xpi[3]);

  // Per port one PL master that reads 4 KB and writes 4 KB at the same time, from t = 0:
  // 2 x 6.4 GB/s of demand, more than one XPI carries (16 B x 533.33 MHz x 16/17 = 8.03 GB/s).
  std::vector<std::unique_ptr<test::test_initiator>> masters;
  sc_core::sc_time shared_done, separate_done;
  auto master = [&](zcu102_platform& plat, int port, std::uint64_t addr, sc_core::sc_time& done) {
    auto body = [addr, &done](test::test_initiator& self) {
      auto transfer = [&self, &done](tlm::tlm_command cmd, std::uint64_t at) {
        std::vector<std::uint8_t> buf(4096, 0x5A);
        const auto ext = axi::make_incr(4096, 16);
        const auto r = self.transact(cmd, at, buf.data(), 4096, &ext);
        done = std::max(done, sc_core::sc_time_stamp() + r.delay);
      };
      auto rd = sc_core::sc_spawn([transfer, addr] { transfer(tlm::TLM_READ_COMMAND, addr); });
      auto wr = sc_core::sc_spawn([transfer, addr] { transfer(tlm::TLM_WRITE_COMMAND, addr + 0x2000); });
      sc_core::wait(rd.terminated_event() & wr.terminated_event());
    };
    masters.push_back(std::make_unique<test::test_initiator>(
        (std::string(plat.basename()) + "_pl" + std::to_string(port)).c_str(), body));
    masters.back()->socket.bind(plat.hp_port_socket(port));
  };
  // The four streams lie in four DDR bank groups (8 KiB apart), so the DRAM is not what limits.
  master(shared, 1, 0x10'0000, shared_done);
  master(shared, 2, 0x10'4000, shared_done);
  master(separate, 0, 0x10'0000, separate_done);
  master(separate, 3, 0x10'4000, separate_done);
  sc_core::sc_start();
  REQUIRE(separate.hp_port_checker(0) == nullptr);

  const auto& p = shared.params();
  const double xpi_cycle_ns = 1000.0 / p.axi_interconnect.xpi_clock_mhz;
  const unsigned slice_bytes = p.hp_port.ps_max_burst_beats * p.hp_port.data_width_bytes;
  // Each 256 B slice (read or write) occupies its XPI for 16 data cycles + 1 arbitration cycle.
  const double per_port_ns = 2 * (4096 / slice_bytes) *
                             (slice_bytes / p.axi_interconnect.xpi_data_width_bytes +
                              p.axi_interconnect.xpi_arbitration_cycles) *
                             xpi_cycle_ns;
  const auto sh = shared.stats().interconnect;
  const auto se = separate.stats().interconnect;
  CHECK(ns(sh.xpi_busy[xpi[1]]) == approx_ns(2 * per_port_ns));  // both ports' data through one XPI
  CHECK(ns(se.xpi_busy[xpi[0]]) == approx_ns(per_port_ns));
  CHECK(ns(se.xpi_busy[xpi[3]]) == approx_ns(per_port_ns));
  CHECK(sh.bursts[1] == 32);
  CHECK(sh.bursts[2] == 32);
  // Contention: 16 KB through one XPI take longer than 8 KB through each of two.
  INFO("shared " << shared_done << ", separate " << separate_done);
  CHECK(sh.xpi_wait[xpi[1]] > se.xpi_wait[xpi[0]] + se.xpi_wait[xpi[3]]);
  CHECK(shared_done > separate_done);
  CHECK(shared.stats().protocol_violations == 0);
}

TEST_CASE("system: zcu102 platform: the stats count protocol violations and keep the first, naming its checker", "[system]") {
  zcu102_platform plat("zcu102", platform_config());
  test::test_initiator pl("pl", [](test::test_initiator& self) {
    // 60 B from byte 8 of a 16 B beat touch 5 beats; AxLEN says 4 (ceil(60 / 16)): one violation.
    const auto ext = axi::make_incr(60, 16);
    self.read(0x20'0008, 60, &ext);
  });
  pl.socket.bind(plat.hp_port_socket(0));
  sc_core::sc_start();
  const auto s = plat.stats();
  CHECK(s.protocol_violations == 1);
  CHECK(s.first_protocol_violation == "zcu102.chk_hp0: data length 60 B needs 5 beats, AxLEN says 4");
}
