// One frame end to end through the SystemC/TLM model (model/system/plen_system.h). Each test
// case elaborates its own system (catch_discover_tests runs every case in its own process).
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "kernels/errors.h"
#include "kernels/functional_cache.h"
#include "kernels/golden.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"
#include "model/config/config.h"
#include "model/plen/plen_design.h"
#include "model/system/plen_system.h"
#include "tests/support/vcd_reader.h"
#include "tlm/burst_rules.h"

using namespace plensim;

namespace {

std::string design(const std::string& name) { return std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/" + name; }

system::frame_inputs small_scene() {
    const RenderedScene r = render_scene(builtin_scene("small"));
    return {r.raw, r.calibration, r.truth, {{"scene", "small"}}};
}

system::frame_outputs run(const std::string& file, const std::vector<std::string>& overrides = {},
                          const std::string& vcd = "") {
    config::Config cfg = config::Config::load(design(file));
    for (const std::string& o : overrides) cfg.set_assignment(o);
    return system::run_frame(cfg, small_scene(), vcd);
}

// A built-in scene, optionally resized, through a design file with overrides.
system::frame_outputs run_scene(const std::string& scene_name, const std::vector<std::string>& overrides = {}, int width = 0,
                                int height = 0) {
    SceneDescription scene = builtin_scene(scene_name);
    if (width > 0) scene.width_px = width, scene.height_px = height;
    const RenderedScene r = render_scene(scene);
    config::Config cfg = config::Config::load(design("final.yaml"));
    for (const std::string& o : overrides) cfg.set_assignment(o);
    return system::run_frame(cfg, {r.raw, r.calibration, r.truth,
                                   {{"scene", scene_name + " at " + std::to_string(scene.width_px) + " x " +
                                                  std::to_string(scene.height_px)}}});
}

// A VCD path in a directory of its own, removed with the test's other files.
struct vcd_scratch {
    std::filesystem::path dir = std::filesystem::temp_directory_path() / ("plensim_vcd_" + std::to_string(::getpid()));
    std::string vcd = (dir / "trace.vcd").string();
    vcd_scratch() { std::filesystem::create_directories(dir); }
    ~vcd_scratch() { std::filesystem::remove_all(dir); }
    vcd_scratch(const vcd_scratch&) = delete;
    vcd_scratch& operator=(const vcd_scratch&) = delete;
};

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// The baseline scans the small scene's 160 x 128 frame by rows, so its best-match pixel loop, which
// holds the target loop and is not flattened into the row loop, is entered on each of the 128 rows:
// +1 entry, +1 exit (facts §8).
constexpr std::uint64_t kBaselinePixelLoopEntryExitCycles = 128 * 2;

// The kernel's work counters of a run, over the frame (report.json depth.work): the trip counts
// the best-match stage's cycles follow from.
struct frame_work {
    std::uint64_t visited, compared, searched, invalid;
    explicit frame_work(const nlohmann::json& report)
        : visited(report["depth"]["work"]["targets_visited_total"]),
          compared(report["depth"]["work"]["candidates_compared_total"]),
          searched(report["depth"]["work"]["pixels_searched"]),
          invalid(report["depth"]["work"]["stop_reasons"]["invalid_pixel"]) {}
};

// report.json's entry of the buffer `name` in bram_buffers; the test fails if there is none.
const nlohmann::json& buffer_named(const nlohmann::json& report, const std::string& name) {
    for (const nlohmann::json& b : report["bram_buffers"])
        if (b["name"] == name) return b;
    FAIL("report.json bram_buffers has no " << name);
    throw std::logic_error("unreachable");
}

bool bit_equal(const DepthMap& a, const DepthMap& b) {
    return a.width == b.width && a.height == b.height &&
           std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)) == 0;
}

}  // namespace

TEST_CASE("Final design: the depth map read back from DDR equals the golden model bit for bit", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml");
    const system::frame_inputs in = small_scene();
    AlgorithmParams p;
    p.arithmetic = DepthArithmetic::fixed_point;   // final.yaml: Q8.8
    const GoldenResult golden = run_golden_model(in.image, in.calibration, p);
    CHECK(bit_equal(out.depth, golden.depth));
    CHECK(out.golden_equal);
    CHECK(out.report["depth"]["census_equal"].get<bool>());
    CHECK(out.report["depth"]["matches_equal"].get<bool>());
}

TEST_CASE("At a PL clock whose edges the DDR data miss, each stage's cycles still add up to its span", "[end_to_end]") {
    // 250 MHz (small scene): each wait rounded apart gained a cycle, so busy + stalled + blocked +
    // idle came to end_cycle - start_cycle + 1 for three stages (found 2026-12-24).
    const system::frame_outputs out = run("final.yaml", {"clock.pl_clock_mhz=250"});
    for (const auto& [name, st] : out.report["stages"].items()) {
        INFO(name);
        const auto sum = st["busy_cycles"].get<std::uint64_t>() + st["stall_cycles"].get<std::uint64_t>() +
                         st["blocked_cycles"].get<std::uint64_t>() + st["idle_cycles"].get<std::uint64_t>();
        CHECK(sum == st["end_cycle"].get<std::uint64_t>() - st["start_cycle"].get<std::uint64_t>());
    }
}

TEST_CASE("With the micro_image census the stages still equal the golden model bit for bit", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml", {"plen_module.algorithm.census_neighbourhood=micro_image"});
    CHECK(out.golden_equal);
    CHECK(out.report["depth"]["census_equal"].get<bool>());
    CHECK(out.report["algorithm"]["census_neighbourhood"] == "micro_image");
}

TEST_CASE("Census codes in DDR: the result still equals the golden model bit for bit", "[end_to_end]") {
    const system::frame_outputs out = run("baseline.yaml");
    CHECK(out.golden_equal);
}

TEST_CASE("Census codes in DDR: every word the best-match stage reads back is the word the census stage wrote", "[end_to_end]") {
    const system::frame_outputs out = run("baseline.yaml");
    // The search takes its codes from the kernels; the DDR reads carry the words, and each one is
    // checked against the word written for its pixel (frame_context::verify_census_readback). The
    // baseline reads one word a transaction: each pixel's own, then each candidate inside its targets.
    const nlohmann::json& readback = out.report["depth"]["census_readback"];
    CHECK(readback["words_checked"].get<std::uint64_t>() == out.report["transactions"]["best_match_stage"].get<std::uint64_t>());
    CHECK(readback["words_checked"].get<std::uint64_t>() > 0);
    CHECK(readback["words_differing"].get<std::uint64_t>() == 0);
}

TEST_CASE("Census codes in BRAM: no word is read back from DDR", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml");
    CHECK(out.report["depth"]["census_readback"]["words_checked"].get<std::uint64_t>() == 0);
}

TEST_CASE("Two image ports read a stripe side by side: with 1-beat bursts the census waits 6068 cycles, not 16645", "[end_to_end][hp]") {
    // Section 5.5 splits each stripe between HP0 and HP3. Until 2026-12-24 HP0's whole share was
    // booked before HP3's first burst, so HP3 waited behind it in the DDR queue: the census stage
    // stalled 16645 cycles (16725 through HP0 alone, measured); booked in turn, the two shares
    // overlap (docs/timing-model.md §6 item 11). Pinned measured figures, small scene.
    const system::frame_outputs out = run("final.yaml", {"plen_module.memory.image_hp_ports=[0, 3]", "plen_module.memory.max_burst_beats=1",
                                                         "plen_module.memory.max_outstanding=1"});
    // 5940 before the APU's writes were posted, 6117 before the best-match pixel loop's entry and exit,
    // 6110 before the posting masters waited for their outstanding slots (2026-12-25)
    CHECK(out.report["stages"]["census"]["stall_cycles"].get<std::uint64_t>() == 6068);
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == 412684);   // 418874 through HP0 alone (then 412363; 412435 before the pixel loop's entry and exit)
}

TEST_CASE("Final design on the small scene takes the pinned number of AXI Timer cycles", "[end_to_end][pinned]") {
    // Pinned 2026-12-12 from the model itself (not the paper): the small scene, final.yaml, the
    // platform as committed. A change that moves it must update it here with the reason.
    // 380723 -> 306331: final.yaml became Table 3's Memory_Opt. row (C0 = 92 with 23 x 32 banks,
    // early-termination dependence distance 2, so the target loop reaches II 1).
    // 306331 -> 306940: the depth map is written in the column-block layout, one burst train per
    // completed stripe instead of a 4-byte write per pixel (fewer, later writes; BRESP of the last).
    // 306940 -> 306928: the HP ports' AFI latency fitted on Table 3's Combination row (8 -> 4 cycles).
    // 306928 -> 318576: final.yaml sizes C0 for the camera (buffer_slices: auto); the small scene's
    // targets reach 69 slices, so its buffer holds 69 instead of 92 and the census stage waits for
    // room sooner.
    // 318576 -> 313320: the census compares every window pixel of the image (Section 5.4), not only
    // the centre's valid micro-image; fewer pixels go on to the longer baselines.
    // 313320 -> 313280: the driver runs the timer cascaded (64 bits): one more register write
    // before ap_start starts the frame 64 cycles later, and its DDR traffic meets the refresh
    // schedule (tREFI, from time 0) at another phase. Without that write the count is unchanged.
    // 313280 -> 312306 (2026-12-13): the depth map of a column-block scan is written column by
    // column (the last stripe's write no longer ends the frame), the depth loop's fill is charged
    // as its drain after the last slice (+18), and a DDR request booked behind a later one of its
    // bank no longer finds the bank refreshed.
    // 312306 -> 312334 (2026-12-19): the DDR4 spacing rules (tCCD_L between the BL8s of one bank,
    // tRRD, tWTR, tRTP) slow the image's block reads slightly.
    // 312334 -> 312326 (2026-12-20): the HP ports pass a slice's R beats on as they arrive
    // (cut-through), so the image's block reads come back a little sooner.
    // 312326 -> 239499 (2026-12-20): the Hamming tree and the compare levels chain within clock
    // cycles as HLS chains operators (model/hls/adder.h), so a target's pipeline is 4 cycles deep
    // instead of 9 and the best-match stage spends 5 cycles less on every pixel it searches.
    // 239499 -> 417985 (2026-12-20): the final design's target loop keeps its fixed trip count
    // (early_termination: predicated, docs/paper.md row 8): every searched pixel takes all targets.
    // 417985 -> 417976 (2026-12-23): the AFI latency refitted on Combination (4 + 5 -> 3 + 3 cycles)
    // after a port-bound iteration's accesses got their own port cycles; the image reads return sooner.
    // 417976 -> 417978 (2026-12-23): the m_axi adapter issues an address only on a PL clock edge.
    // 417978 -> 417974 (2026-12-23): the HP ports act on PL clock edges only (commands, R beats,
    // BRESP), and the AFI latency refitted on Combination (3 + 3 -> 2 + 3 cycles).
    // 417974 -> 406386 (2026-12-24): `buffer_slices: auto` gives the census buffer one slice beyond
    // the targets' 69 when it fits (70, rounded up to the 23-slice banks: 92), so the census stage
    // fills a slot while the search reads its window instead of the two taking turns.
    // 406386 -> 406266 (2026-12-24): the image stripe's two port shares (HP0, HP3) are booked burst
    // by burst in turn, not HP0's whole share first (docs/timing-model.md §6 item 11).
    // 406266 -> 406201 (2026-12-25): the APU's register writes are posted (facts §5): the CPU hands
    // each to the interface in a PL cycle instead of waiting 320 ns, so ap_start reaches the
    // Plen-Module 1 cycle after the timer's start instead of 64, and the frame starts 5.1 us
    // earlier, at another phase of the refresh schedule.
    // 406201 -> 406521 (2026-12-25): the best-match pixel loop, which holds the target loop and is
    // not flattened into the slice loop, takes its entry and exit on each of the 160 column slices
    // (facts §8: +1, +1; the search is the slowest stage, so all 320 cycles show).
    const system::frame_outputs out = run("final.yaml");
    CHECK(out.report["census_buffer_slices"].get<int>() == 92);
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == 406521);
    // the candidate loop is unrolled into the pipelined target loop: no loop, no trip count
    CHECK_FALSE(out.report["schedule"]["candidate_loop"].contains("trip_count"));
}

