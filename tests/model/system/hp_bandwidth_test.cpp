// Streaming bandwidth through the HP ports (model/system/hp_bandwidth.h), against what the facts
// measured on the board (facts §3: ~75 % of the DDR peak in aggregate, HP1 + HP2 slower as they
// share one XPI) and what follows from the port and XPI widths. One simulation per test case.
#include <catch2/catch.hpp>

#include <string>

#include "model/config/config.h"
#include "model/platform/platform_config.h"
#include "model/platform/traffic_generator.h"
#include "model/system/hp_bandwidth.h"
#include "platform_expectations.h"

using namespace plensim;

namespace {
const std::string kPlatformFile = std::string(PLENSIM_SOURCE_DIR) + "/configs/platform/zcu102.yaml";
// HP0 + HP3 streaming 256 B reads at a 300 MHz PL clock, 16 in flight (bench_hp_bandwidth), pinned.
constexpr double kHp0Hp3GbPerS = 9.44;
// All four ports streaming 128 B reads at 300 MHz, 16 in flight, as a fraction of the DDR4 peak; pinned.
constexpr double kFourPorts128BOfPeak = 0.704;

// The platform file with its PL clock (and so the HP ports') at `pl_clock_mhz`.
config::Config platform_at(double pl_clock_mhz) {
  config::Config cfg = config::Config::load(kPlatformFile);
  cfg.set("clock.pl_clock_mhz", std::to_string(pl_clock_mhz));
  return cfg;
}
platform::platform_params params_at(double pl_clock_mhz) { return platform::platform_params_from_config(platform_at(pl_clock_mhz)); }

// Buffers at the default spacing: rows of their own, pages one bank group apart.
system::hp_stream_result stream_on(const config::Config& platform, std::vector<int> ports, unsigned burst_bytes,
                                    unsigned outstanding_bursts) {
  system::hp_stream_experiment e;
  e.ports = std::move(ports);
  e.burst_bytes = burst_bytes;
  e.outstanding_bursts = outstanding_bursts;
  return system::run_hp_stream(platform, e);
}
system::hp_stream_result stream(std::vector<int> ports, unsigned burst_bytes, double pl_clock_mhz,
                                 unsigned outstanding_bursts = system::hp_stream_experiment{}.outstanding_bursts) {
  return stream_on(platform_at(pl_clock_mhz), std::move(ports), burst_bytes, outstanding_bursts);
}
}  // namespace

TEST_CASE("system: one HP port streaming 256 B reads moves 16 B per PL cycle after the first read", "[system][bandwidth]") {
  const system::hp_stream_result r = stream({0}, 256, 200);
  const platform::platform_params p = params_at(200);
  // 1 MiB in 4096 bursts of 16 beats. The first costs the idle read of one slice (165 ns with
  // the platform file's values: docs/timing-model.md §3); with 16 in flight the DDR (4 BL8 per 22.5 ns) stays ahead of the
  // R channel, so every later burst takes its 16 beats at 5 ns.
  const double first_ns = test::idle_slice_read_ns(p), beat_ns = 1000.0 / p.hp_port.clock_mhz;
  REQUIRE(first_ns == Approx(165.0));
  const double expect_gb_per_s = (1u << 20) / (first_ns + 4095 * 16 * beat_ns);   // bytes per ns = GB/s
  CHECK(r.failed_bursts == 0);
  CHECK(r.aggregate_gb_per_s == Approx(expect_gb_per_s).epsilon(1e-6));
  CHECK(r.aggregate_gb_per_s < 3.2);   // 16 B x 200 MHz
}

TEST_CASE("system: HP1 and HP2 streaming together are held to their shared XPI's bandwidth", "[system][bandwidth]") {
  // At a 300 MHz PL clock two ports ask for 2 x 16 B x 300 MHz = 9.6 GB/s; XPI4 carries 16 B per
  // 533.33 MHz cycle less one arbitration cycle per 16-beat burst: 8.53 x 16/17 = 8.03 GB/s.
  const system::hp_stream_result r = stream({1, 2}, 256, 300);
  const double xpi_gb_per_s = test::xpi_slice_gb_per_s(params_at(300));
  REQUIRE(xpi_gb_per_s == Approx(8.03).epsilon(0.001));
  CHECK(r.aggregate_gb_per_s <= xpi_gb_per_s);
  CHECK(r.aggregate_gb_per_s >= 0.95 * xpi_gb_per_s);
  CHECK(r.aggregate_gb_per_s == Approx(7.92).epsilon(0.005));   // pinned (bench_hp_bandwidth)
}

TEST_CASE("system: HP0 and HP3 streaming together are not held by one XPI", "[system][bandwidth]") {
  // Same demand as HP1 + HP2 above, each port on its own XPI: more than one XPI's 8.03 GB/s gets
  // through; the DDR4's bank conflicts between the two streams are what is left of the 9.6 GB/s.
  const system::hp_stream_result r = stream({0, 3}, 256, 300);
  CHECK(r.aggregate_gb_per_s > test::xpi_slice_gb_per_s(params_at(300)));
  CHECK(r.aggregate_gb_per_s == Approx(kHp0Hp3GbPerS).epsilon(0.005));
}

