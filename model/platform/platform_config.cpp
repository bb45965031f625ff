#include "model/platform/platform_config.h"
#include "model/platform/pl_clock.h"

#include <cstdio>
#include <algorithm>
#include <bit>
#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "kernels/errors.h"
#include "tlm/axi_extension.h"

namespace plensim::platform {

using config::at_least;
using config::between;
using config::Config;
using config::greater_than;

double checked_pl_clock_mhz(const Config& cfg, std::string_view key) {
  const double fmax = cfg.get_mhz("clock.pl_clock_max_mhz");
  const double mhz = cfg.get_mhz(key);
  if (mhz > fmax) {
    std::ostringstream text;
    text << "expected at most " << fmax << " MHz (clock.pl_clock_max_mhz: the PL's global clock tree cannot run faster, DS925), got '"
         << mhz << "'";
    cfg.fail_key(key, text.str());
  }
  return mhz;
}

std::string hex_text(std::uint64_t v) {
  char text[19];
  std::snprintf(text, sizeof text, "0x%llx", static_cast<unsigned long long>(v));
  return text;
}

namespace {

constexpr auto kMaxLatencyCycles = static_cast<unsigned>(Config::kMaxLatencyCycles);
// Upper bounds of the power model's parameters, far above any FPGA board's (the fitted figures are
// 3 W, 15 pJ and ~1.5e4 pJ): they keep every product of a count and an energy finite, so the
// report never holds an infinite (JSON null) power.
constexpr double kMaxPowerW = 1e3;
constexpr double kMaxEnergyPerBitPj = 1e4;
constexpr double kMaxEnergyPerAccessPj = 1e4;
constexpr double kMaxEnergyPerCyclePj = 1e7;
// The most entries a controller's or port's request queue takes: far beyond any real CAM, and small
// enough that the model's queues are allocated without exhausting memory.
constexpr unsigned kMaxQueueEntries = 65536;


std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}


unsigned get_unsigned(const Config& cfg, std::string_view key, const config::Range<unsigned>& range) {
  return cfg.get<unsigned>(key, range);
}

unsigned get_power_of_two(const Config& cfg, std::string_view key, const config::Range<unsigned>& range) {
  const unsigned v = cfg.get<unsigned>(key, range);
  if (!std::has_single_bit(v)) cfg.fail_key(key, "expected a power of two, got '" + std::to_string(v) + "'");
  return v;
}

unsigned get_one_of(const Config& cfg, std::string_view key, std::initializer_list<unsigned> allowed,
                    const std::string& why) {
  const unsigned v = cfg.get<unsigned>(key);
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string list;
    for (unsigned a : allowed) list += (list.empty() ? "" : ", ") + std::to_string(a);
    cfg.fail_key(key, "expected one of " + list + " (" + why + "), got '" + std::to_string(v) + "'");
  }
  return v;
}

// A key documenting a value the model implements but cannot change: it must agree.
void require_equal(const Config& cfg, std::string_view key, unsigned model_value, const std::string& model) {
  const unsigned v = cfg.get<unsigned>(key);
  if (v != model_value)
    cfg.fail_key(key,
             "expected " + std::to_string(model_value) + " (" + model + "), got '" + std::to_string(v) + "'");
}

// PL-side clock of a module: its own <section>.clock_mhz (or `own_key`) if set, else clock.pl_clock_mhz.
double pl_clock_mhz(const Config& cfg, const std::string& own_key) {
  return checked_pl_clock_mhz(cfg, cfg.has(own_key) ? own_key : "clock.pl_clock_mhz");
}

std::uint64_t get_address(const Config& cfg, std::string_view key) {
  return static_cast<std::uint64_t>(cfg.get_bytes(key));
}

address_range get_range(const Config& cfg, const std::string& name) {
  const std::string base_key = "address_map." + name + "_base_bytes";
  const std::string size_key = "address_map." + name + "_size_bytes";
  address_range r{get_address(cfg, base_key),
                  static_cast<std::uint64_t>(cfg.get_bytes(size_key, at_least<std::int64_t>(1)))};
  if (!std::has_single_bit(r.size_bytes))
    cfg.fail_key(size_key, "expected a power of two, got '" + hex_text(r.size_bytes) + "'");
  if (r.base_bytes % r.size_bytes != 0)
    cfg.fail_key(base_key, "expected a multiple of the size " + hex_text(r.size_bytes) + ", got '" + hex_text(r.base_bytes) + "'");
  return r;
}

}  // namespace