TEST_CASE("Baseline design on the small scene takes the pinned number of AXI Timer cycles", "[end_to_end][pinned]") {
    const system::frame_outputs out = run("baseline.yaml");
    // 100054785 -> 99985622: the HP ports' AFI latency fitted on Combination (8 -> 4 cycles)
    // 99985622 -> 94160110: the census compares every window pixel of the image (Section 5.4)
    // 94160110 -> 94160046: the timer cascaded to 64 bits (one more register write before ap_start).
    // The census reads wait on refreshes, which fall at fixed times, so the read stream locks to the
    // refresh schedule and a start 64 cycles later ends at the same time: 64 cycles fewer. With
    // ddr4_controller.trefi_ns = 1e9 (no refresh) the count does not depend on the start.
    // 94160046 -> 94160064 (2026-12-13): the depth loop's fill is charged as its drain after the
    // last slice, where it delays the frame's end (depth 19 - II 1 = 18 cycles).
    // 94160064 -> 94172545 (2026-12-19): the DDR4 spacing rules (tCCD_L, tRRD, tWTR, tRTP).
    // 94172545 -> 92888336 (2026-12-20): the sequential Hamming and the compare chained within
    // cycles (4 instead of 4 + 1), and the AFI response latency refitted on Combination (4 -> 5).
    // 92888336 -> 92876485 (2026-12-23): the AFI latency refitted to 3 + 3 cycles (docs/calibration-method.md).
    // 92876485 -> 34927891 (2026-12-23): the rolled candidate loop's iterations with no candidate
    // in the target skip their m_axi read: 1 cycle instead of 68 (next test).
    // 34927891 -> 34928300 (2026-12-23): the m_axi adapter issues an address only on a PL clock
    // edge, one a cycle, also when a completion frees its outstanding slot between edges.
    // 34928300 -> 34129429 (2026-12-23): the candidate loop runs over the candidates inside the
    // target only (candidate_trip_count: target_span, next test), at one compare a target for its bounds.
    // 34129429 -> 34129428 (2026-12-23): the reads issue after the span's bounds, a cycle later.
    // 34129428 -> 34112623 (2026-12-23): the HP ports act on PL clock edges only, and the AFI
    // latency refitted to 2 + 3 cycles: every census read's round trip a cycle shorter.
    // 34112623 -> 34129428 (2026-12-23): the DDR4 controller precharges every bank tRP before a
    // refresh, keeps tFAW against ACTs booked after the new one, and programs ns timings in whole tCK.
    // 34129428 -> 34136023 (2026-12-24): every pixel issues the m_axi read of its own code (and label)
    // before the search; until then its scheduled latency was charged with no DDR read.
    // 34136023 -> 34135408 (2026-12-25): the APU's register writes are posted (the test above).
    // 34135408 -> 34135758 (2026-12-25): a target's reads go out after the target loop's entry
    // cycle, and a rolled candidate loop's after its own (facts §8: +1 entry).
    // 34135758 -> 34135917 (2026-12-25): the pixel loop takes its entry and exit on each of the 128
    // rows (facts §8); 256 cycles of compute, less the stalls they overlap.
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == 34135917);
}

TEST_CASE("Baseline design: the DDR energy counts the whole bursts its 4-byte census reads move", "[end_to_end][power]") {
    const system::frame_outputs out = run("baseline.yaml");
    const nlohmann::json& ddr = out.report["ddr"];
    // Each census read asks for one 4-byte word, 4-aligned, and the DRAM moves its 64-byte BL8
    // (facts §3: 64-bit bus, BL8; §9 derives the energy per BL8).
    const auto census_reads = out.report["stages"]["best_match"]["transactions"].get<std::uint64_t>();
    REQUIRE(census_reads > 0);
    CHECK(ddr["burst_bytes_read"].get<std::uint64_t>() >= 64 * census_reads);
    CHECK(ddr["burst_bytes_read"].get<std::uint64_t>() > 10 * ddr["bytes_read"].get<std::uint64_t>());
    const double frame_s = out.report["execution_time_ms"].get<double>() / 1e3;
    const double bits_moved = 8.0 * (ddr["burst_bytes_read"].get<double>() + ddr["burst_bytes_written"].get<double>());
    CHECK(out.report["power"]["ddr_dynamic_w"].get<double>() == Approx(bits_moved * 15e-12 / frame_s));   // 15 pJ/bit
}

TEST_CASE("Baseline design: the DDR's burst bandwidth is the bytes its bursts moved over the accelerator's time", "[end_to_end]") {
    const system::frame_outputs out = run("baseline.yaml");
    const nlohmann::json& ddr = out.report["ddr"];
    const double accelerator_s = out.report["accelerator_cycles"].get<double>() / (out.report["clock_mhz"].get<double>() * 1e6);
    const double burst_bytes = ddr["burst_bytes_read"].get<double>() + ddr["burst_bytes_written"].get<double>();
    const double asked_bytes = ddr["bytes_read"].get<double>() + ddr["bytes_written"].get<double>();
    CHECK(ddr["burst_bandwidth_gb_per_s"].get<double>() == Approx(burst_bytes / accelerator_s / 1e9));
    CHECK(ddr["bandwidth_gb_per_s"].get<double>() == Approx(asked_bytes / accelerator_s / 1e9));
    // 4-byte census reads in 64-byte bursts: the DRAM moves several times what was asked for
    CHECK(ddr["burst_bandwidth_gb_per_s"].get<double>() > 5 * ddr["bandwidth_gb_per_s"].get<double>());
}

TEST_CASE("A functional cache that cannot be written costs the run only the cache, not its result", "[end_to_end][cache]") {
    // A directory where the frame's cache file would go: the store fails as on a full disk.
    const config::Config cfg = config::Config::load(design("final.yaml"));
    const RenderedScene r = render_scene(builtin_scene("small"));
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("plensim_fc_blocked_" + std::to_string(::getpid()));
    const std::uint64_t key = functional_key(r.raw, r.calibration, plen::plen_design_from_config(cfg).algorithm);
    std::filesystem::create_directories(functional_frame_path(dir.string(), key));
    const system::frame_outputs out = system::run_frame(cfg, {r.raw, r.calibration, r.truth, {{"scene", "small"}}, dir.string()});
    CHECK(out.golden_equal);
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == 406521);   // the final design's pinned count (above)
    CHECK(std::filesystem::is_directory(functional_frame_path(dir.string(), key)));
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
}

TEST_CASE("A run that reads the functional cache removes the staged files that ended writers left there", "[end_to_end][cache]") {
    // The frame is stored already, so the run only reads it; a writer killed mid-store (SIGKILL:
    // no handler ran) left its staged file beside it.
    const config::Config cfg = config::Config::load(design("final.yaml"));
    const RenderedScene r = render_scene(builtin_scene("small"));
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("plensim_fc_reader_" + std::to_string(::getpid()));
    const plen::PlenDesign d = plen::plen_design_from_config(cfg);
    const std::uint64_t key = functional_key(r.raw, r.calibration, d.algorithm);
    GoldenResult g = run_golden_model(r.raw, r.calibration, d.algorithm);
    store_functional_frame(dir.string(), key, {std::move(g.census), std::move(g.matches), std::move(g.depth)});
    const pid_t ended = ::fork();
    if (ended == 0) ::_exit(0);
    REQUIRE(ended > 0);
    REQUIRE(::waitpid(ended, nullptr, 0) == ended);
    const std::string stale = functional_frame_path(dir.string(), key) + ".partial." + std::to_string(ended);
    std::ofstream(stale) << "half";
    const system::frame_outputs out = system::run_frame(cfg, {r.raw, r.calibration, r.truth, {{"scene", "small"}}, dir.string()});
    CHECK(out.golden_equal);
    CHECK_FALSE(std::filesystem::exists(stale));
    CHECK(std::filesystem::exists(functional_frame_path(dir.string(), key)));   // the frame it read stays
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
}

TEST_CASE("The functional cache's staged file, which a signal must remove, is the one the store writes through", "[end_to_end][cache]") {
    const config::Config cfg = config::Config::load(design("final.yaml"));
    const RenderedScene r = render_scene(builtin_scene("small"));
    const std::string dir = "/nonexistent/cache";   // only named, not made
    const std::uint64_t key = functional_key(r.raw, r.calibration, plen::plen_design_from_config(cfg).algorithm);
    // `<key>.plf.partial.<pid>`: OutputFileSet's staging name (kernels/image_io.h)
    CHECK(system::functional_cache_staging_file(cfg, {r.raw, r.calibration, r.truth, {}, dir}) ==
          functional_frame_path(dir, key) + ".partial." + std::to_string(::getpid()));
    CHECK(system::functional_cache_staging_file(cfg, {r.raw, r.calibration, r.truth, {}, ""}).empty());   // no cache
}

// The baseline's rolled candidate loop over DDR, per target: the bounds of its span (1), its
// iterations (64 scheduled m_axi cycles + the sequential Hamming and compare, 4), its entry and
// exit (2) and the flag's compare (1); every candidate inside its target is one DDR read.
TEST_CASE("Baseline design runs a target's candidate loop over the candidates inside the target only", "[end_to_end]") {
    const system::frame_outputs out = run("baseline.yaml");
    const nlohmann::json& sch = out.report["schedule"];
    const auto [visited, compared, searched, invalid] = frame_work(out.report);
    const std::uint64_t m = sch["candidates_per_target"];
    REQUIRE(sch["candidate_loop"]["trip_count"].get<std::string>() == "target_span");
    REQUIRE(sch["candidate_loop"]["depth_cycles"].get<std::uint64_t>() == 68);
    REQUIRE(sch["target_loop"]["depth_cycles"].get<std::uint64_t>() == 1 + m * 68 + 2 + 1);
    // every pixel reads its own code (its label is its validity), every candidate inside its target one more
    CHECK(out.report["stages"]["best_match"]["transactions"].get<std::uint64_t>() == searched + invalid + compared);
    // A searched pixel: the reference fetch (64 + 1) and the target loop's entry and exit (2), then
    // each target's static iteration; an invalid one its validity test (64 + 1). The loop runs only
    // the span of candidates inside the target and gives back 68 cycles for each candidate outside
    // it. The valid disc is convex, so the span holds almost only candidates inside; the few
    // outside it (rounded offsets passing a pixel just outside the disc) cost the state machine's
    // membership test, 1 cycle each: 238 on this scene, far below 0.1 % of the candidates outside.
    const std::uint64_t every_read = searched * (65 + 2) + invalid * 65 + visited * (1 + m * 68 + 2 + 1);
    const std::uint64_t outside = visited * m - compared, none_run = every_read - outside * 68;
    const std::uint64_t busy = out.report["stages"]["best_match"]["busy_cycles"];
    REQUIRE(busy >= none_run);
    CHECK(busy - none_run < outside / 1000);
}

TEST_CASE("With the validity LUT in BRAM an invalid pixel reads nothing from DDR", "[end_to_end]") {
    // The LUT tells the pixel loop that a pixel is invalid (validity test: BRAM 2 + compare 1
    // cycles); a searched pixel still reads its own code, and every candidate inside its target one.
    const system::frame_outputs out = run("baseline.yaml", {"plen_module.best_match.validity_lut_in_bram=true"});
    const auto [visited, compared, searched, invalid] = frame_work(out.report);
    REQUIRE(invalid > 0);
    CHECK(out.report["stages"]["best_match"]["transactions"].get<std::uint64_t>() == searched + compared);
}

