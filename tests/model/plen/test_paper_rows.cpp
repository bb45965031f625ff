// The Table 3 designs of configs/paper/ on the embedded 512x512 scene (issue 4). Each test case is
// its own process. Where the model does not reach the paper's figure the honest value is pinned
// (docs/paper.md says why); the paper's value stands beside it in a comment.
#include <catch2/catch.hpp>

#include "kernels/scenes.h"
#include "kernels/synth_camera.h"
#include "model/config/config.h"
#include "model/system/plen_system.h"

using namespace plensim;

namespace {

system::frame_outputs run_row(const std::string& file, const std::vector<std::string>& overrides = {}) {
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/" + file);
    for (const std::string& o : overrides) cfg.set_assignment(o);
    const RenderedScene r = render_scene(builtin_scene(kDefaultSceneName));
    return system::run_frame(cfg, {r.raw, r.calibration, r.truth, {{"scene", kDefaultSceneName}}});
}

double ms(const system::frame_outputs& o) { return o.report["execution_time_ms"].get<double>(); }

// The model's pinned figures per row (its own outputs, `plensim paper`), named once: each row's test
// pins its own figure and checks the order of speed against its neighbours' (docs/paper.md).
constexpr double kRow1Ms = 4771.69, kRow2Ms = 741.53, kRow3Ms = 637.26, kRow4Ms = 640.74, kRow5Ms = 520.65,
                 kRow6Ms = 336.76, kRow8Ms = 27.032;
// The same runs' AXI Timer cycles (200 MHz), and those of each row with worst-case trip counts (every
// pixel searches every target), the bound that `plensim paper` prints beside the row: each pinned
// once here, checked by the row's own test (measured) and by its worst-case test (bound).
// Row 5's worst case took 289750526 until the posting masters waited for their outstanding slots
// (2026-12-25).
constexpr std::uint64_t kRow1Cycles = 954338073, kRow2Cycles = 148305310, kRow3Cycles = 127452474,
                        kRow4Cycles = 128148643, kRow5Cycles = 104129166, kRow6Cycles = 67352667,
                        kRow7Cycles = 66891451, kRow8Cycles = 5406478;   // 5405454 until the pixel loop's entry and exit (2026-12-25)
constexpr std::uint64_t kRow1WorstCycles = 7104859575, kRow2WorstCycles = 440535023, kRow3WorstCycles = 457453575,
                        kRow4WorstCycles = 457453575, kRow5WorstCycles = 289748966, kRow6WorstCycles = 149045385,
                        kRow7WorstCycles = 148490439, kRow8WorstCycles = 6861343;

// The HLS-style estimate of a row whose best-match stage is the slowest is its cycles per pixel
// times the 512 x 512 pixels, plus the other stages' fill: the lens grid of the embedded scene's
// 620 lenses before the first pixel (depth 12 + 619 at II 1), the pixel loop's depth 6, the census
// loop's 4 and the depth loop's 19. The best-match pixel loop holds the target loop, so it is not
// flattened into the slice loop: +1 entry and +1 exit on each of the 512 slices (rows in rows 1-7, columns in row 8; facts §8).
constexpr std::int64_t kPixels = 512 * 512, kOtherStagesFillCycles = 12 + 619 + 6 + 4 + 19,
                       kPixelLoopEntryExitCycles = 512 * 2;

// The row with worst-case trip counts (every pixel searches every target) takes the pinned bound,
// which lies above the row's measured cycles (pinned by the row's own test) and not below the
// HLS-style estimate of the same trip counts: the stages never get a read's data before the cycle
// HLS scheduled it for.
void check_worst_case_bound(const std::string& file, std::uint64_t pinned_worst_cycles, std::uint64_t measured_cycles) {
    const system::frame_outputs worst = run_row(file, {"plen_module.worst_case_trip_counts=true"});
    const auto cycles = worst.report["execution_cycles"].get<std::uint64_t>();
    CHECK(cycles == pinned_worst_cycles);
    CHECK(cycles > measured_cycles);
    CHECK(cycles >= worst.report["hls_estimate_cycles"].get<std::uint64_t>());
}

}  // namespace