ddr4_params ddr4_params_from_config(const Config& cfg) {
  ddr4_params p;
  // A clock of at most 100 GHz, the bound every _mhz key has (1e-300 ns ran as a plausible DDR).
  constexpr double kShortestClockPeriodNs = 1e3 / Config::kMaxClockMhz;
  p.tck_ns = cfg.get_ns("ddr4_controller.tck_ns", at_least(kShortestClockPeriodNs));
  // The address decode takes byte, bank-group and bank bits as bit fields.
  p.bus_width_bytes = get_power_of_two(cfg, "ddr4_controller.bus_width_bytes", between(1u, 64u));
  p.burst_length_beats = get_one_of(cfg, "ddr4_controller.burst_length_beats", {4, 8}, "DDR4: BL8, or BC4 burst chop");
  // JEDEC DDR4 latencies are at most a few dozen clocks; 255 leaves room for experiments.
  p.cl_cycles = get_unsigned(cfg, "ddr4_controller.cl_cycles", between(1u, 255u));
  p.cwl_cycles = get_unsigned(cfg, "ddr4_controller.cwl_cycles", between(1u, 255u));
  p.trcd_cycles = get_unsigned(cfg, "ddr4_controller.trcd_cycles", between(1u, 255u));
  p.trp_cycles = get_unsigned(cfg, "ddr4_controller.trp_cycles", between(1u, 255u));
  p.tras_ns = cfg.get_ns("ddr4_controller.tras_ns");
  p.trc_ns = cfg.get_ns("ddr4_controller.trc_ns");
  p.tfaw_ns = cfg.get_ns("ddr4_controller.tfaw_ns");
  p.trefi_ns = cfg.get_ns("ddr4_controller.trefi_ns", greater_than(0.0));
  p.trfc_ns = cfg.get_ns("ddr4_controller.trfc_ns");   // against tREFI below, blaming tREFI
  p.twr_ns = cfg.get_ns("ddr4_controller.twr_ns");
  // JESD79-4 spacing rules, in tCK; tCCD_S is at least the 4 tCK a BL8 holds the bus.
  p.tccd_s_cycles = get_unsigned(cfg, "ddr4_controller.tccd_s_cycles", between(4u, 255u));
  p.tccd_l_cycles = get_unsigned(cfg, "ddr4_controller.tccd_l_cycles", between(1u, 255u));
  p.trrd_s_cycles = get_unsigned(cfg, "ddr4_controller.trrd_s_cycles", between(1u, 255u));
  p.trrd_l_cycles = get_unsigned(cfg, "ddr4_controller.trrd_l_cycles", between(1u, 255u));
  p.twtr_s_cycles = get_unsigned(cfg, "ddr4_controller.twtr_s_cycles", between(1u, 255u));
  p.twtr_l_cycles = get_unsigned(cfg, "ddr4_controller.twtr_l_cycles", between(1u, 255u));
  p.trtp_cycles = get_unsigned(cfg, "ddr4_controller.trtp_cycles", between(1u, 255u));
  p.read_to_write_turnaround_cycles = get_unsigned(cfg, "ddr4_controller.read_to_write_turnaround_cycles", between(0u, 255u));
  // JESD79-4: within one bank group the spacing is at least that between groups (_L >= _S).
  const struct {
    const char* name;
    unsigned same_group, other_group;
  } spacings[] = {{"tccd", p.tccd_l_cycles, p.tccd_s_cycles}, {"trrd", p.trrd_l_cycles, p.trrd_s_cycles},
                  {"twtr", p.twtr_l_cycles, p.twtr_s_cycles}};
  for (const auto& t : spacings)
    if (t.same_group < t.other_group)
      cfg.fail_key(std::string("ddr4_controller.") + t.name + "_l_cycles",
               std::string("expected at least ") + t.name + "_s_cycles = " + std::to_string(t.other_group) +
                   " (JESD79-4: the same bank group is spaced at least as far as another), got '" + std::to_string(t.same_group) + "'");
  // JESD79-4: a bank's activate-to-activate time holds its row open (tRAS) and closed (tRP).
  if (ddr4_clocks_of(p, p.trc_ns) < ddr4_clocks_of(p, p.tras_ns) + p.trp_cycles) {
    // The value the user most likely changed is the one to blame: tRC itself when the command line
    // (a --set, a sweep's point, whose line the sweep then names) sets it, else another of the rule's
    // keys it sets, else tRC; the message says where each of them is.
    const char* const rule_keys[] = {"ddr4_controller.trc_ns", "ddr4_controller.trp_cycles", "ddr4_controller.tras_ns",
                                     "ddr4_controller.tck_ns"};
    std::string blamed = "ddr4_controller.trc_ns";
    for (const char* k : rule_keys)
      if (cfg.origin(k).file == config::kCommandLineOrigin) {
        blamed = k;
        break;
      }
    auto at = [&](const char* k) { return std::string(k).append(" at ").append(cfg.origin(k).to_string()); };
    cfg.fail_key(blamed, "expected tRC >= tRAS + tRP (JESD79-4): tRC " + number(p.trc_ns) + " ns = " +
                             number(ddr4_clocks_of(p, p.trc_ns)) + " clocks (" + at("ddr4_controller.trc_ns") + "), tRAS " +
                             number(p.tras_ns) + " ns + tRP " + number(p.trp_cycles) + " = " +
                             number(ddr4_clocks_of(p, p.tras_ns) + p.trp_cycles) + " clocks (" + at("ddr4_controller.tras_ns") +
                             ", " + at("ddr4_controller.trp_cycles") + ") at tCK " + number(p.tck_ns) + " ns (" +
                             at("ddr4_controller.tck_ns") + ")");
  }
  p.bank_groups = get_power_of_two(cfg, "ddr4_controller.bank_groups_count", between(1u, 16u));
  p.banks_per_group = get_power_of_two(cfg, "ddr4_controller.banks_per_group_count", between(1u, 16u));
  p.row_bits = get_unsigned(cfg, "ddr4_controller.row_bits", between(1u, 24u));
  p.column_bits = get_unsigned(cfg, "ddr4_controller.column_bits", between(1u, 20u));
  // An AXI burst never crosses 4 KB, and the controller keeps a request inside one DRAM row: so a
  // row (2^column_bits x bus width) must hold a 4 KB access.
  if ((std::uint64_t{p.bus_width_bytes} << p.column_bits) < axi::axi_boundary_bytes)
    cfg.fail_key("ddr4_controller.column_bits",
             "expected a DRAM row (2^column_bits x bus_width_bytes) of at least the " + std::to_string(axi::axi_boundary_bytes) +
                 " bytes an AXI burst may span, got '" + std::to_string(p.column_bits) + "' (a row of " +
                 std::to_string(std::uint64_t{p.bus_width_bytes} << p.column_bits) + " bytes)");
  p.queue_depth = get_unsigned(cfg, "ddr4_controller.queue_depth_entries", between(1u, kMaxQueueEntries));
  // The controller + PHY overhead is the parameter, not the idle read it was calibrated from:
  // then slower DRAM timings (CL, tRCD, tCK) make every read slower, as on the board.
  p.ctrl_phy_overhead_ns = cfg.get_ns("ddr4_controller.ctrl_phy_overhead_ns");
  p.refresh_enabled = cfg.get<bool>("ddr4_controller.refresh_enabled");
  // The controller fits a request's whole command sequence between two refreshes (it waits for the
  // next gap otherwise), so the gap must hold the longest one: a 4 KiB access (the AXI boundary)
  // to a conflicting row, with every spacing rule and write recovery at its worst, and the
  // precharge (tRP) that must follow it before the REF. The ns timings count in whole clocks, as
  // the controller programs them. Its BL8s (one more when unaligned) are column commands tCCD_L
  // apart in one bank.
  const double bursts = static_cast<double>(axi::axi_boundary_bytes) / (p.bus_width_bytes * p.burst_length_beats) + 1;
  const double data_cycles = (bursts - 1) * ddr4_same_group_column_cycles(p) + ddr4_burst_cycles(p);
  const double longest_sequence_ns =
      p.ctrl_phy_overhead_ns +
      (ddr4_clocks_of(p, p.tras_ns) + ddr4_clocks_of(p, p.trc_ns) + ddr4_clocks_of(p, p.tfaw_ns) + ddr4_clocks_of(p, p.twr_ns) +
       2.0 * p.trp_cycles + p.trcd_cycles + std::max(p.cl_cycles, p.cwl_cycles) + std::max(p.trrd_s_cycles, p.trrd_l_cycles) +
       std::max(p.twtr_s_cycles, p.twtr_l_cycles) + p.trtp_cycles + ddr4_read_to_write_cycles(p) + data_cycles) *
          p.tck_ns;
  const double trfc_programmed_ns = ddr4_clocks_of(p, p.trfc_ns) * p.tck_ns;
  if (p.refresh_enabled && ddr4_refresh_interval_clocks(p) * p.tck_ns - trfc_programmed_ns < longest_sequence_ns)
    cfg.fail_key("ddr4_controller.trefi_ns",
             "expected at least " + number(trfc_programmed_ns + longest_sequence_ns) + " ns: tRFC (" + number(trfc_programmed_ns) +
                 " ns in whole clocks) and the gap between refreshes that the longest command sequence needs (" +
                 number(longest_sequence_ns) + " ns, a 4 KiB access, at tCK " + number(p.tck_ns) + " ns from " +
                 cfg.origin("ddr4_controller.tck_ns").to_string() + "), got '" + number(p.trefi_ns) + "'");
  return p;
}