TEST_CASE("A pipelined candidate loop over the span costs its depth once and a cycle an iteration", "[end_to_end]") {
    // The baseline with its candidate loop pipelined (Table 3 row 3's loop nest): 68 cycles deep
    // (64 scheduled m_axi cycles + the sequential Hamming and compare), II 1.
    const system::frame_outputs out = run("baseline.yaml", {"plen_module.best_match.candidate_loop.pipelined=true"});
    const nlohmann::json& bm = out.report["stages"]["best_match"];
    const auto [visited, compared, searched, invalid] = frame_work(out.report);
    REQUIRE(out.report["schedule"]["candidate_loop"]["depth_cycles"].get<std::uint64_t>() == 68);
    REQUIRE(out.report["schedule"]["candidate_loop"]["ii"].get<std::uint64_t>() == 1);
    const std::uint64_t loops = bm["candidate_loops_run"], iterations = bm["candidate_iterations_run"];
    // Every candidate inside a target is an iteration of its span; the few others in a span (rounded
    // offsets passing a pixel just outside the disc) are disabled iterations.
    CHECK(iterations >= compared);
    CHECK(iterations - compared < compared / 1000);
    CHECK(loops <= visited);
    // A searched pixel: the reference fetch (64 + 1) and the target loop's entry and exit (2); an
    // invalid one its validity test (65). A target: the span's bounds (1), the candidate loop's
    // entry and exit (2) and the flag (1), and, when its span is not empty, the loop's latency
    // 68 + (n - 1) for its n iterations. A row: the pixel loop's entry and exit.
    CHECK(bm["busy_cycles"].get<std::uint64_t>() == searched * (65 + 2) + invalid * 65 + visited * (1 + 2 + 1) +
                                                         loops * (68 - 1) + iterations + kBaselinePixelLoopEntryExitCycles);
}

TEST_CASE("An unrolled loop over the span runs iterations of two from the first candidate inside", "[end_to_end]") {
    // The baseline with its candidate loop pipelined and unrolled x2 (Table 3 row 4's loop nest):
    // the two reads of an iteration in the m_axi port's cycles 0 and 1, 64 + 1 + 4 = 69 deep, II 2.
    const system::frame_outputs out = run("baseline.yaml", {"plen_module.best_match.candidate_loop.pipelined=true",
                                                            "plen_module.best_match.candidate_loop.unroll_factor=2"});
    const nlohmann::json& bm = out.report["stages"]["best_match"];
    const auto [visited, compared, searched, invalid] = frame_work(out.report);
    REQUIRE(out.report["schedule"]["candidate_loop"]["depth_cycles"].get<std::uint64_t>() == 69);
    REQUIRE(out.report["schedule"]["candidate_loop"]["ii"].get<std::uint64_t>() == 2);
    const std::uint64_t loops = bm["candidate_loops_run"], iterations = bm["candidate_iterations_run"];
    // A span of n candidates takes ceil(n / 2) iterations counted from its first candidate: at
    // least half the candidates inside, and at most one more than that per loop (an odd n), apart
    // from the few disabled candidates within a span.
    CHECK(2 * iterations >= compared);
    CHECK(2 * iterations - compared <= loops + compared / 1000);
    // As for II 1 (previous test), with the loop's latency 69 + 2 (ceil(n / 2) - 1).
    CHECK(bm["busy_cycles"].get<std::uint64_t>() == searched * (65 + 2) + invalid * 65 + visited * (1 + 2 + 1) +
                                                         loops * (69 - 2) + 2 * iterations + kBaselinePixelLoopEntryExitCycles);
}

TEST_CASE("Baseline with a fixed candidate trip count charges a candidate outside its target 1 cycle", "[end_to_end]") {
    const system::frame_outputs out = run("baseline.yaml", {"plen_module.best_match.candidate_trip_count=fixed"});
    const nlohmann::json& sch = out.report["schedule"];
    const auto [visited, compared, searched, invalid] = frame_work(out.report);
    const std::uint64_t m = sch["candidates_per_target"], target_depth = sch["target_loop"]["depth_cycles"];
    // No bounds to take: the target's body is the M iterations, the entry and exit and the flag.
    REQUIRE(sch["candidate_loop"]["trip_count"].get<std::string>() == "fixed");
    REQUIRE(target_depth == m * 68 + 2 + 1);
    REQUIRE(sch["candidate_loop"]["skipped_iteration_cycles"].get<std::uint64_t>() == 1);
    CHECK(out.report["stages"]["best_match"]["transactions"].get<std::uint64_t>() == searched + invalid + compared);
    // The rolled loop's state machine gives back 68 - 1 cycles for each candidate outside its
    // target: it tests the membership (1 cycle) and skips the read and the Hamming.
    const std::uint64_t every_read =
        searched * (65 + 2) + invalid * 65 + visited * target_depth + kBaselinePixelLoopEntryExitCycles;
    CHECK(out.report["stages"]["best_match"]["busy_cycles"].get<std::uint64_t>() == every_read - (visited * m - compared) * (68 - 1));
}

TEST_CASE("The timer measures the accelerator plus the interrupt path, and nothing before ap_start", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml");
    const auto timer = out.report["execution_cycles"].get<std::uint64_t>();
    const auto accel = out.report["accelerator_cycles"].get<std::uint64_t>();
    // IRQ entry 500 ns (100 cycles) + one HPM0 read of the timer (300 ns + a few cycles) on top of
    // the accelerator; less than 1000 cycles in all (facts §5, §6).
    CHECK(timer > accel);
    CHECK(timer - accel < 1000);
}

TEST_CASE("The ISR clears the interrupt status: ISR reads 1 before and 0 after the toggle", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml");
    CHECK(out.report["interrupt"]["isr_before_clear"].get<unsigned>() == 1u);
    CHECK(out.report["interrupt"]["isr_after_clear"].get<unsigned>() == 0u);
}

TEST_CASE("The final design's target loop reaches II 1: tree Hamming and the threshold compare chain into one cycle", "[end_to_end]") {
    const system::frame_outputs fast = run("final.yaml");
    // early-termination recurrence: 5 adder levels + 1 compare level at 0.6 ns = 3.6 ns, within the
    // usable 4.375 ns of a 200 MHz cycle (12.5 % uncertainty): 1 cycle, consumed in the next iteration
    CHECK(fast.report["schedule"]["target_loop"]["ii"].get<int>() == 1);
}

TEST_CASE("With the sequential-chain Hamming the final design keeps II 1 in a target loop 2 cycles deeper", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml", {"plen_module.best_match.hamming=sequential_chain"});
    // The overlapped flag carries one compare (II 1); the Hamming of 23 chain steps with the
    // compares takes 4 cycles instead of the tree's 2: depth BRAM 2 + 4 = 6 instead of 4.
    CHECK(out.report["schedule"]["target_loop"]["ii"].get<int>() == 1);
    CHECK(out.report["schedule"]["target_loop"]["depth_cycles"].get<int>() == 6);
    CHECK(out.report["depth"]["golden_equal"].get<bool>());
}

TEST_CASE("Consuming the strict early-termination flag two iterations later halves the II to 2", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml", {"plen_module.best_match.early_termination=exit",
                                                         "plen_module.best_match.early_termination_flag=strict",
                                                         "plen_module.best_match.early_termination_distance=2"});
    // the strict flag's recurrence is the whole 4-cycle iteration (BRAM read 2 + 2 chained),
    // over a dependence distance of 2: ceil(4 / 2) = 2
    CHECK(out.report["schedule"]["target_loop"]["ii"].get<int>() == 2);
    CHECK(out.report["schedule"]["target_loop"]["ii_reason"].get<std::string>().find("distance 2") != std::string::npos);
}

TEST_CASE("A predicated early termination runs the target loop over all 18 targets of every searched pixel", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml");   // early_termination: predicated (paper row 8)
    // n_T = 18 targets for l_max = 4 (docs/algorithm.md); invalid pixels are not searched
    const auto searched = out.report["depth"]["work"]["pixels_searched"].get<std::uint64_t>();
    CHECK(out.report["stages"]["best_match"]["iterations"].get<std::uint64_t>() == searched * 18);
    CHECK(out.report["depth"]["work"]["targets_visited_total"].get<std::uint64_t>() < searched * 18);   // the search stops early
}

TEST_CASE("An exiting early termination runs the target loop over the targets the search visits", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml", {"plen_module.best_match.early_termination=exit"});
    CHECK(out.report["stages"]["best_match"]["iterations"].get<std::uint64_t>() ==
          out.report["depth"]["work"]["targets_visited_total"].get<std::uint64_t>());
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() < 406521);   // faster than the pinned predicated run
    CHECK(out.report["depth"]["golden_equal"].get<bool>());
}

TEST_CASE("The strict early-termination flag holds an exiting final design at its target depth, II 4, and shows in report.json", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml", {"plen_module.best_match.early_termination=exit",
                                                         "plen_module.best_match.early_termination_flag=strict"});
    // the exit test waits for the flag at the end of the 4-cycle iteration (BRAM read 2 + 2 chained)
    CHECK(out.report["schedule"]["early_termination_flag"].get<std::string>() == "strict");
    CHECK(out.report["schedule"]["target_loop"]["ii"].get<int>() == 4);
    CHECK(out.report["schedule"]["target_loop"]["ii_reason"].get<std::string>().find("strict") != std::string::npos);
    CHECK(out.report["depth"]["golden_equal"].get<bool>());
}

TEST_CASE("An unknown candidate_trip_count is a one-line error naming the key and the words it takes", "[end_to_end]") {
    CHECK_THROWS_WITH(run("baseline.yaml", {"plen_module.best_match.candidate_trip_count=all"}),
                      Catch::Matchers::StartsWith("<command line>: key 'plen_module.best_match.candidate_trip_count': expected one of 'target_span', 'fixed', got 'all'"));
}

TEST_CASE("An unknown early_termination_flag is a one-line error naming the key and the words it takes", "[end_to_end]") {
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.best_match.early_termination_flag=late"}),
                      Catch::Matchers::StartsWith("<command line>: key 'plen_module.best_match.early_termination_flag': expected one of 'overlapped', 'strict', got 'late'"));
}

TEST_CASE("A predicated target loop with the strict flag reads no census codes for the targets after the stop", "[end_to_end]") {
    const system::frame_outputs out = run("../paper/06_combination.yaml", {"plen_module.best_match.early_termination=predicated",
                                                                         "plen_module.best_match.early_termination_flag=strict"});
    // codes in DDR, one m_axi read per pixel (its own code) and per compared candidate: a target
    // starts once the flag before it is known, so only the targets the search visited read
    const auto [visited, compared, searched, invalid] = frame_work(out.report);
    CHECK(out.report["stages"]["best_match"]["transactions"].get<std::uint64_t>() == searched + invalid + compared);
    CHECK(out.report["stages"]["best_match"]["iterations"].get<std::uint64_t>() == searched * 18);
    CHECK_FALSE(out.report["schedule"]["target_loop"].contains("targets_in_flight_at_stop"));
}

TEST_CASE("With the overlapped flag the targets started before a stop is known have read their codes", "[end_to_end]") {
    const system::frame_outputs out = run("../paper/06_combination.yaml");
    // Combination on the small scene: M = 16 reads a target, depth 64 + 15 + 4 = 83, II 16, so
    // ceil(83 / 16) - 1 = 5 targets have started when the stopping target's flag is known, 83 cycles
    // after it started. The first four have issued their 16 reads (cycles 16-79 after it), the fifth
    // its first three (80-82): at most 67 reads more than the compared candidates (and every
    // pixel's own code) for each pixel the flag stops.
    REQUIRE(out.report["schedule"]["target_loop"]["depth_cycles"].get<int>() == 83);
    REQUIRE(out.report["schedule"]["target_loop"]["targets_in_flight_at_stop"].get<int>() == 5);
    const auto reads = out.report["stages"]["best_match"]["transactions"].get<std::uint64_t>();
    const auto [visited, compared, searched, invalid] = frame_work(out.report);
    const std::uint64_t needed = searched + invalid + compared;
    const auto stops = out.report["depth"]["work"]["stop_reasons"]["no_match_at_shorter"].get<std::uint64_t>();
    CHECK(reads > needed);
    CHECK(reads - needed <= stops * (4 * 16 + 3));
    CHECK(out.golden_equal);   // their compares are disabled: the depth map does not change
}