TEST_CASE("Memory_Opt. (final design) runs a frame in at most 30 ms, at least 33 fps", "[paper]") {
    const system::frame_outputs out = run_row("08_memory_opt.yaml");
    // paper: 27.18 ms (Table 3), 27 ms / 37 fps (Table 5); model 27.03 ms (-0.54 %), 37.0 fps
    CHECK(ms(out) <= 30.0);
    CHECK(out.report["fps"].get<double>() >= 33.0);
    CHECK(ms(out) == Approx(kRow8Ms).epsilon(0.001));
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == kRow8Cycles);
    CHECK(out.report["fps"].get<double>() == Approx(37.0).epsilon(0.01));   // Table 5: 37 fps
}

TEST_CASE("Memory_Opt. is predicted within 1 % of the paper's 27.18 ms", "[paper]") {
    const system::frame_outputs out = run_row("08_memory_opt.yaml");
    // A prediction (only the power constant was fitted on this row): with the target loop's fixed
    // trip count every valid pixel takes 18 target iterations at II 1 whatever the scene, so the
    // time follows from the geometry and the schedule (docs/paper.md, row 8).
    CHECK(ms(out) == Approx(27.18).epsilon(0.01));
}

TEST_CASE("Memory_Opt. with an early-terminating target loop takes 16.42 ms, 40 % below the paper", "[paper]") {
    const system::frame_outputs out = run_row("08_memory_opt.yaml", {"plen_module.best_match.early_termination=exit"});
    // The loop leaves at the stop: 7.33 targets per searched pixel on the embedded scene instead of 18
    CHECK(ms(out) == Approx(16.417).epsilon(0.001));
    CHECK(out.report["hls_estimate_cycles"].get<std::int64_t>() == 26 * kPixels + kPixelLoopEntryExitCycles + kOtherStagesFillCycles);   // the same worst case
}

TEST_CASE("Memory_Opt.: the HLS-style estimate lies within 25 % of the paper's 6.72e6 clocks", "[paper]") {
    const system::frame_outputs out = run_row("08_memory_opt.yaml");
    const double hls = out.report["hls_estimate_cycles"].get<double>();
    CHECK(hls == Approx(6.72e6).epsilon(0.25));
    // 6817428 clocks, +1.4 %: the target loop at II 1 with the Hamming tree and compares chained,
    // 26 cycles a pixel (the reference fetch, the loop's entry and exit, 18 targets at II 1 of depth 4)
    CHECK(out.report["hls_estimate_cycles"].get<std::int64_t>() == 26 * kPixels + kPixelLoopEntryExitCycles + kOtherStagesFillCycles);
}

TEST_CASE("Memory_Opt.: the worst-case bound is not below the simulated time", "[paper]") {
    const system::frame_outputs measured = run_row("08_memory_opt.yaml");
    // the worst case of the same design, in its own process, takes kRow8WorstCycles (next test)
    CHECK(measured.report["execution_cycles"].get<std::uint64_t>() <= kRow8WorstCycles);
}

TEST_CASE("Memory_Opt. with worst-case trip counts takes the pinned bound", "[paper]") {
    check_worst_case_bound("08_memory_opt.yaml", kRow8WorstCycles, kRow8Cycles);   // 27.03 ms measured
}

TEST_CASE("Memory_Opt.: BRAM_18K of the buffers, 1647, within 10 % of the paper's 1797", "[paper]") {
    const system::frame_outputs out = run_row("08_memory_opt.yaml");
    // 92 x 512 census buffer in 23 x 32 banks = 736 banks x 2 RAMB18 (24-bit words in true dual
    // port) = 1472; the validity LUT, 512 x 512 entries of 10 bits (lens + 1 of up to 1023
    // lenses, 0 = invalid) as 16 x 10 RAMB18 of 16K x 1 = 160; the image stripe, 32 columns x 512
    // rows of 8 bits (Fig. 15b) as 8 RAMB18 of 2K x 9; the line buffer 6 x 1; the match channel 1.
    // The paper does not say how its buffers were partitioned; docs/paper.md.
    CHECK(out.report["bram18k"].get<int>() == 1647);
    CHECK(out.report["bram18k"].get<double>() == Approx(1797.0).epsilon(0.10));
}