hp_port_params hp_port_params_from_config(const Config& cfg) {
  hp_port_params p;
  p.clock_mhz = pl_clock_mhz(cfg, "hp_port.clock_mhz");
  p.data_width_bytes = get_one_of(cfg, "hp_port.data_width_bytes", {4, 8, 16}, "32/64/128 bit, UG1085");
  p.read_cmd_queue_depth = get_unsigned(cfg, "hp_port.read_cmd_queue_depth_entries", between(1u, kMaxQueueEntries));
  p.write_cmd_queue_depth = get_unsigned(cfg, "hp_port.write_cmd_queue_depth_entries", between(1u, kMaxQueueEntries));
  p.max_ids = get_unsigned(cfg, "hp_port.max_ids", at_least(1u));
  p.issuing_capability = get_unsigned(cfg, "hp_port.issuing_capability_txns", between(1u, 16u));  // UG1085: <= 16
  p.ps_max_burst_beats = get_unsigned(cfg, "hp_port.ps_max_burst_beats", between(1u, axi::axi3_max_beats));
  // A data FIFO must hold at least one PS burst (issuing needs FIFO space for a whole slice).
  p.read_fifo_beats = get_unsigned(cfg, "hp_port.read_fifo_beats", at_least(p.ps_max_burst_beats));
  p.write_fifo_beats = get_unsigned(cfg, "hp_port.write_fifo_beats", at_least(p.ps_max_burst_beats));
  p.afi_request_latency_cycles = get_unsigned(cfg, "hp_port.afi_request_latency_cycles", between(0u, kMaxLatencyCycles));
  p.afi_response_latency_cycles = get_unsigned(cfg, "hp_port.afi_response_latency_cycles", between(0u, kMaxLatencyCycles));
  return p;
}