TEST_CASE("A predicated early termination with a rolled target loop is a one-line error naming the key", "[end_to_end]") {
    CHECK_THROWS_WITH(run("baseline.yaml", {"plen_module.best_match.early_termination=predicated"}),
                      Catch::Matchers::StartsWith("<command line>: key 'plen_module.best_match.early_termination': 'predicated' needs a pipelined target loop"));
}

TEST_CASE("An unpartitioned census buffer raises the target-loop II to 8 and slows the frame", "[end_to_end]") {
    const system::frame_outputs slow = run("final.yaml", {"plen_module.best_match.buffer_partition=none"});
    // 16 candidates (M = round(17.3 - 1)) on one bank's 2 ports: II = 8 instead of 1
    CHECK(slow.report["schedule"]["target_loop"]["ii"].get<int>() == 8);
    // slower than the pinned partitioned run (406521 cycles, the pinned test above)
    CHECK(slow.report["execution_cycles"].get<std::uint64_t>() > 406521);
}

TEST_CASE("Every stage's busy, stall, blocked and idle cycles fit in the frame", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml");
    const auto accel = out.report["accelerator_cycles"].get<std::uint64_t>();
    for (const char* s : {"preprocessing", "census", "best_match", "depth_evaluation"}) {
        const auto& st = out.report["stages"][s];
        CHECK(st["busy_cycles"].get<std::uint64_t>() > 0);
        CHECK(st["busy_cycles"].get<std::uint64_t>() + st["stall_cycles"].get<std::uint64_t>() +
                  st["blocked_cycles"].get<std::uint64_t>() + st["idle_cycles"].get<std::uint64_t>() <=
              accel + 1);
    }
}

TEST_CASE("In the final design the census stage waits on the best-match stage, not on memory", "[end_to_end]") {
    // The best-match stage is the bottleneck (busy for over 90 % of the frame), so the census loop,
    // about 14 times faster on the small scene, spends most of its time blocked on room in the
    // census buffer of Fig. 16; its image reads through HP0 and HP3 run ahead and make it wait
    // only at the start.
    const system::frame_outputs out = run("final.yaml");
    const nlohmann::json& ct = out.report["stages"]["census"];
    const nlohmann::json& bm = out.report["stages"]["best_match"];
    const auto accel = out.report["accelerator_cycles"].get<double>();
    auto cycles = [](const nlohmann::json& st, const char* kind) { return st[std::string(kind) + "_cycles"].get<double>(); };
    const double census_lifetime = cycles(ct, "busy") + cycles(ct, "stall") + cycles(ct, "blocked") + cycles(ct, "idle");
    CHECK(cycles(bm, "busy") > 0.9 * accel);
    CHECK(cycles(ct, "blocked") > 0.8 * census_lifetime);
    CHECK(cycles(ct, "stall") < 0.001 * census_lifetime);
    CHECK(cycles(bm, "blocked") == 0);   // the depth stage keeps up
}

TEST_CASE("With the census codes in DDR the census stage is never blocked", "[end_to_end]") {
    // It writes each slice's codes to DDR and goes on: there is no census buffer to fill.
    const system::frame_outputs out = run("final.yaml", {"plen_module.best_match.census_storage=ddr"});
    CHECK(out.report["stages"]["census"]["blocked_cycles"].get<std::uint64_t>() == 0);
}

TEST_CASE("The report names the bottleneck: the stage busiest or stalled longest, as fractions of the accelerator's cycles", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml");
    // The final design's census stage is blocked behind the best-match stage, which computes for
    // nearly the whole frame (docs/plen-module.md, "Busy, stall, blocked, idle")
    const nlohmann::json& b = out.report["bottleneck"];
    CHECK(b["stage"] == "best_match");
    const nlohmann::json& bm = out.report["stages"]["best_match"];
    const double frame = out.report["accelerator_cycles"].get<double>();
    CHECK(b["busy_fraction"].get<double>() == Approx(bm["busy_cycles"].get<double>() / frame));
    CHECK(b["stall_fraction"].get<double>() == Approx(bm["stall_cycles"].get<double>() / frame));
    CHECK(b["busy_fraction"].get<double>() > 0.9);
    for (const char* other : {"preprocessing", "census", "depth_evaluation"}) {
        const nlohmann::json& st = out.report["stages"][other];
        CHECK(st["busy_cycles"].get<double>() + st["stall_cycles"].get<double>() <
              bm["busy_cycles"].get<double>() + bm["stall_cycles"].get<double>());
    }
}

TEST_CASE("The report carries the keys users script against", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml");
    for (const char* k : {"execution_time_ms", "execution_cycles", "fps", "bram18k", "stages", "ddr", "hp_ports"})
        CHECK(out.report.contains(k));
    CHECK(out.report["fps"].get<double>() == Approx(1000.0 / out.report["execution_time_ms"].get<double>()));
}

TEST_CASE("An HP port's utilisation counts the cycles of the port's own clock, not the accelerator's", "[end_to_end]") {
    // The ports at 400 MHz, the Plen-Module at 200: a port's R beats over its 400 MHz cycles of the
    // frame. The final design reads the image in whole 16 B beats, so the beats are bytes / 16.
    const system::frame_outputs out = run("final.yaml", {"hp_port.clock_mhz=400"});
    const double frame_s = out.report["accelerator_cycles"].get<double>() / 200e6;
    const auto& hp0 = out.report["hp_ports"][0];
    const double beats = hp0["bytes_read"].get<double>() / 16.0;
    REQUIRE(beats > 0);
    CHECK(hp0["read_utilisation"].get<double>() == Approx(beats / (frame_s * 400e6)).epsilon(0.05));
}

TEST_CASE("With the census codes in DDR the report counts the reads the HP port held back for AXI ID order", "[end_to_end]") {
    // Every m_axi read of the Plen-Module carries one AXI ID, so the port returns them in issue
    // order (docs/timing-model.md): a census read whose DDR row was open waits for an earlier one
    // that had to open its row.
    const system::frame_outputs out = run("final.yaml", {"plen_module.best_match.census_storage=ddr"});
    const auto& hp0 = out.report["hp_ports"][0];
    REQUIRE(hp0["name"] == "S_AXI_HP0_FPD");
    CHECK(hp0["responses_held_for_order"].get<std::uint64_t>() > 0);
    CHECK(hp0["order_hold_ns"].get<double>() > 0.0);
    // no more holds than the PS bursts the port issued
    CHECK(hp0["responses_held_for_order"].get<std::uint64_t>() <= hp0["ps_bursts"].get<std::uint64_t>());
}

TEST_CASE("always_searched_max_distance set in a design reaches the stages, which still equal the golden model", "[end_to_end][config]") {
    const system::frame_outputs out = run("final.yaml", {"plen_module.algorithm.always_searched_max_distance=1.5"});
    CHECK(out.golden_equal);
    CHECK(out.report["algorithm"]["always_searched_max_distance"].get<double>() == 1.5);
}

TEST_CASE("A VCD trace of a run has the stages, channels, HP ports, DDR banks, interrupt and ap_done", "[end_to_end][vcd]") {
    const vcd_scratch scratch;
    const std::string& vcd = scratch.vcd;
    (void)run("final.yaml", {}, vcd);
    const std::string s = read_text(vcd);
    for (const char* name : {"busy", "stalled", "blocked", "slices", "rd_outstanding", "bank0_open_row", "interrupt", "ap_done", "ap_start", "counting"})
        CHECK(s.find(name) != std::string::npos);
    CHECK(s.find("$enddefinitions") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(vcd + ".partial." + std::to_string(::getpid()) + ".vcd"));
}

TEST_CASE("In the VCD an HP port's outstanding reads and writes rise at accept and are 0 again once every transfer completed", "[end_to_end][vcd]") {
    // Before, the counter was written at booking (ahead of simulated time) and never fell: it stuck
    // at the last accept's 8 for the rest of the frame.
    const vcd_scratch scratch;
    (void)run("final.yaml", {}, scratch.vcd);
    const test::vcd v = test::read_vcd(scratch.vcd);
    for (const char* counter : {"S_AXI_HP0_FPD.rd_outstanding", "S_AXI_HP0_FPD.wr_outstanding"}) {
        INFO(counter);
        const auto& changes = v.changes.at(v.id(counter));
        REQUIRE(changes.size() > 2);
        unsigned long highest = 0;
        for (const auto& [t, value] : changes) highest = std::max(highest, std::stoul(value, nullptr, 2));
        CHECK(highest >= 1);
        CHECK(highest <= 8);   // hp_port.read/write_cmd_queue_depth_entries
        CHECK(std::stoul(changes.back().second, nullptr, 2) == 0);
    }
}

TEST_CASE("With the HP ports on a clock of their own the Plen-Module's signals still change on its 5 ns edges only", "[end_to_end][vcd]") {
    // HP ports at 333 MHz deliver data and write responses between the 200 MHz edges, and the APU's
    // AXI-Lite writes arrive between them too; the accelerator's m_axi master and s_axilite slave
    // take them at their next edge (ap_start fell at 5503896 ps, stalls lasted 2293 ps, before)
    const vcd_scratch scratch;
    (void)run("final.yaml", {"hp_port.clock_mhz=333", "axi_timer.clock_mhz=77"}, scratch.vcd);
    const test::vcd v = test::read_vcd(scratch.vcd);
    std::size_t checked = 0;
    for (const auto& [name, id] : v.id_of) {
        if (name.rfind("SystemC.plen.", 0) != 0 || name.find("slices") != std::string::npos) continue;   // one-bit levels
        for (const auto& [t, value] : v.changes.at(id)) {
            INFO(name << " changes to " << value << " at " << t * v.timescale_ps << " ps");
            CHECK(t * v.timescale_ps % 5000 == 0);
            ++checked;
        }
    }
    CHECK(checked > 100);
}

TEST_CASE("In the VCD the image line buffer holds a slice only once its HP read has completed", "[end_to_end][vcd]") {
    // The reader books a slice's reads ahead of simulated time; the occupancy rises when the data
    // is in, so no read can have completed later than that (before, it rose at the booking, i.e.
    // at the first read's accept, while every read was still outstanding).
    const vcd_scratch scratch;
    (void)run("final.yaml", {}, scratch.vcd);
    const test::vcd v = test::read_vcd(scratch.vcd);
    const auto& reads = v.changes.at(v.id("S_AXI_HP0_FPD.rd_outstanding"));
    std::uint64_t first_completion = 0;   // the first fall of the outstanding reads
    for (std::size_t i = 1; i < reads.size() && first_completion == 0; ++i)
        if (std::stoul(reads[i].second, nullptr, 2) < std::stoul(reads[i - 1].second, nullptr, 2)) first_completion = reads[i].first;
    REQUIRE(first_completion > 0);
    const auto& held = v.changes.at(v.id("image_line_buffer.slices"));
    std::uint64_t first_held = 0;
    unsigned long most = 0;
    for (const auto& [t, value] : held) {
        const unsigned long slices = std::stoul(value, nullptr, 2);
        if (slices > 0 && first_held == 0) first_held = t;
        most = std::max(most, slices);
    }
    CHECK(first_held >= first_completion);
    CHECK(most <= 6);   // capacity: the 5-slice census window + 1 (plen_module: window + 1)
    CHECK(std::stoul(held.back().second, nullptr, 2) < 6);
}