TEST_CASE("Memory_Opt.: DSP48E2 of the data path, 32, all in float32 pre-processing (paper 272)", "[paper]") {
    const system::frame_outputs out = run_row("08_memory_opt.yaml");
    // lens grid 4 fmul x 3 + 4 fadd x 2 = 20, pixel classification 2 fmul x 3 + 3 fadd x 2 = 12 (II 1);
    // the Q8.8 depth divider is fabric. The paper's 272 comes with its wider fixed-point data path,
    // which Section 5.4 does not specify (docs/paper.md).
    CHECK(out.report["dsp48e2"].get<int>() == 32);
    CHECK(out.report["dsp48e2_stages"]["pixel_classify"].get<int>() == 12);
}

TEST_CASE("Memory_Opt.: the first-order power model gives Table 5's 7.1 W (fitted row)", "[paper]") {
    const system::frame_outputs out = run_row("08_memory_opt.yaml");
    // pl_active_cycle_energy_pj was fitted on this row (configs/platform/zcu102.yaml)
    CHECK(out.report["power"]["total_w"].get<double>() == Approx(7.1).epsilon(0.02));
}

TEST_CASE("Memory_Opt.: the power is PS and static power plus the frame's DDR, BRAM and PL energy over its time", "[paper]") {
    const system::frame_outputs out = run_row("08_memory_opt.yaml");
    const nlohmann::json& p = out.report["power"];
    // configs/platform/zcu102.yaml power: PS 3.0 W and device static 0.75 W; DDR 15 pJ a bit the
    // DRAM moved (whole bursts)
    const double frame_s = ms(out) / 1e3;
    const double ddr_bits =
        8.0 * (out.report["ddr"]["burst_bytes_read"].get<double>() + out.report["ddr"]["burst_bytes_written"].get<double>());
    CHECK(p["ddr_dynamic_w"].get<double>() == Approx(ddr_bits * 15e-12 / frame_s));
    CHECK(p["total_w"].get<double>() == Approx(3.0 + 0.75 + p["ddr_dynamic_w"].get<double>() + p["bram_dynamic_w"].get<double>() +
                                               p["pl_dynamic_w"].get<double>()));
}

TEST_CASE("Memory_Opt.: Table 5's 5.21 fps/W is the modelled frame rate over the modelled power", "[paper]") {
    const system::frame_outputs out = run_row("08_memory_opt.yaml");
    // 1000 / 27.03 ms = 37.0 fps at 7.10 W: 5.21 fps/W (Table 5: 37 fps, 7.1 W, 5.21 fps/W)
    const double fps_per_w = out.report["power"]["fps_per_w"].get<double>();
    CHECK(fps_per_w == Approx(out.report["fps"].get<double>() / out.report["power"]["total_w"].get<double>()));
    CHECK(fps_per_w == Approx(5.21).epsilon(0.01));
}

TEST_CASE("Combination (the row the AFI latency was fitted on) lies within 1 % of the paper's 334.41 ms", "[paper][slow]") {
    const system::frame_outputs out = run_row("06_combination.yaml");
    // model 336.76 ms (+0.70 %), fitted: hp_port.afi_request / response_latency_cycles = 2 + 3 (3 + 3
    // gives 342.76 ms, +2.5 %; 2 + 2 331.39 ms, -0.90 %)
    CHECK(ms(out) == Approx(334.41).epsilon(0.01));
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == kRow6Cycles);
    CHECK(ms(out) > 10 * kRow8Ms);   // census codes in DDR: an order of magnitude slower than Memory_Opt.
    CHECK(ms(out) < kRow5Ms);        // faster than BS2bc Spatial
}