axi::protocol_checker_params hp_port_checker_params_from_config(const Config& cfg) {
  axi::protocol_checker_params p;
  p.bus_width_bytes = get_one_of(cfg, "hp_port.data_width_bytes", {4, 8, 16}, "32/64/128 bit, UG1085");
  p.max_burst_beats = get_unsigned(cfg, "hp_port.pl_max_burst_beats", between(1u, axi::axi4_max_incr_beats));
  p.lite = false;
  return p;
}

axi::protocol_checker_params hp_port_ps_checker_params(const hp_port_params& hp) {
  axi::protocol_checker_params p;
  p.bus_width_bytes = hp_ps_side_width_bytes;
  p.max_burst_beats = hp.ps_max_burst_beats;
  p.require_extension = true;   // the port gives every slice its AXI extension
  return p;
}

axi_interconnect_params axi_interconnect_params_from_config(const Config& cfg) {
  axi_interconnect_params p;
  const char* xpi_key = "axi_interconnect.hp_xpi_ports";
  const auto xpi = cfg.get<std::vector<int>>(xpi_key);
  if (xpi.size() != hp_port_count)
    cfg.fail_key(xpi_key,
             "expected " + std::to_string(hp_port_count) + " XPI indices (one per HP port), got " +
                 std::to_string(xpi.size()));
  for (unsigned i = 0; i < hp_port_count; ++i) {
    if (xpi[i] < 0 || xpi[i] >= static_cast<int>(xpi_port_count))
      cfg.fail_key(xpi_key,
               "expected XPI indices in [0, " + std::to_string(xpi_port_count - 1) + "], got '" +
                   std::to_string(xpi[i]) + "' for HP" + std::to_string(i));
    p.xpi_of_hp[i] = static_cast<unsigned>(xpi[i]);
  }
  p.xpi_clock_mhz = cfg.get_mhz("axi_interconnect.xpi_clock_mhz");
  // An AXI data bus is 8 to 1024 bits wide, a power of two.
  p.xpi_data_width_bytes = get_power_of_two(cfg, "axi_interconnect.xpi_data_width_bytes", between(1u, 128u));
  p.xpi_arbitration_cycles = get_unsigned(cfg, "axi_interconnect.xpi_arbitration_cycles", between(0u, kMaxLatencyCycles));
  p.hpm0_read_latency_ns = cfg.get_ns("axi_interconnect.hpm0_read_latency_ns");
  p.hpm0_write_latency_ns = cfg.get_ns("axi_interconnect.hpm0_write_latency_ns");
  p.pl_clock_mhz = pl_clock_mhz(cfg, "axi_interconnect.pl_clock_mhz");
  p.hpm0_read_gap_cycles = get_unsigned(cfg, "axi_interconnect.hpm0_read_gap_cycles", between(0u, kMaxLatencyCycles));
  return p;
}