// The channels' traced occupancies at the end of a VCD (name -> slices).
std::map<std::string, unsigned long> channel_occupancies_at_end(const test::vcd& v) {
    std::map<std::string, unsigned long> at_end;
    for (const char* channel : {"image_line_buffer", "census", "matches"}) {
        const auto& changes = v.changes.at(v.id(std::string("plen.channel.") + channel + ".slices"));
        at_end[channel] = changes.empty() ? 0 : std::stoul(changes.back().second, nullptr, 2);
    }
    return at_end;
}

TEST_CASE("In the VCD every channel is empty when the frame ends: a slice leaves once its consumer is done with it", "[end_to_end][vcd]") {
    // Until 2026-12-25 the image line buffer ended the frame at 2 (the census window's last slices
    // were never released).
    const vcd_scratch scratch;
    (void)run("final.yaml", {}, scratch.vcd);
    const std::map<std::string, unsigned long> empty = {{"image_line_buffer", 0}, {"census", 0}, {"matches", 0}};
    CHECK(channel_occupancies_at_end(test::read_vcd(scratch.vcd)) == empty);
}

TEST_CASE("In the VCD the census channel of codes in DDR is released as the search moves on and empty when the frame ends", "[end_to_end][vcd]") {
    // Until 2026-12-25 it counted every slice written (the search released none) and ended at the
    // small scene's 128 columns.
    const vcd_scratch scratch;
    (void)run("final.yaml", {"plen_module.best_match.census_storage=ddr"}, scratch.vcd);
    const test::vcd v = test::read_vcd(scratch.vcd);
    const std::map<std::string, unsigned long> empty = {{"image_line_buffer", 0}, {"census", 0}, {"matches", 0}};
    CHECK(channel_occupancies_at_end(v) == empty);
    // released as the search moves on, not all at the end: the occupancy falls many times
    std::size_t falls = 0;
    unsigned long before = 0;
    for (const auto& [t, value] : v.changes.at(v.id("plen.channel.census.slices"))) {
        const unsigned long now = std::stoul(value, nullptr, 2);
        falls += now < before;
        before = now;
    }
    CHECK(falls > 10);
}

TEST_CASE("In the VCD the census channel of a per-lens buffer design is empty when the frame ends", "[end_to_end][vcd]") {
    // census_storage: lens_buffer searches lens by lens from DDR; before 2026-12-25 its channel
    // ended the small scene at its 160 slices
    const vcd_scratch scratch;
    (void)run("final.yaml", {"plen_module.best_match.census_storage=lens_buffer"}, scratch.vcd);
    const std::map<std::string, unsigned long> empty = {{"image_line_buffer", 0}, {"census", 0}, {"matches", 0}};
    CHECK(channel_occupancies_at_end(test::read_vcd(scratch.vcd)) == empty);
}

TEST_CASE("In the VCD the AXI Timer counts once from before ap_start to after the interrupt and for at least the reported cycles", "[end_to_end][vcd]") {
    // The driver starts the cascaded timer, starts the Plen-Module, reads the count after the
    // interrupt and then stops the timer; the register accesses in between are a handful of
    // AXI-Lite round trips of about 60 PL cycles each (facts §6: 304 ns), well under 1000 cycles.
    const vcd_scratch scratch;
    const system::frame_outputs out = run("final.yaml", {}, scratch.vcd);
    const test::vcd v = test::read_vcd(scratch.vcd);
    const std::uint64_t cycle_ps = 5000;
    const std::uint64_t counted_cycles = out.report["execution_cycles"].get<std::uint64_t>();
    for (const char* timer : {"timer0.counting", "timer1.counting"}) {   // cascade: both halves count
        INFO(timer);
        const auto& changes = v.changes.at(v.id(timer));
        std::uint64_t rose = 0, fell = 0;
        int intervals = 0;
        for (std::size_t i = 1; i < changes.size(); ++i) {
            const bool now = std::stoul(changes[i].second, nullptr, 2) != 0, before = std::stoul(changes[i - 1].second, nullptr, 2) != 0;
            if (now && !before) rose = changes[i].first * v.timescale_ps;
            if (!now && before) fell = changes[i].first * v.timescale_ps, ++intervals;
        }
        CHECK(intervals == 1);
        CHECK(v.high(timer).intervals == 1);   // a one-bit wire: its changes are the scalars 0 and 1
        CHECK(rose < v.first_change_from_zero("plen.ap_start"));
        CHECK(fell > v.first_change_from_zero("plen.interrupt"));
        CHECK(fell - rose >= counted_cycles * cycle_ps);
        CHECK(fell - rose < (counted_cycles + 1000) * cycle_ps);
    }
}

TEST_CASE("In the VCD a DDR bank's open row is closed again by the all-bank refresh every tREFI", "[end_to_end][vcd]") {
    // -1 (all 32 bits set) is "no row open"; refresh k starts at k x 7800 ns (zcu102.yaml trefi_ns)
    const vcd_scratch scratch;
    (void)run("final.yaml", {}, scratch.vcd);
    const test::vcd v = test::read_vcd(scratch.vcd);
    const std::string closed(32, '1');
    const std::uint64_t trefi_ps = 7'800'000;
    bool opened = false;
    int refresh_closes = 0;
    for (const auto& [t, value] : v.changes.at(v.id("bank0_open_row"))) {
        if (value != closed) opened = true;
        else if (opened && (t * v.timescale_ps) % trefi_ps == 0) ++refresh_closes;
    }
    CHECK(opened);
    CHECK(refresh_closes >= 1);
}

TEST_CASE("In the VCD of a DDR-census run the best-match stage is busy and stalled for exactly its reported cycles", "[end_to_end][vcd]") {
    // Every candidate is an m_axi read; what arrives after the 64 cycles HLS scheduled stalls the
    // pipeline pixel by pixel. At 200 MHz a cycle is 5000 ps.
    const vcd_scratch scratch;
    const std::string& vcd = scratch.vcd;
    const system::frame_outputs out = run("final.yaml", {"plen_module.best_match.census_storage=ddr"}, vcd);
    const test::vcd v = test::read_vcd(vcd);
    const nlohmann::json& bm = out.report["stages"]["best_match"];
    const std::uint64_t cycle_ps = 5000;
    REQUIRE(bm["stall_cycles"].get<std::uint64_t>() > 0);
    CHECK(v.high("plen.best_match.stalled").total_ps == bm["stall_cycles"].get<std::uint64_t>() * cycle_ps);
    CHECK(v.high("plen.best_match.busy").total_ps == bm["busy_cycles"].get<std::uint64_t>() * cycle_ps);
}

TEST_CASE("In the VCD the census stage is stalled and blocked for its reported cycles, to half a cycle per wait", "[end_to_end][vcd]") {
    // Stalled: waiting for image reads from DDR, whose data arrives on DDR clock edges (0.9375 ns).
    // Blocked: waiting for room in the census buffer. The report counts each wait in whole PL
    // cycles (rounded).
    const vcd_scratch scratch;
    const std::string& vcd = scratch.vcd;
    const system::frame_outputs out = run("final.yaml", {}, vcd);
    const nlohmann::json& ct = out.report["stages"]["census"];
    const test::vcd v = test::read_vcd(vcd);
    for (const char* kind : {"stall", "blocked"}) {
        INFO(kind);
        const std::uint64_t reported = ct[std::string(kind) + "_cycles"].get<std::uint64_t>();
        REQUIRE(reported > 0);
        const test::vcd::high_time high = v.high(std::string("plen.census.") + (kind == std::string("stall") ? "stalled" : kind));
        CHECK(static_cast<double>(high.total_ps) ==
              Approx(static_cast<double>(reported * 5000)).margin(2500.0 * static_cast<double>(high.intervals)));
        CHECK(high.intervals > 1);
    }
}

TEST_CASE("A buffer set on the command line that cannot hold the targets' reach is an error naming the command line and the key", "[end_to_end]") {
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.best_match.buffer_slices=8",
                                         "plen_module.best_match.buffer_partition_slices_factor=8"}),
                      Catch::Matchers::StartsWith("<command line>: key 'plen_module.best_match.buffer_slices': 8 cannot hold"));
}

TEST_CASE("A buffer set in a design file that cannot hold the targets' reach is an error naming that file's line", "[end_to_end]") {
    // Table 3's Memory_Opt. row fixes the paper's C0 = 92 (line 19); 34.9 px lenses reach 138 slices.
    const RenderedScene r = render_scene(builtin_scene("rotated_noninteger"));
    const config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/08_memory_opt.yaml");
    CHECK_THROWS_WITH(system::run_frame(cfg, {r.raw, r.calibration, r.truth, {}}),
                      Catch::Matchers::Contains("08_memory_opt.yaml:19: key 'plen_module.best_match.buffer_slices': 92 cannot hold"));
}

TEST_CASE("A misspelt design key is an error naming it", "[end_to_end]") {
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.best_match.buffer_slice=96"}),
                      Catch::Matchers::StartsWith("<command line>: unknown key 'plen_module.best_match.buffer_slice' "));
}

TEST_CASE("A per-lens census buffer fetched in bursts equals the golden model and needs no per-candidate reads", "[end_to_end]") {
    const system::frame_outputs out = run("baseline.yaml", {"plen_module.best_match.census_storage=lens_buffer"});
    CHECK(out.golden_equal);
    // BS1bc: one burst per bounding row of each searched target micro-image, far fewer than the
    // 495120 single reads of the DDR variant (report.json transactions.best_match_stage of the pinned baseline above)
    CHECK(out.report["transactions"]["best_match_stage"].get<std::uint64_t>() < 100000);
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() < 34135408);   // the DDR baseline, pinned above
    // every word of every burst read back is the word the census stage wrote
    CHECK(out.report["depth"]["census_readback"]["words_checked"].get<std::uint64_t>() > 0);
    CHECK(out.report["depth"]["census_readback"]["words_differing"].get<std::uint64_t>() == 0);
}

namespace {
// The small scene's camera as the baseline design's kernels see it.
GoldenModel baseline_camera() {
    const system::frame_inputs in = small_scene();
    return GoldenModel(in.calibration, in.image.width, in.image.height,
                       plen::plen_design_from_config(config::Config::load(design("baseline.yaml"))).algorithm);
}

// A per-lens buffer with every target (worst-case trip counts): for each lens, the bounding box of
// the valid disc (clipped to the frame) of the lens itself and of each of its targets in the frame.
struct pixel_box {
    int x0, x1, y0, y1;
};
std::vector<std::vector<pixel_box>> buffered_boxes(const GoldenModel& camera) {
    const MlaGeometry& g = camera.geometry();
    auto box_of = [&](int lens, std::vector<pixel_box>& out) {
        const Vec2 c = g.lenses[static_cast<std::size_t>(lens)].centre_px;
        const pixel_box b{std::max(0, static_cast<int>(std::ceil(c.x - g.valid_radius_px))),
                          std::min(g.width - 1, static_cast<int>(std::floor(c.x + g.valid_radius_px))),
                          std::max(0, static_cast<int>(std::ceil(c.y - g.valid_radius_px))),
                          std::min(g.height - 1, static_cast<int>(std::floor(c.y + g.valid_radius_px)))};
        if (b.x0 <= b.x1 && b.y0 <= b.y1) out.push_back(b);
    };
    std::vector<std::vector<pixel_box>> boxes(g.lenses.size());
    for (std::size_t l = 0; l < g.lenses.size(); ++l) {
        box_of(static_cast<int>(l), boxes[l]);
        for (const TargetPlan& tp : camera.plan().targets) {
            const LatticeCoord at{g.lenses[l].lattice.a + tp.target.offset.a, g.lenses[l].lattice.b + tp.target.offset.b};
            if (const int t = g.lens_index(at); t >= 0) box_of(t, boxes[l]);
        }
    }
    return boxes;
}
}  // namespace

