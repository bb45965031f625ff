// configs/platform/zcu102.yaml -> the platform modules' param structs (model/platform/platform_config.h).
#include <unistd.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "kernels/errors.h"
#include "model/config/config.h"
#include "model/hls/hls_config.h"
#include "model/platform/platform_config.h"

using namespace plensim;
using namespace plensim::platform;
using config::Config;

namespace {
const std::string kPlatformFile = std::string(PLENSIM_SOURCE_DIR) + "/configs/platform/zcu102.yaml";

std::string platform_text() {
  std::ifstream in(kPlatformFile);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The platform file with the value of `key_in_section` (e.g. "  cl_cycles:") replaced; `line`
// gets the 1-based line of the edit.
std::string edited(const std::string& key_in_section, const std::string& section, const std::string& value,
                   int& line) {
  std::string text = platform_text();
  const auto sec = text.find("\n" + section + ":\n");
  REQUIRE(sec != std::string::npos);
  const auto at = text.find("\n" + key_in_section, sec);
  REQUIRE(at != std::string::npos);
  const auto value_start = text.find(':', at + 1) + 1;
  const auto value_end = text.find('#', value_start);
  text.replace(value_start, value_end - value_start, " " + value + "  ");
  line = 2 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  return text;
}

std::string where(int line) { return kPlatformFile + ":" + std::to_string(line); }
}  // namespace

TEST_CASE("system: platform config: every param struct loaded from zcu102.yaml equals its documented default", "[system]") {
  const Config cfg = Config::load(kPlatformFile);
  const platform_params p = platform_params_from_config(cfg);

  const ddr4_params d{};
  CHECK(p.ddr4.tck_ns == d.tck_ns);
  CHECK(p.ddr4.bus_width_bytes == d.bus_width_bytes);
  CHECK(p.ddr4.burst_length_beats == d.burst_length_beats);
  CHECK(p.ddr4.cl_cycles == d.cl_cycles);
  CHECK(p.ddr4.cwl_cycles == d.cwl_cycles);
  CHECK(p.ddr4.trcd_cycles == d.trcd_cycles);
  CHECK(p.ddr4.trp_cycles == d.trp_cycles);
  CHECK(p.ddr4.tras_ns == d.tras_ns);
  CHECK(p.ddr4.trc_ns == d.trc_ns);
  CHECK(p.ddr4.tfaw_ns == d.tfaw_ns);
  CHECK(p.ddr4.trefi_ns == d.trefi_ns);
  CHECK(p.ddr4.trfc_ns == d.trfc_ns);
  CHECK(p.ddr4.twr_ns == d.twr_ns);
  CHECK(p.ddr4.tccd_s_cycles == d.tccd_s_cycles);
  CHECK(p.ddr4.tccd_l_cycles == d.tccd_l_cycles);
  CHECK(p.ddr4.trrd_s_cycles == d.trrd_s_cycles);
  CHECK(p.ddr4.trrd_l_cycles == d.trrd_l_cycles);
  CHECK(p.ddr4.twtr_s_cycles == d.twtr_s_cycles);
  CHECK(p.ddr4.twtr_l_cycles == d.twtr_l_cycles);
  CHECK(p.ddr4.trtp_cycles == d.trtp_cycles);
  CHECK(p.ddr4.read_to_write_turnaround_cycles == d.read_to_write_turnaround_cycles);
  CHECK(p.ddr4.bank_groups == d.bank_groups);
  CHECK(p.ddr4.banks_per_group == d.banks_per_group);
  CHECK(p.ddr4.column_bits == d.column_bits);
  CHECK(p.ddr4.row_bits == d.row_bits);
  CHECK(p.ddr4.queue_depth == d.queue_depth);
  CHECK(p.ddr4.ctrl_phy_overhead_ns == d.ctrl_phy_overhead_ns);  // 60 - 34 x 0.9375, exact in binary
  CHECK(p.ddr4.refresh_enabled == d.refresh_enabled);

  const hp_port_params h{};
  CHECK(p.hp_port.clock_mhz == h.clock_mhz);
  CHECK(p.hp_port.data_width_bytes == h.data_width_bytes);
  CHECK(p.hp_port.read_cmd_queue_depth == h.read_cmd_queue_depth);
  CHECK(p.hp_port.write_cmd_queue_depth == h.write_cmd_queue_depth);
  CHECK(p.hp_port.max_ids == h.max_ids);
  CHECK(p.hp_port.issuing_capability == h.issuing_capability);
  CHECK(p.hp_port.read_fifo_beats == h.read_fifo_beats);
  CHECK(p.hp_port.write_fifo_beats == h.write_fifo_beats);
  CHECK(p.hp_port.ps_max_burst_beats == h.ps_max_burst_beats);
  // Fitted on Table 3's Combination row (docs/calibration-method.md), below the struct's facts-§4
  // estimate of 8 + 8 cycles: a round trip of 6, 3 each way.
  CHECK(p.hp_port.afi_request_latency_cycles == 2u);
  CHECK(p.hp_port.afi_response_latency_cycles == 3u);

  const axi::protocol_checker_params c{};  // its defaults are the HP port's PL side (AXI4, 128 bit)
  CHECK(p.hp_port_checker.bus_width_bytes == c.bus_width_bytes);
  CHECK(p.hp_port_checker.max_burst_beats == c.max_burst_beats);
  CHECK(p.hp_port_checker.lite == c.lite);
  CHECK(p.hp_port_checker.require_extension == c.require_extension);
  CHECK(p.hp_port_checker.report_errors == c.report_errors);
  // HPM0_FPD: 128 bit, at most BL16 (facts §5).
  CHECK(p.hpm0_checker.bus_width_bytes == 16);
  CHECK(p.hpm0_checker.max_burst_beats == 16);
  CHECK_FALSE(p.hpm0_checker.lite);

  const axi_interconnect_params i{};
  CHECK(p.axi_interconnect.xpi_of_hp == i.xpi_of_hp);
  CHECK(p.axi_interconnect.xpi_clock_mhz == i.xpi_clock_mhz);
  CHECK(p.axi_interconnect.xpi_data_width_bytes == i.xpi_data_width_bytes);
  CHECK(p.axi_interconnect.xpi_arbitration_cycles == i.xpi_arbitration_cycles);
  CHECK(p.axi_interconnect.hpm0_read_latency_ns == i.hpm0_read_latency_ns);
  CHECK(p.axi_interconnect.hpm0_write_latency_ns == i.hpm0_write_latency_ns);
  CHECK(p.axi_interconnect.pl_clock_mhz == i.pl_clock_mhz);
  CHECK(p.axi_interconnect.hpm0_read_gap_cycles == i.hpm0_read_gap_cycles);

  const axi_timer_params t{};
  CHECK(p.axi_timer.clock_mhz == t.clock_mhz);
  CHECK(p.axi_timer.access_latency_cycles == t.access_latency_cycles);

  CHECK(p.gic.irq_latency_ns == gic_params{}.irq_latency_ns);

  const axi_bram_controller_params b{};
  CHECK(p.axi_bram_controller.clock_mhz == b.clock_mhz);
  CHECK(p.axi_bram_controller.read_latency_cycles == b.read_latency_cycles);
  CHECK(p.axi_bram_controller.write_latency_cycles == b.write_latency_cycles);

  CHECK(p.bram.ports == bram_params{}.ports);
  CHECK(p.bram.read_latency_cycles == 2);  // facts §2: 1 + the output register HLS enables
  CHECK(p.bram_device.ramb36_count == bram_device_params{}.ramb36_count);
  CHECK(p.bram_device.bram18k_available() == 1824);  // facts §0
  CHECK(p.bram_device.energy_per_access_pj == bram_device_params{}.energy_per_access_pj);
  CHECK(p.dsp_device.dsp48e2_count == 2520);  // facts §1

  const axi_lite_params l{};
  CHECK(p.axi_lite.ctrl_offset_bytes == l.ctrl_offset_bytes);
  CHECK(p.axi_lite.gie_offset_bytes == l.gie_offset_bytes);
  CHECK(p.axi_lite.ier_offset_bytes == l.ier_offset_bytes);
  CHECK(p.axi_lite.isr_offset_bytes == l.isr_offset_bytes);
  CHECK(p.axi_lite.args_offset_bytes == l.args_offset_bytes);
  CHECK(p.axi_lite.arg_stride_bytes == l.arg_stride_bytes);

  const address_map_params m{};
  for (auto [got, want] : {std::pair{p.address_map.hpm0_window, m.hpm0_window},
                           std::pair{p.address_map.axi_timer, m.axi_timer},
                           std::pair{p.address_map.plen_control, m.plen_control},
                           std::pair{p.address_map.axi_bram_controller, m.axi_bram_controller}}) {
    CHECK(got.base_bytes == want.base_bytes);
    CHECK(got.size_bytes == want.size_bytes);
  }
  CHECK(p.address_map.axi_timer.base_bytes == 0xA0000000u);
  CHECK(p.address_map.plen_control.base_bytes == 0xA0010000u);
  CHECK(p.address_map.axi_bram_controller.base_bytes == 0xA0080000u);

  CHECK(p.ps_driver_memory.frame_buffers_base_bytes == ps_driver_params_memory{}.frame_buffers_base_bytes);
  CHECK(p.ps_driver_memory.frame_buffer_alignment_bytes == ps_driver_params_memory{}.frame_buffer_alignment_bytes);
  CHECK(p.ps_driver_memory.frame_buffers_base_bytes == 0x10000000u);   // the frame buffer slots 0x10..0x12 x 2^24

  CHECK(p.power.ps_w == power_params{}.ps_w);
  CHECK(p.power.device_static_w == power_params{}.device_static_w);
  CHECK(p.power.ddr_energy_pj_per_bit == power_params{}.ddr_energy_pj_per_bit);
}

TEST_CASE("system: platform config: an out-of-range platform value names file, line and key", "[system]") {
  int line = 0;
  {
    const std::string text = edited("  read_cmd_queue_depth_entries:", "hp_port", "0", line);
    const Config cfg = Config::parse(text, kPlatformFile);
    CHECK_THROWS_WITH(hp_port_params_from_config(cfg),
                      where(line) + ": key 'hp_port.read_cmd_queue_depth_entries': expected an "
                                    "integer in [1, 65536], got '0'");
  }
  {  // a queue of 2^32 - 1 entries ran out of memory allocating it
    const std::string text = edited("  queue_depth_entries:", "ddr4_controller", "4294967295", line);
    const Config cfg = Config::parse(text, kPlatformFile);
    CHECK_THROWS_WITH(ddr4_params_from_config(cfg), where(line) + ": key 'ddr4_controller.queue_depth_entries': expected an "
                                                                  "integer in [1, 65536], got '4294967295'");
  }
  {  // an AXI bus is 8 to 1024 bits wide
    const std::string text = edited("  xpi_data_width_bytes:", "axi_interconnect", "1000000", line);
    const Config cfg = Config::parse(text, kPlatformFile);
    CHECK_THROWS_WITH(axi_interconnect_params_from_config(cfg), Catch::Matchers::StartsWith(where(line) + ": key 'axi_interconnect.xpi_data_width_bytes'"));
  }
  {
    const std::string text = edited("  xpi_clock_mhz:", "axi_interconnect", "0", line);
    const Config cfg = Config::parse(text, kPlatformFile);
    CHECK_THROWS_WITH(axi_interconnect_params_from_config(cfg),
                      where(line) + ": key 'axi_interconnect.xpi_clock_mhz': expected a number in [1, 100000], got '0'");
  }
  {  // derived rule: the DDR address decode needs power-of-two bank groups
    const std::string text = edited("  bank_groups_count:", "ddr4_controller", "3", line);
    const Config cfg = Config::parse(text, kPlatformFile);
    CHECK_THROWS_WITH(ddr4_params_from_config(cfg),
                      where(line) + ": key 'ddr4_controller.bank_groups_count': expected a power of two, got '3'");
  }
  {  // a DRAM row must hold a 4 KB AXI access: 2^8 x 8 bytes = 2 KB does not
    const std::string text = edited("  column_bits:", "ddr4_controller", "8", line);
    const Config cfg = Config::parse(text, kPlatformFile);
    CHECK_THROWS_WITH(ddr4_params_from_config(cfg),
                      Catch::StartsWith(where(line) + ": key 'ddr4_controller.column_bits': expected a DRAM row") &&
                          Catch::Contains("got '8' (a row of 2048 bytes)"));
  }
  {  // DDR4 bursts are BL8 or the BC4 chop
    const std::string text = edited("  burst_length_beats:", "ddr4_controller", "3", line);
    const Config cfg = Config::parse(text, kPlatformFile);
    CHECK_THROWS_WITH(ddr4_params_from_config(cfg),
                      where(line) + ": key 'ddr4_controller.burst_length_beats': expected one of 4, 8 (DDR4: BL8, or BC4 burst chop), got '3'");
  }
  {  // the controller + PHY overhead is a duration
    const std::string text = edited("  ctrl_phy_overhead_ns:", "ddr4_controller", "-1", line);
    const Config cfg = Config::parse(text, kPlatformFile);
    CHECK_THROWS_WITH(ddr4_params_from_config(cfg),
                      Catch::StartsWith(where(line) + ": key 'ddr4_controller.ctrl_phy_overhead_ns'"));
  }
  {  // a value documenting the model must agree with it
    const std::string text = edited("  pl_irq_lines_count:", "gic", "8", line);
    const Config cfg = Config::parse(text, kPlatformFile);
    CHECK_THROWS_WITH(gic_params_from_config(cfg), Catch::StartsWith(where(line) + ": key 'gic.pl_irq_lines_count': expected 16"));
  }
  {
    const std::string text = edited("  hp_xpi_ports:", "axi_interconnect", "[3, 4, 6, 5]", line);
    const Config cfg = Config::parse(text, kPlatformFile);
    CHECK_THROWS_WITH(axi_interconnect_params_from_config(cfg),
                      where(line) + ": key 'axi_interconnect.hp_xpi_ports': expected XPI indices in [0, 5], got '6' for HP2");
  }
  {  // address map: overlapping slaves
    const std::string text = edited("  plen_control_base_bytes:", "address_map", "0xA0000000", line);
    const Config cfg = Config::parse(text, kPlatformFile);
    CHECK_THROWS_WITH(address_map_params_from_config(cfg),
                      where(line) + ": key 'address_map.plen_control_base_bytes': range overlaps axi_timer");
  }
}

TEST_CASE("system: platform config: a refresh interval too short for the longest DDR command sequence is refused", "[system]") {
  // With tRFC = 350 ns, tREFI = 360 ns leaves 10 ns between refreshes; a request whose commands
  // can never fit there would wait for ever. tRFC in whole clocks is 374 tCK = 350.625 ns. The
  // longest sequence from zcu102.yaml's timings, each ns timing in whole clocks: overhead 28.125 +
  // (tRAS 36 + tRC 51 + tFAW 32 + tWR 16 + tRP 15 twice (the conflict's PRE and the one before the
  // REF) + tRCD 15 + CL 15 + tRRD_L 6 + tWTR_L 8 + tRTP 8 + tRTW 7 + a 4 KiB access unaligned,
  // 65 BL8s tCCD_L apart, 64 x 6 + 4) x 0.9375 = 28.125 + 612 x 0.9375 = 601.875 ns; 952.5 ns in all.
  int line = 0;
  const std::string text = edited("  trefi_ns:", "ddr4_controller", "360", line);
  const Config cfg = Config::parse(text, kPlatformFile);
  CHECK_THROWS_WITH(ddr4_params_from_config(cfg),
                    Catch::StartsWith(where(line) + ": key 'ddr4_controller.trefi_ns': expected at least 952.5 ns: tRFC (350.625") &&
                        Catch::Contains("(601.875 ns, a 4 KiB access, at tCK 0.9375 ns from ") && Catch::Contains("zcu102.yaml:") && Catch::Contains("), got '360'"));
}

TEST_CASE("system: platform config: an invalid override in a design file names the design file", "[system]") {
  const auto dir = std::filesystem::temp_directory_path() / ("plensim_platform_config_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto design = dir / "design.yaml";
  {
    std::ofstream out(design);
    out << "include: " << kPlatformFile << "\n"
        << "gic:\n"
        << "  software_stack: rtos\n";
  }
  const Config cfg = Config::load(design);
  CHECK_THROWS_WITH(gic_params_from_config(cfg),
                    design.string() + ":3: key 'gic.software_stack': expected one of 'baremetal', 'linux_user', got 'rtos'");
  std::filesystem::remove_all(dir);
}

TEST_CASE("system: platform config: check_all_used passes after all loaders ran on the platform file", "[system]") {
  const Config cfg = Config::load(kPlatformFile);
  (void)platform_params_from_config(cfg);
  (void)hls::hls_defaults_from_config(cfg);
  // The Plen-Module's own sections are read by its loaders, not the platform's.
  std::vector<std::string> unused;
  bool design_sections = false;
  for (const auto& key : cfg.unused_keys()) {
    if (key.starts_with("plen_module.") || key.starts_with("hls_operators.")) design_sections = true;
    else unused.push_back(key);
  }
  CHECK(unused.empty());
  for (const auto& key : unused) UNSCOPED_INFO("unused: " << key);
  if (!design_sections) CHECK_NOTHROW(cfg.check_all_used());
}

TEST_CASE("system: platform config: PL-side clocks follow clock.pl_clock_mhz unless a module sets its own", "[system]") {
  Config cfg = Config::load(kPlatformFile);
  cfg.set("clock.pl_clock_mhz", "250");
  cfg.set("hp_port.clock_mhz", "300");
  const platform_params p = platform_params_from_config(cfg);
  CHECK(p.hp_port.clock_mhz == 300.0);
  CHECK(p.axi_interconnect.pl_clock_mhz == 250.0);
  CHECK(p.axi_timer.clock_mhz == 250.0);
  CHECK(p.axi_bram_controller.clock_mhz == 250.0);
  const auto unused = cfg.unused_keys();
  CHECK(std::find(unused.begin(), unused.end(), "hp_port.clock_mhz") == unused.end());
}

TEST_CASE("system: platform config: device counts beyond any FPGA's are refused, not wrapped", "[system]") {
  // 2^31 RAMB36 made 2^32 BRAM_18K, which wrapped to 0 (a design of 7 needed more than the device had).
  Config cfg = Config::load(kPlatformFile);
  cfg.set("bram.ramb36_count", "2147483648");
  CHECK_THROWS_WITH(bram_device_params_from_config(cfg),
                    Catch::Matchers::Contains("key 'bram.ramb36_count': expected an integer in [1, 1000000], got '2147483648'"));
  cfg.set("bram.ramb36_count", "912");
  cfg.set("dsp.dsp48e2_count", "2147483648");
  CHECK_THROWS_WITH(dsp_device_params_from_config(cfg),
                    Catch::Matchers::Contains("key 'dsp.dsp48e2_count': expected an integer in [1, 1000000], got '2147483648'"));
}

TEST_CASE("system: platform config: power parameters beyond any board's are refused, so the report's power stays finite", "[system]") {
  // 1e308 pJ per busy stage-cycle x 6.1e6 busy cycles overflowed to infinity: report.json wrote
  // "total_w": null. The bounds (1 kW, 10^4 pJ per bit or access, 10^7 pJ per cycle) are far above
  // the fitted figures and keep every product finite.
  Config cfg = Config::load(kPlatformFile);
  cfg.set("power.pl_active_cycle_energy_pj", "1e308");
  CHECK_THROWS_WITH(power_params_from_config(cfg),
                    Catch::Matchers::Contains("key 'power.pl_active_cycle_energy_pj': expected a number in [0, 1e+07], got '1e308'"));
  cfg.set("power.pl_active_cycle_energy_pj", "14618");
  cfg.set("power.ps_w", "1e300");
  CHECK_THROWS_WITH(power_params_from_config(cfg), Catch::Matchers::Contains("key 'power.ps_w': expected a number in [0, 1000]"));
  cfg.set("power.ps_w", "1000");   // the bound itself is allowed
  CHECK(power_params_from_config(cfg).ps_w == 1000.0);
  cfg.set("bram.energy_per_access_pj", "1e5");
  CHECK_THROWS_WITH(bram_device_params_from_config(cfg), Catch::Matchers::Contains("key 'bram.energy_per_access_pj'"));
}

TEST_CASE("system: platform config: frame buffers off their alignment, or an alignment not a power of two, are refused naming the key", "[system]") {
  Config cfg = Config::load(kPlatformFile);
  cfg.set("ps_driver.frame_buffers_base_bytes", "0x10080000");   // 512 KiB past a 16 MiB boundary
  CHECK_THROWS_WITH(ps_driver_memory_params_from_config(cfg),
                    Catch::Matchers::Contains("key 'ps_driver.frame_buffers_base_bytes': expected a multiple of "
                                              "frame_buffer_alignment_bytes (0x1000000), got '0x10080000'"));
  cfg.set("ps_driver.frame_buffers_base_bytes", "0x10000000");
  cfg.set("ps_driver.frame_buffer_alignment_bytes", "0x3000");
  CHECK_THROWS_WITH(ps_driver_memory_params_from_config(cfg),
                    Catch::Matchers::Contains("key 'ps_driver.frame_buffer_alignment_bytes': expected a power of two, got '0x3000'"));
  cfg.set("ps_driver.frame_buffer_alignment_bytes", "0x100000");   // 1 MiB: the base 0x10000000 is a multiple
  CHECK(ps_driver_memory_params_from_config(cfg).frame_buffer_alignment_bytes == 0x100000u);
}

TEST_CASE("system: platform config: derived parameters (ISR latency, BRAM output register)", "[system]") {
  Config cfg = Config::load(kPlatformFile);
  cfg.set("gic.software_stack", "linux_user");
  cfg.set("bram.output_register", "false");
  CHECK(gic_params_from_config(cfg).irq_latency_ns == cfg.get_ns("gic.isr_entry_latency_linux_user_ns"));
  CHECK(bram_params_from_config(cfg).read_latency_cycles == 1);  // UG573: 1 without the output register
}