TEST_CASE("Hamm_Distance is predicted within 10 % of the paper's 311.11 ms and faster than Combination", "[paper][slow]") {
    const system::frame_outputs out = run_row("07_hamm_distance.yaml");
    // model 334.46 ms (+7.5 %): a prediction, nothing was fitted on this row
    CHECK(ms(out) == Approx(311.11).epsilon(0.10));
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == kRow7Cycles);
    CHECK(ms(out) < kRow6Ms);   // Combination
}

// Rows 1-5 and the worst-case bounds of the DDR rows. Rows 2-5 are predicted within 10 % of the
// paper; row 1 misses it by far, so its honest figure is pinned and docs/paper.md says why. Every
// row's cycles are pinned. The rows' order of speed is checked against the neighbouring rows'
// pinned figures, each of which its own test re-simulates.

TEST_CASE("BS1pp,BS2pp,BS1ct: pinned at 4771 ms, four times the paper's 1121 ms, the slowest row", "[paper][slow]") {
    const system::frame_outputs out = run_row("01_bs1pp_bs2pp_bs1ct.yaml");
    // paper 1121.25 ms; model +325 %: every candidate inside its target is a blocking m_axi read,
    // scheduled at HLS's 64 cycles (the modelled idle DDR answers in 18, 90 ns); the rolled loop
    // runs over those candidates only. The paper's first design needed ~7 cycles per candidate slot.
    CHECK(ms(out) == Approx(kRow1Ms).epsilon(0.005));
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == kRow1Cycles);
    CHECK(ms(out) > kRow2Ms);   // slower than every later row (BS2bc Temporal, the next slowest)
    // paper HLS 3.64e9: the estimate charges the 64 scheduled m_axi cycles of each rolled read, all M.
    // A pixel: the 65-cycle reference fetch, the target loop's entry and exit 2, and 18 targets of
    // 1500 cycles (the span's bounds 1, 22 rolled candidates of 64 + 4, the candidate loop's entry and
    // exit 2, the flag 1) = 65 + 2 + 18 x 1500 = 27067 (docs/paper.md: 397 L + 1659 at L = 64)
    CHECK(out.report["hls_estimate_cycles"].get<std::int64_t>() == 27067 * kPixels + kPixelLoopEntryExitCycles + kOtherStagesFillCycles);   // 7095453332
}

TEST_CASE("BS1pp,BS2pp,BS1ct with worst-case trip counts takes the pinned bound, above the simulated time", "[paper][slow]") {
    // 35.5 s: beyond the 2^32 cycles (21.5 s) of one 32-bit timer, so the driver counts in the
    // cascaded 64-bit mode; the bound lies above the HLS-style estimate (7095453332), as the DDR
    // stalls beyond the 64 scheduled cycles add to it
    check_worst_case_bound("01_bs1pp_bs2pp_bs1ct.yaml", kRow1WorstCycles, kRow1Cycles);
}

TEST_CASE("BS2bc Temporal is predicted within 10 % of the paper's 726.96 ms, its ii held by the early-termination flag", "[paper][slow]") {
    const system::frame_outputs out = run_row("02_bs2bc_temporal.yaml");
    // model 741.53 ms (+2.0 %), a prediction. Pipelining the target loop makes HLS unroll the
    // candidate loop inside it; the exit test of the next target waits for this target's flag
    // (Section 5.2: the dependency "increases ii"; early_termination_flag: strict), so II = the
    // iteration's 89 cycles (21 port slots + 64 + 4) instead of the port's 22 (docs/paper.md, row 2).
    CHECK(ms(out) == Approx(kRow2Ms).epsilon(0.005));
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == kRow2Cycles);
    CHECK(ms(out) == Approx(726.96).epsilon(0.10));
    CHECK(out.report["schedule"]["target_loop"]["ii"].get<int>() == 89);
    CHECK(ms(out) < kRow1Ms);
    // slower than BS3bc Temporal, as in the paper (16 % against the paper's 20 %)
    CHECK(ms(out) > kRow3Ms);
    // a pixel: the 65-cycle reference fetch, the loop's entry and exit, 18 targets at II 89:
    // 1669 cycles x 262144 pixels (paper 1.34e9)
    CHECK(out.report["hls_estimate_cycles"].get<std::int64_t>() == 1669 * kPixels + kPixelLoopEntryExitCycles + kOtherStagesFillCycles);
}

