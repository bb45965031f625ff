// configs/platform/zcu102.yaml follows the conventions of docs/configuration.md.
#include <catch2/catch.hpp>

#include <fstream>
#include <regex>
#include <string>

#include "model/config/config.h"
#include "model/hls/hls_config.h"
#include "model/platform/platform_config.h"
#include "model/plen/plen_design.h"

using namespace plensim::config;

namespace {
const std::string kPlatformFile = std::string(PLENSIM_SOURCE_DIR) + "/configs/platform/zcu102.yaml";

bool ends_with(const std::string& text, const std::string& suffix) {
    return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void collect_leaves(const Config& cfg, const std::string& section, std::vector<std::string>& out) {
    for (const auto& key : cfg.keys(section)) {
        const std::string full = section.empty() ? key : section + "." + key;
        if (cfg.keys(full).empty()) out.push_back(full);
        else collect_leaves(cfg, full, out);
    }
}
// The platform file with `assignment` applied, as `read` takes it: the error message it throws.
template <class Read>
std::string refusal(const std::string& assignment, Read read) {
    Config cfg = Config::load(kPlatformFile);
    cfg.set_assignment(assignment);
    try {
        (void)read(cfg);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "accepted";
}
}  // namespace

TEST_CASE("platform: zcu102.yaml loads with the module sections", "[config]") {
    const Config cfg = Config::load(kPlatformFile);
    for (const char* section : {"ddr4_controller", "hp_port", "axi_interconnect", "bram", "axi_timer", "gic",
                                "axi_lite", "clock", "power", "hls"})
        CHECK(!cfg.keys(section).empty());
    CHECK(cfg.get<int>("ddr4_controller.cl_cycles") == 15);
    CHECK(cfg.get_bytes("axi_lite.isr_offset_bytes") == 0x0C);
}

TEST_CASE("platform: hls section reads into the HLS tool defaults", "[config]") {
    const Config cfg = Config::load(kPlatformFile);
    const auto d = plensim::hls::hls_defaults_from_config(cfg);
    CHECK(d.maxi_latency_cycles == 64);  // UG1399
    CHECK(d.hamming.clock_mhz == 200.0);
}

TEST_CASE("platform: the Plen-Module's control registers take the s_axilite handshake of the hls section", "[config]") {
    // hls.s_axilite_access_latency_cycles: 2 (calibrated, as axi_timer.access_latency_cycles), the
    // cycles plen_control adds to every register access (test_plen_control.cpp: 2 x 5 ns). A design
    // file brings the platform and the operator library together.
    Config cfg = Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml");
    CHECK(plensim::plen::operator_latencies_from_config(cfg).s_axilite_access_latency_cycles == 2);
    cfg.set_assignment("hls.s_axilite_access_latency_cycles=5");
    CHECK(plensim::plen::operator_latencies_from_config(cfg).s_axilite_access_latency_cycles == 5);
}

TEST_CASE("platform: the float cores keep their logic delay: twice the stages at twice the PL clock, half at half", "[config]") {
    // hls_operators.yaml gives them at reference_clock_mhz 200: the divider 16, the lens grid 12,
    // the pixel classification 6 stages. At 400 MHz: ceil(16 x 2) = 32, 24, 12; at 100 MHz 8, 6, 3.
    // A compare and a quotient bit stay one cycle (their logic is far shorter than a period).
    Config cfg = Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml");
    cfg.set_assignment("clock.pl_clock_mhz=400");
    const plensim::plen::OperatorLatencies fast = plensim::plen::operator_latencies_from_config(cfg);
    CHECK(fast.float_divide_cycles == 32);
    CHECK(fast.lens_grid_iteration_cycles == 24);
    CHECK(fast.pixel_classify_iteration_cycles == 12);
    CHECK(fast.compare_cycles == 1);
    CHECK(fast.fixed_divide_cycles_per_bit == 1);
    cfg.set_assignment("clock.pl_clock_mhz=100");
    const plensim::plen::OperatorLatencies slow = plensim::plen::operator_latencies_from_config(cfg);
    CHECK(slow.float_divide_cycles == 8);
    CHECK(slow.lens_grid_iteration_cycles == 6);
    CHECK(slow.pixel_classify_iteration_cycles == 3);
}

TEST_CASE("platform: at a PL clock in between, a float core's stages round up: the divider's 16 are 20 at 250 MHz and 21 at 260", "[config]") {
    // 16 x 250 / 200 = 20 exactly would be 20; at 260 MHz 16 x 1.3 = 20.8 -> 21 stages
    Config cfg = Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml");
    cfg.set_assignment("clock.pl_clock_mhz=250");
    CHECK(plensim::plen::operator_latencies_from_config(cfg).float_divide_cycles == 20);
    cfg.set_assignment("clock.pl_clock_mhz=260");
    CHECK(plensim::plen::operator_latencies_from_config(cfg).float_divide_cycles == 21);
}

TEST_CASE("platform: the float cores' reference clock is a PL clock the device can run, 1 to 775 MHz", "[config]") {
    // A reference of 1e-7 MHz would scale the divider's 16 stages past an int's range
    Config cfg = Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml");
    cfg.set_assignment("hls_operators.reference_clock_mhz=1e-7");
    CHECK_THROWS_WITH(plensim::plen::operator_latencies_from_config(cfg),
                      "<command line>: key 'hls_operators.reference_clock_mhz': expected a number in [1, 775], got '1e-7'");
}

TEST_CASE("platform: an m_axi latency beyond 1024 cycles is an error, not cut to 32 bits", "[config]") {
    // 2^32 used to wrap to 0 in the schedule's int cycles
    Config cfg = Config::load(kPlatformFile);
    cfg.set_assignment("hls.maxi_latency_cycles=4294967296");
    CHECK_THROWS_WITH(plensim::hls::hls_defaults_from_config(cfg),
                      "<command line>: key 'hls.maxi_latency_cycles': expected an integer in [0, 1024], got '4294967296'");
}

TEST_CASE("platform: a PL clock above the global clock tree's FMAX is an error naming the limit, and at it is taken", "[config]") {
    // DS925: the -2 device's BUFG FMAX is 775 MHz (clock.pl_clock_max_mhz); a sweep over the clock
    // used to rank 1000 MHz, or 100000, fastest.
    Config cfg = Config::load(kPlatformFile);
    cfg.set_assignment("clock.pl_clock_mhz=1000");
    CHECK_THROWS_WITH(plensim::hls::hls_defaults_from_config(cfg),
                      "<command line>: key 'clock.pl_clock_mhz': expected at most 775 MHz (clock.pl_clock_max_mhz: the PL's "
                      "global clock tree cannot run faster, DS925), got '1000'");
    cfg.set_assignment("clock.pl_clock_mhz=775");
    CHECK(plensim::hls::hls_defaults_from_config(cfg).hamming.clock_mhz == 775.0);
    // a module's own PL-side clock too
    cfg.set_assignment("hp_port.clock_mhz=1000");
    CHECK_THROWS_WITH(plensim::platform::hp_port_params_from_config(cfg),
                      Catch::Matchers::StartsWith("<command line>: key 'hp_port.clock_mhz': expected at most 775 MHz"));
}

TEST_CASE("platform: a tCK that leaves no room between refreshes names the tCK that was set with the refresh error", "[config]") {
    // tCK 1000 ns: the longest command sequence no longer fits in tREFI 7.8 us; the error is the
    // refresh interval's, and says which tCK (and where it came from) makes it so.
    Config cfg = Config::load(kPlatformFile);
    cfg.set_assignment("ddr4_controller.tck_ns=1000");
    cfg.set_assignment("ddr4_controller.trc_ns=16000");   // tRAS + tRP: 1 + 15 clocks of 1000 ns
    CHECK_THROWS_WITH(plensim::platform::ddr4_params_from_config(cfg),
                      Catch::Matchers::Contains("key 'ddr4_controller.trefi_ns': expected at least") &&
                          Catch::Matchers::Contains("at tCK 1000 ns from <command line>), got '7800'"));
}

TEST_CASE("platform: a time programmed at a very long tCK is one whole clock, never zero", "[config]") {
    // tRFC 0.5 ns at tCK 1000 ns: ceil(0.0005) = 1 clock, not 0 (the refresh error then says 1000 ns).
    Config cfg = Config::load(kPlatformFile);
    cfg.set_assignment("ddr4_controller.tck_ns=1000");
    cfg.set_assignment("ddr4_controller.trc_ns=16000");
    cfg.set_assignment("ddr4_controller.trfc_ns=0.5");
    CHECK_THROWS_WITH(plensim::platform::ddr4_params_from_config(cfg), Catch::Matchers::Contains("tRFC (1000 ns in whole clocks)"));
}

TEST_CASE("platform: a time above a millisecond is refused, not left to overflow the simulated time", "[config]") {
    // 1e16 ns on HPM0 ran to a wrapped 2^64 ps and exit 0
    CHECK(refusal("axi_interconnect.hpm0_read_latency_ns=1e16", plensim::platform::axi_interconnect_params_from_config) ==
          "<command line>: key 'axi_interconnect.hpm0_read_latency_ns': expected a number in [0, 1e+06], got '1e16'");
}

TEST_CASE("platform: a time key with its own lower bound still has the millisecond limit", "[config]") {
    CHECK(refusal("ddr4_controller.tck_ns=2e6", plensim::platform::ddr4_params_from_config) ==
          "<command line>: key 'ddr4_controller.tck_ns': expected a number in [0.01, 1e+06], got '2e6'");
}

TEST_CASE("platform: a DDR clock period below 0.01 ns (above 100 GHz, the bound of every _mhz key) is refused", "[config]") {
    CHECK(refusal("ddr4_controller.tck_ns=1e-300", plensim::platform::ddr4_params_from_config) ==
          "<command line>: key 'ddr4_controller.tck_ns': expected a number in [0.01, 1e+06], got '1e-300'");
}

TEST_CASE("platform: a module clock below 1 MHz is refused", "[config]") {
    // 1e-12 MHz ran on for minutes: the simulated frame, and every DDR refresh in it, grew with the period
    CHECK(refusal("axi_interconnect.xpi_clock_mhz=0.5", plensim::platform::axi_interconnect_params_from_config) ==
          "<command line>: key 'axi_interconnect.xpi_clock_mhz': expected a number in [1, 100000], got '0.5'");
}

TEST_CASE("platform: a module latency in cycles above 1024 is refused", "[config]") {
    CHECK(refusal("axi_timer.access_latency_cycles=1025", plensim::platform::axi_timer_params_from_config) ==
          "<command line>: key 'axi_timer.access_latency_cycles': expected a non-negative integer in [0, 1024], got '1025'");
}

TEST_CASE("platform: every value has a unit suffix or is a flag, enum or list", "[config]") {
    // Units in key names (docs/configuration.md "Units"). Booleans, enums and lists of ids are
    // the only values without a unit suffix.
    const Config cfg = Config::load(kPlatformFile);
    const std::vector<std::string> units = {"_ns", "_cycles", "_mhz", "_bytes", "_bits", "_beats", "_count",
                                            "_entries", "_txns", "_ids", "_fraction", "_w", "_pj",
                                            "_pj_per_bit", "_ports"};
    std::vector<std::string> leaves;
    collect_leaves(cfg, "", leaves);
    REQUIRE(leaves.size() > 50);
    for (const auto& key : leaves) {
        bool has_unit = false;
        for (const auto& unit : units) has_unit = has_unit || ends_with(key, unit);
        if (has_unit) continue;
        // Not a number with a unit: must be a flag, a name, or a list.
        INFO(key);
        const bool is_flag_or_name = cfg.get_or<std::string>(key, "").find_first_of("0123456789") != 0;
        CHECK((is_flag_or_name || cfg.get<std::vector<long>>(key).size() > 0));
    }
}

TEST_CASE("platform: every parameter line carries a source comment", "[config]") {
    std::ifstream in(kPlatformFile);
    REQUIRE(in);
    const std::regex value_line(R"(^\s+[a-z0-9_]+:\s*[^\s#].*$)");
    const std::regex sourced(R"(#\s*(H\b|M\b|M/L\b|calibrated:|paper\b))");
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        if (!std::regex_match(line, value_line)) continue;
        INFO(kPlatformFile << ":" << number << ": " << line);
        CHECK(std::regex_search(line, sourced));
    }
}

TEST_CASE("platform: an invalid hls override names the overriding file", "[config]") {
    Config cfg = Config::load(kPlatformFile);
    cfg.set("hls.clock_uncertainty_fraction", "1.5");
    CHECK_THROWS_WITH(plensim::hls::hls_defaults_from_config(cfg),
                      Catch::StartsWith("<command line>: key 'hls.clock_uncertainty_fraction': expected a number in [0, 0.99]"));
}

TEST_CASE("platform: a same-bank-group DDR4 spacing below the other groups' is refused", "[config]") {
    CHECK(refusal("ddr4_controller.tccd_l_cycles=3", plensim::platform::ddr4_params_from_config) ==   // tCCD_S is 4
          "<command line>: key 'ddr4_controller.tccd_l_cycles': expected at least tccd_s_cycles = 4 (JESD79-4: the same "
          "bank group is spaced at least as far as another), got '3'");
}

TEST_CASE("platform: a DDR4 tRC shorter than tRAS + tRP is refused", "[config]") {
    // tCK 0.9375 ns: tRAS 33 ns = 36 clocks, tRP 15: 51 clocks; tRC 40 ns = 43 clocks
    CHECK(refusal("ddr4_controller.trc_ns=40", plensim::platform::ddr4_params_from_config) ==
          "<command line>: key 'ddr4_controller.trc_ns': expected tRC >= tRAS + tRP (JESD79-4): tRC 40 ns = 43 clocks "
          "(ddr4_controller.trc_ns at <command line>), tRAS 33 ns + tRP 15 = 51 clocks (ddr4_controller.tras_ns at " +
              kPlatformFile + ":35, ddr4_controller.trp_cycles at " + kPlatformFile + ":34) at tCK 0.9375 ns (ddr4_controller.tck_ns at " +
              kPlatformFile + ":28)");
}

TEST_CASE("platform: a tRC too short is blamed when it is set, though tCK is set beside it", "[config]") {
    // a sweep whose `set:` restates tCK and whose axis shortens tRC: the axis is the cause
    Config cfg = Config::load(kPlatformFile);
    cfg.set_assignment("ddr4_controller.tck_ns=0.9375");
    cfg.set_assignment("ddr4_controller.trc_ns=40");
    std::string error;
    try {
        (void)plensim::platform::ddr4_params_from_config(cfg);
    } catch (const std::exception& e) {
        error = e.what();
    }
    CHECK(error.rfind("<command line>: key 'ddr4_controller.trc_ns': expected tRC >= tRAS + tRP (JESD79-4)", 0) == 0);
}

TEST_CASE("platform: a tRP that makes tRC too short is the key the refusal names", "[config]") {
    // The platform's tRC 47.06 ns = 51 clocks at tCK 0.9375 ns holds tRAS 36 + tRP 15 exactly;
    // tRP 16 (set on the command line, as a sweep's point sets it) breaks the rule, not tRC.
    const std::string error = refusal("ddr4_controller.trp_cycles=16", plensim::platform::ddr4_params_from_config);
    CHECK(error.rfind("<command line>: key 'ddr4_controller.trp_cycles': expected tRC >= tRAS + tRP (JESD79-4): tRC 47.06 ns = 51 clocks", 0) == 0);
}