axi::protocol_checker_params hpm0_checker_params_from_config(const Config& cfg) {
  axi::protocol_checker_params p;
  p.bus_width_bytes =
      get_one_of(cfg, "axi_interconnect.hpm0_data_width_bytes", {4, 8, 16}, "32/64/128 bit, UG1085");
  p.max_burst_beats = get_unsigned(cfg, "axi_interconnect.hpm0_max_burst_beats", between(1u, axi::axi3_max_beats));
  p.lite = false;  // AXI4 master; AXI-Lite accesses carry their own extension (lite = true)
  return p;
}

axi_timer_params axi_timer_params_from_config(const Config& cfg) {
  axi_timer_params p;
  p.clock_mhz = pl_clock_mhz(cfg, "axi_timer.clock_mhz");
  require_equal(cfg, "axi_timer.counter_width_bits", 32, "each timer of the model counts 32 bits (64 cascaded), model/platform/axi_timer.h");
  p.access_latency_cycles = get_unsigned(cfg, "axi_timer.access_latency_cycles", between(0u, kMaxLatencyCycles));
  return p;
}

gic_params gic_params_from_config(const Config& cfg) {
  gic_params p;
  require_equal(cfg, "gic.pl_irq_lines_count", gic_f2p_lines, "IRQ_F2P lines of the GIC model, model/platform/gic.h");
  const char* ids_key = "gic.pl_irq_gic_ids";
  const auto ids = cfg.get<std::vector<int>>(ids_key);
  bool same = ids.size() == gic_f2p_lines;
  for (unsigned line = 0; same && line < gic_f2p_lines; ++line)
    same = ids[line] == static_cast<int>(gic::id_of_f2p(line));
  if (!same)
    cfg.fail_key(ids_key, "expected the GIC model's IDs 121..128, 136..143 for IRQ_F2P[0..15] (model/platform/gic.h)");
  enum class trigger { level };
  (void)cfg.get_enum<trigger>("gic.irq_trigger", {{"level", trigger::level}});  // the model is level-sensitive
  const double baremetal_ns = cfg.get_ns("gic.isr_entry_latency_baremetal_ns");
  const double linux_ns = cfg.get_ns("gic.isr_entry_latency_linux_user_ns");
  enum class stack { baremetal, linux_user };
  const stack s = cfg.get_enum<stack>("gic.software_stack",
                                      {{"baremetal", stack::baremetal}, {"linux_user", stack::linux_user}});
  p.irq_latency_ns = s == stack::baremetal ? baremetal_ns : linux_ns;
  return p;
}

axi_bram_controller_params axi_bram_controller_params_from_config(const Config& cfg) {
  axi_bram_controller_params p;
  p.clock_mhz = pl_clock_mhz(cfg, "axi_bram_controller.clock_mhz");
  p.read_latency_cycles = get_unsigned(cfg, "axi_bram_controller.read_latency_cycles", between(0u, kMaxLatencyCycles));
  p.write_latency_cycles = get_unsigned(cfg, "axi_bram_controller.write_latency_cycles", between(0u, kMaxLatencyCycles));
  return p;
}