TEST_CASE("BS2bc Temporal with worst-case trip counts takes the pinned bound, above the simulated time", "[paper][slow]") {
    check_worst_case_bound("02_bs2bc_temporal.yaml", kRow2WorstCycles, kRow2Cycles);
}

TEST_CASE("BS3bc Temporal is predicted within 10 % of the paper's 604.06 ms and faster than BS2bc Temporal", "[paper][slow]") {
    const system::frame_outputs out = run_row("03_bs3bc_temporal.yaml");
    // model 637.26 ms (+5.5 %), a prediction: the candidate loop pipelined at II 1 on the one m_axi
    // port, run over the target's span (Section 5.3: "within its physical boundaries"); a target
    // with n candidates inside takes 1 + 68 + (n - 1) + 3 cycles, one with none 4
    CHECK(ms(out) == Approx(kRow3Ms).epsilon(0.005));
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == kRow3Cycles);
    CHECK(ms(out) == Approx(604.06).epsilon(0.10));
    CHECK(ms(out) < kRow2Ms);
    // paper 1.85e9; all M candidates: 18 targets of 1 + 68 + 21 + 3 after the reference fetch
    CHECK(out.report["hls_estimate_cycles"].get<std::int64_t>() == 1741 * kPixels + kPixelLoopEntryExitCycles + kOtherStagesFillCycles);
}

TEST_CASE("BS3bc Temporal with worst-case trip counts takes the pinned bound, above the simulated time", "[paper][slow]") {
    check_worst_case_bound("03_bs3bc_temporal.yaml", kRow3WorstCycles, kRow3Cycles);
}

TEST_CASE("BS3bc Spatial is predicted within 10 % of the paper's 600.33 ms, 0.55 % slower than BS3bc Temporal", "[paper][slow]") {
    const system::frame_outputs out = run_row("04_bs3bc_spatial.yaml");
    // paper 600.33 ms, 0.6 % faster than BS3bc Temporal; model 640.74 ms (+6.7 %), 0.55 % slower:
    // the two reads of an unrolled iteration share the one m_axi port (II 2 per two candidates, as
    // II 1 per one), and the span is run in iterations of two from its first candidate at a depth
    // of 64 + 1 + 4 (the second read's port slot): 1 + 69 + 2 (ceil(n / 2) - 1) + 3 cycles for n
    // candidates inside, row 3's 1 + 68 + (n - 1) + 3 for an even n and one more for an odd n. The
    // order of speed of rows 3 and 4 is not reproduced (docs/paper.md).
    CHECK(ms(out) == Approx(kRow4Ms).epsilon(0.005));
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == kRow4Cycles);
    CHECK(ms(out) == Approx(600.33).epsilon(0.10));
    CHECK(ms(out) > kRow3Ms);
    CHECK(out.report["hls_estimate_cycles"].get<std::int64_t>() == 1741 * kPixels + kPixelLoopEntryExitCycles + kOtherStagesFillCycles);   // paper 1.85e9; = row 3's
}

TEST_CASE("BS3bc Spatial with worst-case trip counts takes the pinned bound, above the simulated time", "[paper][slow]") {
    check_worst_case_bound("04_bs3bc_spatial.yaml", kRow4WorstCycles, kRow4Cycles);
}