TEST_CASE("A per-lens census buffer bursts in the lens's own micro-image and every target's, a burst a row", "[end_to_end]") {
    // The baseline scans row by row: one burst per row of each box (the lens's own pixels' codes
    // and its targets').
    const system::frame_outputs out = run("baseline.yaml", {"plen_module.best_match.census_storage=lens_buffer",
                                                            "plen_module.worst_case_trip_counts=true"});
    std::uint64_t bursts = 0;
    for (const auto& lens : buffered_boxes(baseline_camera()))
        for (const pixel_box& b : lens) bursts += static_cast<std::uint64_t>(b.y1 - b.y0 + 1);
    CHECK(out.report["stages"]["best_match"]["transactions"].get<std::uint64_t>() == bursts);
}

TEST_CASE("A per-lens buffer's HLS-style estimate runs census, search and depth one after another, with the bursts", "[end_to_end]") {
    // Pre-processing and census stream (the slower plus the other's fill); the search starts once
    // the census has written the whole frame, and the depth stage once every lens is searched. Each
    // lens first bursts in its boxes' rows: 64 m_axi cycles, then a cycle for each 16-byte beat a
    // row of 4-byte words touches (the census scratch is 16 MiB aligned, so a row's first beat
    // follows from its offset in the frame), before its pixels' worst-case search.
    const system::frame_outputs out = run("baseline.yaml", {"plen_module.best_match.census_storage=lens_buffer",
                                                            "plen_module.worst_case_trip_counts=true"});
    const nlohmann::json& sch = out.report["schedule"];
    const GoldenModel camera = baseline_camera();
    const MlaGeometry& g = camera.geometry();
    const auto pixels = static_cast<std::uint64_t>(g.width) * static_cast<std::uint64_t>(g.height);
    auto latency = [&](const char* loop, std::uint64_t n) {   // a pipelined loop of n iterations: II (n - 1) + depth
        return (n - 1) * sch[loop]["ii"].get<std::uint64_t>() + sch[loop]["depth_cycles"].get<std::uint64_t>();
    };
    const std::uint64_t lens_grid = latency("lens_loop", g.lenses.size());
    const std::uint64_t pre = lens_grid + latency("pixel_classify_loop", pixels), census = latency("census_loop", pixels);
    const std::uint64_t streamed = pre >= census ? pre + sch["census_loop"]["depth_cycles"].get<std::uint64_t>()
                                                 : census + lens_grid + sch["pixel_classify_loop"]["depth_cycles"].get<std::uint64_t>();
    std::uint64_t bursts = 0;
    for (const auto& lens : buffered_boxes(camera)) {
        if (lens.empty()) continue;
        bursts += 64;
        for (const pixel_box& b : lens)
            for (int y = b.y0; y <= b.y1; ++y)
                bursts += axi::beats_touched((static_cast<std::uint64_t>(y) * g.width + b.x0) * 4, (b.x1 - b.x0 + 1) * 4ull, 16);
    }
    // Each lens's pixel loop, not flattened into the lens loop: +1 entry, +1 exit (facts §8).
    const std::uint64_t search = pixels * sch["worst_case_pixel_cycles"].get<std::uint64_t>() + bursts + 2 * g.lenses.size();
    const auto estimate = out.report["hls_estimate_cycles"].get<std::uint64_t>();
    CHECK(estimate == streamed + search + latency("depth_loop", pixels));
    // the worst-case run (the same trip counts through the modelled DDR) takes no less
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() >= estimate);
}

TEST_CASE("A per-lens search holds the frame's matches for the depth stage, which takes them when every lens is done", "[end_to_end]") {
    // The small scene's 160 x 128 matches of 9 bits (its plan's 18 targets or none in 5 bits, 16
    // candidates in 4): 184320 bits, at least 10 RAMB18 of 18 Kbit, where two slices need one.
    const system::frame_outputs out = run("baseline.yaml", {"plen_module.best_match.census_storage=lens_buffer"});
    CHECK(buffer_named(out.report, "match_channel")["bram18k"].get<int>() >= 10);
}

TEST_CASE("Bursts that start inside a beat (the per-lens buffer's rows) give AxLEN the beats they touch", "[end_to_end]") {
    // A bounding row of 15 codes of 4 B from byte 8 of a 16 B beat touches 5 beats, not 60 / 16 -> 4;
    // until 2026-12-20 the m_axi adapter said 4 and the HP port's checker flagged every such burst.
    const system::frame_outputs out = run("baseline.yaml", {"plen_module.best_match.census_storage=lens_buffer"});
    CHECK(out.report["transactions"]["protocol_violations"].get<std::uint64_t>() == 0);
    CHECK(out.report["transactions"]["first_protocol_violation"].get<std::string>().empty());
}

TEST_CASE("II = 0 in a design is an error naming the key", "[end_to_end][config]") {
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.best_match.target_loop.target_ii=0"}),
                      Catch::Matchers::Contains("plen_module.best_match.target_loop.target_ii") &&
                          Catch::Matchers::Contains("[1, 4096]"));
}

TEST_CASE("A partition factor that does not divide the buffer is an error naming where it was set and the key", "[end_to_end][config]") {
    // buffer_slices 92 with a slices factor of 23 (paper/08_memory_opt.yaml); 7 does not divide 92.
    // Both set by --set, so the origin is the command line (a file's would be file:line).
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.best_match.buffer_slices=92",
                                         "plen_module.best_match.buffer_partition_slices_factor=7"}),
                      Catch::Matchers::Equals("<command line>: key 'plen_module.best_match.buffer_partition_slices_factor': "
                                              "7 does not divide buffer_slices = 92"));
}

TEST_CASE("A C0 on the command line that the file's partition factor does not divide is an error naming the command line", "[end_to_end][config]") {
    // paper/08_memory_opt.yaml partitions the slices by 23 (line 21); 40 slices are not a multiple of it
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.best_match.buffer_slices=40"}),
                      Catch::Matchers::StartsWith("<command line>: key 'plen_module.best_match.buffer_slices': 40 is not a multiple") &&
                          Catch::Matchers::Contains("08_memory_opt.yaml:21"));
}

TEST_CASE("A C0 in the design file that an included file's partition factor does not divide is an error at the design's line", "[end_to_end][config]") {
    // the factor 23 comes from paper/08_memory_opt.yaml (through final.yaml); the user's file set C0
    const std::filesystem::path file =
        std::filesystem::temp_directory_path() / ("plensim_c0_" + std::to_string(::getpid()) + ".yaml");
    std::ofstream(file) << "include: " << design("final.yaml") << "\nplen_module:\n  best_match:\n    buffer_slices: 91\n";
    config::Config cfg = config::Config::load(file.string());
    const RenderedScene r = render_scene(builtin_scene("small"));
    CHECK_THROWS_WITH(system::run_frame(cfg, {r.raw, r.calibration, r.truth, {}}),
                      Catch::Matchers::StartsWith(file.string() + ":4: key 'plen_module.best_match.buffer_slices': 91 is not a multiple") &&
                          Catch::Matchers::Contains("08_memory_opt.yaml:21"));
    std::filesystem::remove(file);
}

TEST_CASE("The circular buffer's sizes do not matter when the census codes are not in it", "[end_to_end][config]") {
    // 40 slices are no multiple of the file's 23-slice banks, but a per-lens buffer has no such banks
    const system::frame_outputs out = run("final.yaml", {"plen_module.best_match.census_storage=lens_buffer",
                                                         "plen_module.best_match.buffer_slices=40"});
    CHECK(out.golden_equal);
}

TEST_CASE("Buffers that do not fit in the device's 1824 BRAM_18K are an error naming where their keys were changed: the command line", "[end_to_end][config]") {
    // 92 x 128 census codes in 92 x 64 banks: 5888 banks of 2 words, each bank 32 bits wide and so
    // two RAMB18 (a true-dual-port RAMB18 is at most 18 bits wide, model/platform/bram.h) = 11776,
    // beside the small scene's image line buffer 6, stripe buffer 2 and match channel 1 = 11785.
    // The factors set on the command line made it too large, not final.yaml's buffer_slices: auto.
    // (factors given on the command line, as a sweep's axis gives them, are not replaced by
    // final.yaml's fallback to `auto` banking: buffer_partition_fallback_auto yields to them)
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.best_match.buffer_partition_slices_factor=92",
                                         "plen_module.best_match.buffer_partition_positions_factor=64"}),
                      Catch::Matchers::StartsWith("<command line>: key 'plen_module.best_match.buffer_partition_positions_factor': "
                                                   "the design's buffers need 11785 BRAM_18K") &&
                          Catch::Matchers::Contains("the device has 1824"));
}

TEST_CASE("Buffers that do not fit with the design's own keys are an error naming the design file's line of the buffer", "[end_to_end][config]") {
    // r5_default at 128 x 12288 scanned by columns (the case below): no census-buffer key is set on
    // the command line, so the error names the design file's own buffer key, final.yaml:12
    // (buffer_slices: auto), rather than the banks that 08_memory_opt.yaml, which it includes, sets.
    CHECK_THROWS_WITH(run_scene("r5_default", {"plen_module.best_match.validity_lut_in_bram=false", "plen_module.scan_order=column_major"}, 128, 12288),
                      Catch::Matchers::Contains("/configs/designs/final.yaml:12: key 'plen_module.best_match.buffer_slices': the design's buffers need"));
}

TEST_CASE("A census buffer too large for the device is an error that says how its banks add up and what shrinks them", "[end_to_end][config]") {
    // 7 x 7 window: 48-bit codes, each with the 8-bit local lens label (kernels/census.h); a RAMB18
    // in true dual port is at most 18 bits wide, so ceil(56 / 18) = 4 per bank, and the final
    // design's 23 x 32 = 736 banks take 2944 of 1824.
    // (without final.yaml's fallback to `auto` banking, the next test)
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.algorithm.census_window=7", "plen_module.best_match.buffer_partition_fallback_auto=false"}),
                      Catch::Matchers::Contains("census_buffer 2944") && Catch::Matchers::Contains("the device has 1824") &&
                          Catch::Matchers::Contains("736 banks of") &&
                          Catch::Matchers::Contains("56-bit words (code and lens label) take 4 BRAM_18K each") &&
                          Catch::Matchers::Contains("buffer_partition_*_factor") && Catch::Matchers::Contains("census_window"));
}

TEST_CASE("The final design banks a census buffer its paper banks cannot hold as auto would, and says so", "[end_to_end][config]") {
    // The test above without --set: the 7 x 7 window's 56-bit words in the paper's 23 x 32 banks
    // need 2944 BRAM_18K of 1824, so final.yaml's buffer_partition_fallback_auto banks the buffer
    // as `auto` chooses; the depth map is the golden model's as ever
    const system::frame_outputs out = run("final.yaml", {"plen_module.algorithm.census_window=7"});
    CHECK(out.golden_equal);
    CHECK(out.report["bram18k"].get<unsigned>() <= 1824u);
    const nlohmann::json banks = out.report["census_buffer_partition"];
    CHECK((banks["slices_factor"] != 23 || banks["positions_factor"] != 32));
    bool noted = false;
    for (const auto& note : out.report["design_notes"])
        noted = noted || note.get<std::string>().find("final.yaml:18: key 'plen_module.best_match.buffer_partition_fallback_auto': the design's 23 "
                                                      "x 32 banks do not fit the device on this 160x128 frame; the census buffer is banked ") !=
                             std::string::npos;
    CHECK(noted);
}