namespace {
unsigned bram_read_latency(const Config& cfg) {
  // UG573: 1 cycle, +1 with the output register; the schedules know reads of 1 or 2 cycles.
  const unsigned base = get_unsigned(cfg, "bram.read_latency_cycles", between(1u, 2u));
  const bool oreg = cfg.get<bool>("bram.output_register");
  if (base + (oreg ? 1u : 0u) > 2u)
    cfg.fail_key("bram.read_latency_cycles", "expected 1 with output_register: true (a read of at most 2 cycles), got '" +
                                                  std::to_string(base) + "'");
  return base + (oreg ? 1u : 0u);
}
}  // namespace

bram_params bram_params_from_config(const Config& cfg) {
  bram_params p;
  p.ports = get_unsigned(cfg, "bram.port_count", between(1u, 2u));
  p.read_latency_cycles = bram_read_latency(cfg);
  return p;
}

// A device's primitive counts, bounded far above any FPGA's (the largest have tens of thousands
// of DSPs and BRAMs) so that the resource sums stay exact (2^31 RAMB36 wrapped BRAM_18K to 0).
constexpr unsigned kMaxDevicePrimitives = 1'000'000;

dsp_device_params dsp_device_params_from_config(const Config& cfg) {
  dsp_device_params p;
  p.dsp48e2_count = get_unsigned(cfg, "dsp.dsp48e2_count", between(1u, kMaxDevicePrimitives));
  return p;
}

fabric_device_params fabric_device_params_from_config(const Config& cfg) {
  fabric_device_params p;
  p.ff_count = cfg.get<std::uint64_t>("fabric.ff_count", at_least(std::uint64_t{1}));
  return p;
}

bram_device_params bram_device_params_from_config(const Config& cfg) {
  bram_device_params p;
  p.ramb36_count = get_unsigned(cfg, "bram.ramb36_count", between(1u, kMaxDevicePrimitives));
  p.energy_per_access_pj = cfg.get<double>("bram.energy_per_access_pj", between(0.0, kMaxEnergyPerAccessPj));
  // The aspect-ratio table of model/platform/bram.h is fixed; the file documents it.
  unsigned tdp = 0, sdp = 0, capacity = 0;
  for (const bram_aspect& a : bram_aspects(bram_kind::ramb36)) {
    unsigned& widest = a.sdp ? sdp : tdp;
    widest = std::max(widest, a.width_bits);
    capacity = std::max(capacity, a.depth * a.width_bits);
  }
  require_equal(cfg, "bram.ramb36_capacity_bits", capacity, "RAMB36 aspect table, model/platform/bram.h");
  require_equal(cfg, "bram.max_width_tdp_bits", tdp, "RAMB36 aspect table, model/platform/bram.h");
  require_equal(cfg, "bram.max_width_sdp_bits", sdp, "RAMB36 aspect table, model/platform/bram.h");
  return p;
}

axi_lite_params axi_lite_params_from_config(const Config& cfg) {
  axi_lite_params p;
  auto offset = [&](const char* key) {
    const auto v = static_cast<std::uint64_t>(cfg.get_bytes(key));
    if (v % axi::axi_lite_width_bytes != 0)
      cfg.fail_key(key, "expected a multiple of 4 (32-bit AXI-Lite registers), got '" + hex_text(v) + "'");
    return v;
  };
  p.ctrl_offset_bytes = offset("axi_lite.ctrl_offset_bytes");
  p.gie_offset_bytes = offset("axi_lite.gie_offset_bytes");
  p.ier_offset_bytes = offset("axi_lite.ier_offset_bytes");
  p.isr_offset_bytes = offset("axi_lite.isr_offset_bytes");
  p.args_offset_bytes = offset("axi_lite.args_offset_bytes");
  p.arg_stride_bytes = offset("axi_lite.arg_stride_bytes");
  if (p.arg_stride_bytes == 0) cfg.fail_key("axi_lite.arg_stride_bytes", "expected > 0, got '0x0'");
  return p;
}