TEST_CASE("system: with no command waiting for the port's queue, 1024 B bursts on HP0 and HP3 move what 256 B bursts do", "[system][bandwidth]") {
  // 8 in flight = the read command queue's depth (facts §4), so no command is booked ahead of the
  // other port's earlier requests (docs/timing-model.md §8). 256 B bursts with 16 in flight move
  // kHp0Hp3GbPerS (the HP0 + HP3 test above); 1024 B bursts with 16 in flight 8.09, with 8 in flight 9.41:
  const system::hp_stream_result r = stream({0, 3}, 1024, 300, 8);
  CHECK(r.aggregate_gb_per_s == Approx(kHp0Hp3GbPerS).epsilon(0.01));
  CHECK(r.ddr_row_hit_rate > 0.9);
}

TEST_CASE("system: four HP ports streaming 128 B reads reach 70 % of the DDR4 peak (board: about 75 %)", "[system][bandwidth]") {
  // 4 x 16 B x 300 MHz = 19.2 GB/s asked of a 17.07 GB/s DDR4-2133 bus; what the banks, tCCD_L,
  // refresh and the shared XPI4 let through is pinned. Facts §3 (Manev et al.): about 75 %, best
  // with 128-192 B bursts.
  const system::hp_stream_result r = stream({0, 1, 2, 3}, 128, 300);
  CHECK(r.ddr_peak_gb_per_s == Approx(17.0667).epsilon(1e-4));
  CHECK(r.aggregate_gb_per_s < r.ddr_peak_gb_per_s);
  CHECK(r.aggregate_gb_per_s / r.ddr_peak_gb_per_s == Approx(kFourPorts128BOfPeak).epsilon(0.005));
}

TEST_CASE("system: what holds four ports' 1024 B bursts below 128 B ones is tCCD_L, a stream staying in one bank group", "[system][bandwidth]") {
  // The address map puts the bank group above the column bits, so a 1024 B burst's 16 BL8 are in one
  // bank group, spaced tCCD_L (6 tCK) instead of tCCD_S (4 tCK). With the two equal, four ports with
  // 1024 B bursts (8 in flight: none booked ahead of its acceptance) pass the 128 B figure above
  // (default timings: 10.98 GB/s against 12.02 for 128 B bursts, docs/timing-model.md §8).
  config::Config platform = platform_at(300);
  platform.set("ddr4_controller.tccd_l_cycles", std::to_string(platform.get<int>("ddr4_controller.tccd_s_cycles")));
  const system::hp_stream_result r = stream_on(platform, {0, 1, 2, 3}, 1024, 8);
  CHECK(r.aggregate_gb_per_s / r.ddr_peak_gb_per_s > kFourPorts128BOfPeak + 0.1);
  CHECK(r.aggregate_gb_per_s == Approx(15.36).epsilon(0.005));   // pinned (bench_hp_bandwidth --set ddr4_controller.tccd_l_cycles=4)
}

TEST_CASE("system: a traffic generator refuses bursts that could cross 4 KB and a misaligned buffer", "[system][bandwidth]") {
  using Catch::Matchers::Contains;
  platform::traffic_params t;
  t.burst_bytes = 256;
  CHECK_NOTHROW(platform::traffic_generator("tg_256", t));   // a power of two, aligned: allowed
  t.burst_bytes = 192;   // 4096 is no multiple of it: the 22nd burst would cross a 4 KB boundary
  CHECK_THROWS_WITH(platform::traffic_generator("tg_192", t), Contains("burst_bytes must be a power of two") && Contains("got 192"));
  t.burst_bytes = 8192;  // over the AXI 4 KB limit
  CHECK_THROWS_WITH(platform::traffic_generator("tg_8192", t), Contains("to 4096, got 8192"));
  t.burst_bytes = 256;
  t.base_address_bytes = 128;
  CHECK_THROWS_WITH(platform::traffic_generator("tg_misaligned", t), Contains("base_address_bytes must be aligned to burst_bytes"));
}

TEST_CASE("system: a traffic generator refuses a burst of more than 256 beats on a narrow port", "[system][bandwidth]") {
  using Catch::Matchers::Contains;
  platform::traffic_params t;
  t.beat_bytes = 4;       // a 32-bit HP port
  t.burst_bytes = 1024;   // 256 beats: AXI4's longest INCR burst
  CHECK_NOTHROW(platform::traffic_generator("tg_256_beats", t));
  t.burst_bytes = 4096;   // 1024 beats
  CHECK_THROWS_WITH(platform::traffic_generator("tg_1024_beats", t), Contains("1024 beats, more than AXI4's 256"));
}

TEST_CASE("system: a burst's mean time from issue to completion follows Little's law on a saturated HP port", "[system][bandwidth]") {
  // 16 bursts of 256 B always in flight at 3.2 GB/s: each waits 16 x 256 B / 3.2 GB/s = 1280 ns
  // from its issue to its completion (in the port's queue, then on the R channel), except the first.
  const system::hp_stream_result r = stream({0}, 256, 200);
  const double little_ns = 16 * 256 / r.aggregate_gb_per_s;   // bytes / (bytes per ns)
  CHECK(r.mean_latency_ns == Approx(little_ns).epsilon(0.01));
  CHECK(r.mean_latency_ns == Approx(1280.0).epsilon(0.01));
  CHECK(r.max_latency_ns >= r.mean_latency_ns);
}