TEST_CASE("BS2bc Spatial is predicted within 10 % of the paper's 562.62 ms and faster than BS3bc Spatial", "[paper][slow]") {
    const system::frame_outputs out = run_row("05_bs2bc_spatial.yaml");
    // model 520.65 ms (-7.5 %), a prediction: two targets side by side, their candidate loops
    // merged into one loop of the constant bound M (HLS merges variable-bound loops only at equal
    // trip counts, UG1399 loop_merge), whose 2 x 2 reads per iteration share the one m_axi port
    // (II 4). The paper's step from BS3bc Spatial is -6.3 %, the model's -19 % (docs/paper.md, row 5).
    CHECK(ms(out) == Approx(kRow5Ms).epsilon(0.005));
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == kRow5Cycles);
    // Census reads: every pixel's own code (512 x 512), the 13630686 candidates inside the targets
    // the searches visit (rows 1, 3 and 4 read the same), and 387113 more of the second target of
    // each iteration a search stops in after an odd number of targets (after 9, 11 or 13: the
    // iteration runs both targets)
    CHECK(out.report["stages"]["best_match"]["transactions"].get<std::uint64_t>() == kPixels + 13630686u + 387113u);
    CHECK(ms(out) == Approx(562.62).epsilon(0.10));
    CHECK(out.report["schedule"]["candidate_loop"]["trip_count"].get<std::string>() == "fixed");   // all M
    CHECK(ms(out) < kRow4Ms);   // BS3bc Spatial
}

TEST_CASE("BS2bc Spatial over the longer target's span: pinned at 442.8 ms, 21 % below the paper", "[paper][slow]") {
    // the hand-written alternative to the merged loop: one loop as long as the longer of the two
    // targets' spans, each copy from its own target's first candidate (candidate_trip_count:
    // target_span); 442.80 ms (-21.3 %), a step of -31 % from BS3bc Spatial (docs/paper.md, row 5)
    const system::frame_outputs out = run_row("05_bs2bc_spatial.yaml", {"plen_module.best_match.candidate_trip_count=target_span"});
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == 88557935u);   // 88559494 until the loops' entry cycles, 88557934 until the pixel loop's entry and exit (2026-12-25)
    // a pixel: 9 target pairs of 115 cycles (1 + 68 + 3 + 4 x 10 + 3: the bounds, then the
    // iteration's four reads in the port's cycles 0-3) after the 65-cycle reference fetch and the
    // loop's entry and exit, 1102 cycles x 262144 pixels
    CHECK(out.report["hls_estimate_cycles"].get<std::int64_t>() == 1102 * kPixels + kPixelLoopEntryExitCycles + kOtherStagesFillCycles);
    CHECK(ms(out) < kRow5Ms);   // faster than the merged loop of constant bound
}

TEST_CASE("BS2bc Spatial: the HLS-style estimate is pinned at 2.87e8 clocks, 38 % above the paper's 2.08e8", "[paper][slow]") {
    const system::frame_outputs out = run_row("05_bs2bc_spatial.yaml");
    // a pixel: 9 target pairs of 114 cycles (68 + 3 + 4 x 10 + 3: the merged loop's 11 iterations,
    // each with the four reads in the port's cycles 0-3, no bounds to take) after the 65-cycle
    // reference fetch and the loop's entry and exit, 1093 cycles x 262144 pixels; the paper's
    // figure would need the port to serve the two targets' reads at twice its rate (docs/paper.md, row 5)
    CHECK(out.report["hls_estimate_cycles"].get<std::int64_t>() == 1093 * kPixels + kPixelLoopEntryExitCycles + kOtherStagesFillCycles);
}

TEST_CASE("BS2bc Spatial with worst-case trip counts takes the pinned bound, above the simulated time", "[paper][slow]") {
    check_worst_case_bound("05_bs2bc_spatial.yaml", kRow5WorstCycles, kRow5Cycles);
}

TEST_CASE("Combination with worst-case trip counts takes the pinned bound, above the simulated time", "[paper][slow]") {
    // paper HLS 1.41e7 lies below its measured 334 ms (6.7e7 clocks); the model's bound does not
    check_worst_case_bound("06_combination.yaml", kRow6WorstCycles, kRow6Cycles);
}

TEST_CASE("Hamm_Distance with worst-case trip counts takes the pinned bound, above the simulated time", "[paper][slow]") {
    check_worst_case_bound("07_hamm_distance.yaml", kRow7WorstCycles, kRow7Cycles);   // 334.46 ms at 200 MHz
}