TEST_CASE("A match channel too deep for the device is an error naming its depth, not a census-buffer fix", "[end_to_end][config]") {
    // The small scene: 4096 slices of 128 9-bit results (its plan's 18 targets or none in 5 bits, its
    // M = 16 candidates in 4) = 256 RAMB18 (2K x 9 each); the census buffer in one bank takes 18,
    // the image line buffer 6 and stripe buffer 2: 282 in all; a device of 100 RAMB36 = 200
    // BRAM_18K. The census buffer is not what is too large, so keeping the codes in DDR would be
    // the wrong advice.
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.channel_depth_slices=4096", "plen_module.best_match.buffer_partition_slices_factor=1",
                                         "plen_module.best_match.buffer_partition_positions_factor=1", "bram.ramb36_count=100"}),
                      Catch::Matchers::Contains("<command line>: key 'plen_module.channel_depth_slices': the design's buffers need 282 BRAM_18K (match_channel 256") &&
                          Catch::Matchers::Contains("the device has 200 (2 per RAMB36 of bram.ramb36_count at <command line>); the match "
                                                    "channel holds channel_depth_slices = 4096 slices of results (256 BRAM_18K): a "
                                                    "shallower channel shrinks it") &&
                          !Catch::Matchers::Contains("census_storage: ddr"));
}

TEST_CASE("buffer_slices: auto sizes C0 for a camera with 34.9 px lenses: 161 slices, 7 banks of 23, equal to the golden model", "[end_to_end]") {
    // rotated_noninteger: the targets reach 138 slices along the column scan (the error of the
    // paper's C0 = 92 says so); one slice more for the census stage to fill, 139, rounded up to
    // the 23-slice banks is 161, and the buffers still fit the device.
    const system::frame_outputs out = run_scene("rotated_noninteger");
    CHECK(out.report["census_buffer_slices"].get<int>() == 161);
    CHECK(out.golden_equal);
}

TEST_CASE("buffer_slices: auto with C0 one slice beyond the reach is faster than C0 equal to the reach", "[end_to_end]") {
    // The small scene's targets reach 69 slices: auto gives 92 (the test above); C0 = 69 given
    // fits too, but its census stage must wait for the search to leave the oldest slice.
    const system::frame_outputs tight = run("final.yaml", {"plen_module.best_match.buffer_slices=69"});
    CHECK(tight.report["execution_cycles"].get<std::uint64_t>() > 406521);
    CHECK(tight.golden_equal);
}

TEST_CASE("final.yaml's auto choices keep the paper's on the R5-like camera: C0 = 92, the validity LUT in BRAM", "[end_to_end]") {
    const system::frame_outputs out = run_scene(kDefaultSceneName);
    CHECK(out.report["census_buffer_slices"].get<int>() == 92);
    CHECK(out.report["validity_lut"] == "bram");
    CHECK(out.report["bram18k"].get<int>() == 1647);   // as the Memory_Opt. row (test_paper_rows.cpp)
}

TEST_CASE("validity_lut_in_bram: auto leaves a 1024 x 1024 frame's LUT out of BRAM, and the frame runs equal to the golden model", "[end_to_end]") {
    // With the LUT in BRAM the buffers would need 2264 BRAM_18K of the device's 1824 (the error test
    // below). Without it the reference pixel's label comes with its code from the census buffer,
    // whose 736 banks of 4 x 32 words of 24 + 12 bits (up to ~2600 lenses) take 2 RAMB18 each: 1472,
    // plus the image stripe's 16 (32 columns x 1024 rows of 8 bits, 2K x 9 each), the line
    // buffer's 6 x 1 and the match channel's 2 (2 slices x 1024 results of 10 bits, 1K x 18 each).
    const system::frame_outputs out = run_scene("r5_default", {}, 1024, 1024);
    CHECK(out.report["validity_lut"] == "with_census_codes");
    CHECK(out.report["bram18k"].get<int>() == 1496);
    CHECK(out.golden_equal);
}

TEST_CASE("A C0 below the targets' reach is an error naming the smallest C0 that fits the banks", "[end_to_end][config]") {
    // rotated_noninteger needs 138 slices; the next multiple of 23 is 138 itself
    CHECK_THROWS_WITH(run_scene("rotated_noninteger", {"plen_module.best_match.buffer_slices=92"}),
                      Catch::Matchers::Contains("cannot hold the 138 slices") && Catch::Matchers::Contains("at least 138") &&
                          Catch::Matchers::Contains("buffer_slices: auto"));
}

TEST_CASE("A slice length the positions factor does not divide rounds the banks up: 250 px columns in 32-row banks", "[end_to_end]") {
    // 400 x 250 frame, column scan: each of the 23 x 32 = 736 banks holds ceil(C0 / 23) x
    // ceil(250 / 32) = ceil(C0 / 23) x 8 words of 24 bits; in true dual port a RAMB18 is at most
    // 18 bits wide (1K x 18), so 2 RAMB18 per bank, as at 512 x 512.
    const system::frame_outputs out = run_scene("small", {}, 400, 250);
    CHECK(out.golden_equal);
    const nlohmann::json& b = buffer_named(out.report, "census_buffer");
    CHECK(b["banks"].get<int>() == 736);
    CHECK(b["bram18k"].get<int>() == 1472);
}

TEST_CASE("validity_lut_in_bram other than true, false or auto is an error naming the key", "[end_to_end][config]") {
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.best_match.validity_lut_in_bram=sometimes"}),
                      Catch::Matchers::Contains("plen_module.best_match.validity_lut_in_bram") &&
                          Catch::Matchers::Contains("'auto'"));
}

TEST_CASE("An unroll factor on a frame-wide loop, which the model streams one pixel at a time, is refused, not ignored", "[end_to_end][config]") {
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.depth.pixel_loop.unroll_factor=4"}),
                      Catch::Matchers::Contains("key 'plen_module.depth.pixel_loop.unroll_factor': only the best-match loops") &&
                          Catch::Matchers::Contains("got '4'"));
}

TEST_CASE("An HP port listed twice for the image is an error: it is still one port", "[end_to_end][config]") {
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.memory.image_hp_ports=[0, 0]"}),
                      Catch::Matchers::Contains("key 'plen_module.memory.image_hp_ports': HP0 is listed twice"));
}

TEST_CASE("buffer_slices other than a number or auto is an error naming the key", "[end_to_end][config]") {
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.best_match.buffer_slices=autox"}),
                      Catch::Matchers::Contains("plen_module.best_match.buffer_slices") && Catch::Matchers::Contains("'auto'"));
}

TEST_CASE("buffer_slices given as a list is an error naming the key and what it got", "[end_to_end][config]") {
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.best_match.buffer_slices=[1, 2]"}),
                      Catch::Matchers::Contains("key 'plen_module.best_match.buffer_slices': expected an integer from 1 to 65536 or "
                                                "'auto', got a list, a mapping or nothing"));
}

TEST_CASE("buffer_slices with a leading zero is refused with the octal reason, as other integer keys are", "[end_to_end][config]") {
    // 096 is not octal at all and 092 would not be 92 to YAML: the reader's own reason is kept
    CHECK_THROWS_WITH(run("final.yaml", {"plen_module.best_match.buffer_slices=096"}),
                      Catch::Matchers::Contains("key 'plen_module.best_match.buffer_slices'") &&
                          Catch::Matchers::Contains("without a leading zero (YAML would read it as octal), got '096'"));
}

TEST_CASE("A census buffer too large on its own is not blamed on the validity LUT", "[end_to_end][config]") {
    // The R5 frame with census_window 7: 48-bit codes + the 8-bit label = 56-bit words, 4 BRAM_18K per
    // bank x 736 banks = 2944, over the device's 1824 even with the LUT's 160 moved out, so the LUT
    // hint would mislead
    try {
        run_scene("r5_default", {"plen_module.algorithm.census_window=7", "plen_module.best_match.validity_lut_in_bram=true", "plen_module.best_match.buffer_partition_fallback_auto=false"});
        FAIL("the design was accepted");
    } catch (const plensim::InputError& e) {
        const std::string what = e.what();
        CHECK(what.find("census_buffer 2944, validity_lut 160") != std::string::npos);
        CHECK(what.find("validity_lut_in_bram: false") == std::string::npos);
        CHECK(what.find("fewer banks (buffer_partition_*_factor, or auto to choose them) or a narrower code (census_window)") != std::string::npos);
    }
}

TEST_CASE("A frame whose census buffer cannot fit however it is banked is told to keep the codes in DDR", "[end_to_end][config]") {
    // r5_default at 128 x 12288 (column-major scan: a slice is a column): C0 = 92 columns of 12288
    // rows of 32-bit words = 36.2 Mbit, at least 1963 BRAM_18K packed, over the device's 1824
    // (`scan_order: auto` would scan its 128-px rows instead: tests/model/plen/test_auto_scan_order.cpp)
    try {
        run_scene("r5_default", {"plen_module.best_match.validity_lut_in_bram=false", "plen_module.scan_order=column_major"}, 128, 12288);
        FAIL("the design was accepted");
    } catch (const plensim::InputError& e) {
        const std::string what = e.what();
        CHECK(what.find("however they are banked: keep the codes in DDR (plen_module.best_match.census_storage: ddr) for this frame, "
                        "or scan along its shorter side (plen_module.scan_order: row_major, slices of 128 px; auto takes it when it fits)") !=
              std::string::npos);
    }
}

TEST_CASE("Under a column scan of column blocks the depth map is written column by column, one write per slice", "[end_to_end]") {
    // The small scene is 160 x 128: 160 columns of 128 x 4 bytes, each one contiguous run, so no
    // stripe of results waits on chip for its last column; the map read back equals the golden one
    const system::frame_outputs out = run("final.yaml");
    CHECK(out.report["stages"]["depth_evaluation"]["transactions"].get<int>() == 160);
    CHECK(out.golden_equal);
}

TEST_CASE("A frame too large for the final design's validity LUT is an error that names the LUT and the fix", "[end_to_end][config]") {
    // The R5-like scene at 1024 x 1024: 4x the LUT entries of 12 bits (up to ~2600 lenses) = 768
    // BRAM_18K beside the census buffer's 1472; the final design was sized for 512 x 512.
    CHECK_THROWS_WITH(run_scene("r5_default", {"plen_module.best_match.validity_lut_in_bram=true", "plen_module.best_match.buffer_partition_fallback_auto=false"}, 1024, 1024),
                      Catch::Matchers::Contains("validity_lut ") && Catch::Matchers::Contains("validity_lut_in_bram: false"));
}

TEST_CASE("A frame whose buffers do not fit in the PS DDR is an input error naming the frame, the DDR's size and the geometry key set", "[end_to_end][config]") {
    // 2^10 rows x 2^10 columns x 8 bytes x 16 banks = 128 MiB of DDR; the small scene's (160 x 128)
    // census scratch starts at 0x12000000 and ends at 0x12000000 + 20480 x 4 = 302071808.
    CHECK_THROWS_WITH(run_scene("small", {"ddr4_controller.row_bits=10"}),
                      Catch::Matchers::StartsWith("<command line>: key 'ddr4_controller.row_bits': ") &&
                          Catch::Matchers::Contains("the 160x128 frame's buffers") && Catch::Matchers::Contains("end at byte 302071808") &&
                          Catch::Matchers::Contains("which has 134217728 bytes"));
}

TEST_CASE("A design whose data path needs more DSP48E2 than the device has is refused with the count and the count's key", "[end_to_end]") {
    CHECK_THROWS_WITH(run_scene("small", {"dsp.dsp48e2_count=20"}),
                      Catch::Matchers::Contains("needs 32 DSP48E2") &&
                          Catch::Matchers::Contains("the device has 20 (dsp.dsp48e2_count at <command line>)"));
}

TEST_CASE("A completely partitioned census buffer is registers: its bits count as flip-flops, not BRAM_18K", "[end_to_end]") {
    // The small scene (160 x 128, column-major, 128 positions a slice) with C0 = 70 (`auto`: the
    // targets' reach of 69 and a slice for the census stage to fill): 70 x 128 words x (24-bit
    // code + 8-bit label) = 286720 flip-flops, no BRAM_18K.
    const system::frame_outputs out = run_scene("small", {"plen_module.best_match.buffer_partition=complete"});
    CHECK(out.golden_equal);
    CHECK(out.report["buffer_register_bits"] == 286720);
    CHECK(out.report["ff_available"] == 548160);   // fabric.ff_count: the XCZU9EG's CLB flip-flops (facts §1)
    const nlohmann::json& b = buffer_named(out.report, "census_buffer");
    CHECK(b["bram18k"] == 0);
    CHECK(b["register_bits"] == 286720);
    CHECK(out.report["census_buffer_partition"]["type"] == "complete");
}