address_map_params address_map_params_from_config(const Config& cfg) {
  address_map_params m;
  m.hpm0_window = get_range(cfg, "hpm0_window");
  const struct {
    const char* name;
    address_range* range;
  } slaves[] = {{"axi_timer", &m.axi_timer},
                {"plen_control", &m.plen_control},
                {"axi_bram_controller", &m.axi_bram_controller}};
  for (std::size_t i = 0; i < std::size(slaves); ++i) {
    *slaves[i].range = get_range(cfg, slaves[i].name);
    const address_range& r = *slaves[i].range;
    const std::string base_key = std::string("address_map.") + slaves[i].name + "_base_bytes";
    if (r.base_bytes < m.hpm0_window.base_bytes ||
        r.base_bytes + r.size_bytes > m.hpm0_window.base_bytes + m.hpm0_window.size_bytes)
      cfg.fail_key(base_key,
               "range " + hex_text(r.base_bytes) + " + " + hex_text(r.size_bytes) + " lies outside the M_AXI_HPM0_FPD window " +
                   hex_text(m.hpm0_window.base_bytes) + " + " + hex_text(m.hpm0_window.size_bytes));
    for (std::size_t j = 0; j < i; ++j) {
      const address_range& o = *slaves[j].range;
      if (r.base_bytes < o.base_bytes + o.size_bytes && o.base_bytes < r.base_bytes + r.size_bytes)
        cfg.fail_key(base_key, std::string("range overlaps ") + slaves[j].name);
    }
  }
  return m;
}

ps_driver_params_memory ps_driver_memory_params_from_config(const Config& cfg) {
  ps_driver_params_memory p;
  const std::string align_key = "ps_driver.frame_buffer_alignment_bytes", base_key = "ps_driver.frame_buffers_base_bytes";
  p.frame_buffer_alignment_bytes = static_cast<std::uint64_t>(cfg.get_bytes(align_key, between<std::int64_t>(4096, std::int64_t{1} << 30)));
  if (!std::has_single_bit(p.frame_buffer_alignment_bytes))
    cfg.fail_key(align_key, "expected a power of two, got '" + hex_text(p.frame_buffer_alignment_bytes) + "'");
  p.frame_buffers_base_bytes = static_cast<std::uint64_t>(cfg.get_bytes(base_key));
  if (p.frame_buffers_base_bytes % p.frame_buffer_alignment_bytes != 0)
    cfg.fail_key(base_key, "expected a multiple of frame_buffer_alignment_bytes (" + hex_text(p.frame_buffer_alignment_bytes) +
                               "), got '" + hex_text(p.frame_buffers_base_bytes) + "'");
  return p;
}

power_params power_params_from_config(const Config& cfg) {
  power_params p;
  p.ps_w = cfg.get<double>("power.ps_w", between(0.0, kMaxPowerW));
  p.device_static_w = cfg.get<double>("power.device_static_w", between(0.0, kMaxPowerW));
  p.ddr_energy_pj_per_bit = cfg.get<double>("power.ddr_energy_pj_per_bit", between(0.0, kMaxEnergyPerBitPj));
  p.pl_active_cycle_energy_pj = cfg.get<double>("power.pl_active_cycle_energy_pj", between(0.0, kMaxEnergyPerCyclePj));
  return p;
}

platform_params platform_params_from_config(const Config& cfg) {
  platform_params p;
  p.ddr4 = ddr4_params_from_config(cfg);
  p.hp_port = hp_port_params_from_config(cfg);
  p.hp_port_checker = hp_port_checker_params_from_config(cfg);
  p.hp_port_ps_checker = hp_port_ps_checker_params(p.hp_port);
  p.axi_interconnect = axi_interconnect_params_from_config(cfg);
  p.hpm0_checker = hpm0_checker_params_from_config(cfg);
  p.axi_timer = axi_timer_params_from_config(cfg);
  p.gic = gic_params_from_config(cfg);
  p.axi_bram_controller = axi_bram_controller_params_from_config(cfg);
  p.bram = bram_params_from_config(cfg);
  p.bram_device = bram_device_params_from_config(cfg);
  p.dsp_device = dsp_device_params_from_config(cfg);
  p.fabric_device = fabric_device_params_from_config(cfg);
  p.axi_lite = axi_lite_params_from_config(cfg);
  p.address_map = address_map_params_from_config(cfg);
  p.ps_driver_memory = ps_driver_memory_params_from_config(cfg);
  p.power = power_params_from_config(cfg);
  return p;
}

}  // namespace plensim::platform