TEST_CASE("A completely partitioned census buffer with exactly as many bits as the device has flip-flops fits", "[end_to_end]") {
    // 282624 flip-flops: too few for the 70 slices of the test above, so `auto` keeps C0 at the
    // reach, 69 x 128 words x 32 bits = 282624
    const system::frame_outputs out =
        run_scene("small", {"plen_module.best_match.buffer_partition=complete", "fabric.ff_count=282624"});
    CHECK(out.report["buffer_register_bits"] == out.report["ff_available"]);
}

TEST_CASE("A completely partitioned census buffer with more bits than the device has flip-flops is refused", "[end_to_end]") {
    // The 69-slice buffer of the test above on a device of one flip-flop fewer (before: 0 BRAM_18K, and any size passed)
    CHECK_THROWS_WITH(run_scene("small", {"plen_module.best_match.buffer_partition=complete", "fabric.ff_count=282623"}),
                      Catch::Matchers::Contains("<command line>: key 'plen_module.best_match.buffer_partition': the design's completely partitioned buffers need 282624 flip-flops as registers "
                                                "(census_buffer 8832 words x 32 bits), the device has 282623 (fabric.ff_count at <command line>)"));
}

TEST_CASE("The protocol checkers on the HP ports and on HPM0 see no violation in a frame", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml");
    CHECK(out.report["transactions"]["protocol_violations"].get<std::uint64_t>() == 0);
    CHECK(out.report["transactions"]["apu_register_accesses"].get<std::uint64_t>() > 10);
}

TEST_CASE("After the frame the APU reads the validity lookup table through the AXI BRAM controller", "[end_to_end]") {
    const system::frame_outputs out = run("final.yaml");
    // The word holding the centre pixel of lens (0, 0), as pre-processing (BS2pp) wrote it.
    CHECK(out.report["apu_result_read"]["buffer"] == "validity_lut");
    CHECK(out.report["apu_result_read"]["compared"] == true);
    CHECK(out.report["apu_result_read"]["equal"].get<bool>());
    // Entries are lens + 1 (0 = invalid); the small scene has fewer than 255 lenses, so one byte each:
    // the 4-byte-aligned word holds that pixel and its neighbours in the row, from the golden geometry.
    const RenderedScene r = render_scene(builtin_scene("small"));
    const LensLattice lattice(r.calibration, r.raw.width, r.raw.height);
    const MlaGeometry g = compute_mla_geometry(lattice, r.calibration, r.raw.width, r.raw.height);
    REQUIRE(g.lenses.size() < 200);
    const int cx = static_cast<int>(std::lround(lattice.origin_px().x)), cy = static_cast<int>(std::lround(lattice.origin_px().y));
    const int first = (cy * g.width + cx) / 4 * 4;
    std::uint32_t expected = 0;
    for (int e = 0; e < 4; ++e) {
        const auto p = static_cast<std::size_t>(first + e);
        expected |= (g.valid.data[p] ? static_cast<std::uint32_t>(g.lens_of_pixel.data[p]) + 1 : 0u) << (8 * e);
    }
    CHECK(expected != 0u);   // the centre of a lens is valid
    CHECK(out.report["apu_result_read"]["word"].get<std::uint32_t>() == expected);
}

TEST_CASE("Without the validity LUT in BRAM the APU's read of the match channel is reported as not compared", "[end_to_end]") {
    // The match channel is modelled for its timing and capacity, not its contents: before
    // 2026-12-25 the word (0) was compared with an expected 0 and reported equal whatever it held.
    const system::frame_outputs out = run("final.yaml", {"plen_module.best_match.validity_lut_in_bram=false"});
    const nlohmann::json& read = out.report["apu_result_read"];
    CHECK(read["buffer"] == "match_channel");
    CHECK(read["compared"] == false);
    CHECK_FALSE(read.contains("equal"));
    CHECK_FALSE(read.contains("expected"));
}

TEST_CASE("The census buffer's port utilisation counts the accesses of every target an iteration searches", "[end_to_end]") {
    // Two targets side by side in the pipelined target loop of the final design on the small scene:
    // 2 x 16 candidates an iteration over 736 banks of 2 ports, in the loop's II cycles.
    const system::frame_outputs out = run_scene("small", {"plen_module.best_match.target_loop.unroll_factor=2"});
    CHECK(out.golden_equal);
    const auto ii = out.report["schedule"]["target_loop"]["ii"].get<int>();
    CHECK(out.report["census_buffer_port_utilisation"].get<double>() == Approx(2.0 * 16 / (2.0 * 736 * ii)));
}

TEST_CASE("The census buffer's port utilisation counts the platform's ports a bank: single-port banks halve what II 2 then takes", "[end_to_end]") {
    // The small scene: 16 candidates a target in 23 x 32 = 736 banks. bram.port_count = 1 makes two
    // candidates in one bank a 2-cycle iteration (II 2), so 16 accesses / (1 port x 736 banks x 2
    // cycles) = 1/92; with 2 ports a bank (the same II) it would read 1/184.
    const system::frame_outputs out = run_scene("small", {"bram.port_count=1"});
    CHECK(out.golden_equal);
    CHECK(out.report["schedule"]["candidates_per_target"] == 16);
    CHECK(out.report["schedule"]["target_loop"]["ii"] == 2);
    CHECK(out.report["census_buffer_port_utilisation"].get<double>() == Approx(16.0 / (1 * 736 * 2)));
}

namespace {
// The final design reading its image a byte at a time (stored row by row, scanned by columns) through
// HP0 alone, with one outstanding read and one outstanding write: at most two requests are ever in
// the DDR controller, so its queue depth cannot change the frame. Until 2026-12-25 it did (671628
// cycles with 8 entries, 606041 with 32, 505504 with 128): the depth stage booked a slice's 128
// strided writes, 10 us of them, in one call, each write holding a queue entry from its future
// arrival, and the image reads that came earlier in simulated time found every entry taken. The
// posting masters now wait for a free outstanding slot before each burst (docs/timing-model.md §6
// item 1), the depth stage's writes in a thread of their own while the stage computes the next
// slice. Pinned measured figure, small scene.
constexpr std::uint64_t kOneOutstandingCycles = 515788;
const std::vector<std::string> kOneOutstandingByteReads = {
    "plen_module.memory.image_layout=row_major", "plen_module.scan_order=column_major",
    "plen_module.best_match.target_loop.unroll_factor=18", "plen_module.memory.max_outstanding=1",
    "plen_module.memory.image_hp_ports=[0]"};

std::vector<std::string> with_ddr_queue(std::vector<std::string> overrides, int entries) {
    overrides.push_back("ddr4_controller.queue_depth_entries=" + std::to_string(entries));
    return overrides;
}
}  // namespace

TEST_CASE("One outstanding read and write per port: a DDR queue of 8 entries gives the pinned frame", "[end_to_end][ddr]") {
    const system::frame_outputs out = run("final.yaml", with_ddr_queue(kOneOutstandingByteReads, 8));
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == kOneOutstandingCycles);
}

TEST_CASE("One outstanding read and write per port: a DDR queue of 128 entries gives the same frame as 8", "[end_to_end][ddr]") {
    const system::frame_outputs out = run("final.yaml", with_ddr_queue(kOneOutstandingByteReads, 128));
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == kOneOutstandingCycles);
}

TEST_CASE("Writes slower than the depth loop: the stage computes a slice while the last one's writes go out", "[end_to_end][ddr]") {
    // The same design: each column's 128 depths are 4-byte writes 640 bytes apart (one a pixel, the
    // small scene's 160 x 128), one in flight at a time, each a round trip of over 7.6 PL cycles
    // (AFI 2 + 3, CWL 14 tCK = 2.6), against the depth loop's II of 1. The stage hands a slice to
    // the adapter and computes the next meanwhile; it stalls only for the rest: 153578 cycles,
    // pinned measured (353336 while it waited for each slice's writes before its next slice).
    const system::frame_outputs out = run("final.yaml", kOneOutstandingByteReads);
    const nlohmann::json& depth = out.report["stages"]["depth_evaluation"];
    CHECK(depth["transactions"].get<std::uint64_t>() == 160u * 128u);
    CHECK(depth["stall_cycles"].get<std::uint64_t>() == 153578);
}

TEST_CASE("Census codes to DDR one beat at a time: the census loop computes a slice while the last one's codes go out", "[end_to_end][ddr]") {
    // Table 3 row 6 (codes in DDR) on the small scene with 1-beat bursts and one write in flight: a
    // slice's codes are one 16-byte write after the other, slower than the census loop's slice. The
    // stage hands a slice to the adapter's write side and computes the next meanwhile, so it stalls
    // only for the rest: 236339 cycles, pinned measured (324654 while it waited for each slice's
    // writes before its next slice; the frame 13169014 -> 13161214 cycles).
    const system::frame_outputs out = run("../paper/06_combination.yaml", {"plen_module.memory.max_outstanding=1",
                                                                          "plen_module.memory.max_burst_beats=1"});
    CHECK(out.report["stages"]["census"]["stall_cycles"].get<std::uint64_t>() == 236339);
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == 13161214);
}

namespace {
// Table 3 row 6 (Combination) on the small scene with HLS scheduling each m_axi read's use in the
// request's own cycle (hls.maxi_latency_cycles 0): every read waits its whole round trip, one after
// the other. The best-match stage's stall cycles, pinned by the first test below (8398440 until the
// reads went out after the target loop's entry cycle, 8399398 until the pixel loop's entry and exit
// were charged on each slice, both 2026-12-25: a cycle of compute before a late read is a cycle less of its stall).
constexpr std::uint64_t kSerialReadStallCycles = 8399143;
}  // namespace

TEST_CASE("With no m_axi latency scheduled every census read stalls the search for its round trip: pinned", "[end_to_end][pinned]") {
    const system::frame_outputs out = run("../paper/06_combination.yaml", {"hls.maxi_latency_cycles=0"});
    CHECK(out.report["stages"]["best_match"]["stall_cycles"].get<std::uint64_t>() == kSerialReadStallCycles);
}

TEST_CASE("A read the pipeline issued before a late read's use is not moved by that stall", "[end_to_end]") {
    // HLS scheduling uses 4 cycles after their requests: the in-order pipeline stalls where late
    // data are used, so the reads of the 4 cycles before that were already sent, and their round
    // trips overlap the stall. The search then waits well under half of what it waits when every
    // read's round trip is its own (above). Moving every read by all the stalls before it, as if
    // each had waited for the one before, the model read about 6.33 M stall cycles (0.75 of it).
    const system::frame_outputs out = run("../paper/06_combination.yaml", {"hls.maxi_latency_cycles=4"});
    CHECK(out.report["stages"]["best_match"]["stall_cycles"].get<std::uint64_t>() < kSerialReadStallCycles / 2);
    CHECK(out.golden_equal);
}

TEST_CASE("A frame loop that is not pipelined is not flattened: each slice pays the inner loop's entry and exit", "[end_to_end]") {
    // facts §8: a nest whose inner loop is not pipelined is not flattened, +1 entry and +1 exit per
    // outer iteration. The final design scans the small scene's 160 columns of 128 pixels; its
    // depth loop, not pipelined, takes 160 x (128 x depth + 2) cycles busy.
    const system::frame_outputs out = run("final.yaml", {"plen_module.depth.pixel_loop.pipelined=false"});
    CHECK(out.golden_equal);
    const auto depth = out.report["schedule"]["depth_loop"]["depth_cycles"].get<std::uint64_t>();
    CHECK(out.report["stages"]["depth_evaluation"]["busy_cycles"].get<std::uint64_t>() == 160 * (128 * depth + 2));
}
