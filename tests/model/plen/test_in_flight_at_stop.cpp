// What an exiting, overlapped target loop does with the targets it started before a stop was known
// (plen_module.best_match.in_flight_targets_at_stop, model/plen/plen_design.h): flushed at the
// stopping target's flag, or drained as HLS runs every started iteration of a pipelined loop to
// its end. Each test case elaborates its own system (one per process).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "kernels/golden.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"
#include "model/config/config.h"
#include "model/system/plen_system.h"

using namespace plensim;

namespace {

// The final design on the small scene with the loop leaving at the stop (the embedded design
// predicates instead): census codes in BRAM, target loop at II 1 and depth 4, so
// ceil(4 / 1) - 1 = 3 targets have started when the stopping target's flag is known.
const std::vector<std::string> kExitingFinalDesign = {"plen_module.best_match.early_termination=exit"};

// Measured with the flushed loop (the first test below pins it): best-match busy cycles (217972
// until the pixel loop's entry and exit on each of the 160 column slices were charged, 2026-12-25).
constexpr std::uint64_t kFlushedBusyCycles = 218292;

struct small_run {
    RenderedScene scene = render_scene(builtin_scene("small"));
    system::frame_outputs out;
    explicit small_run(const std::string& in_flight, const std::string& design = "designs/final.yaml",
                       const std::vector<std::string>& overrides = kExitingFinalDesign) {
        config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/" + design);
        for (const std::string& o : overrides) cfg.set_assignment(o);
        cfg.set_assignment("plen_module.best_match.in_flight_targets_at_stop=" + in_flight);
        out = system::run_frame(cfg, {scene.raw, scene.calibration, scene.truth, {{"scene", "small"}}});
    }
    // The targets the golden model's searches visit, and with `in_flight` more past each stop
    // (within the plan's targets): the target-loop iterations the stage should run.
    std::uint64_t golden_iterations(std::uint64_t in_flight) const {
        const GoldenResult g = run_golden_model(scene.raw, scene.calibration, AlgorithmParams{});
        const auto plan = out.report["schedule"]["plan_targets"].get<std::uint64_t>();
        std::uint64_t total = 0;
        for (const PixelWork& w : g.matches.work.data) {
            if (w.stop == StopReason::invalid_pixel) continue;
            const std::uint64_t extra = w.stop == StopReason::no_match_at_shorter ? in_flight : 0;
            total += std::min<std::uint64_t>(plan, w.targets_visited + extra);
        }
        return total;
    }
};

}  // namespace

TEST_CASE("A flushed target loop on chip runs the targets up to the stop and no more", "[end_to_end][in_flight]") {
    const small_run r("flushed");
    const nlohmann::json& bm = r.out.report["stages"]["best_match"];
    CHECK(bm["iterations"].get<std::uint64_t>() == r.golden_iterations(0));
    CHECK(bm["busy_cycles"].get<std::uint64_t>() == kFlushedBusyCycles);
    // On chip nothing is read past the stop, so nothing is in flight to report.
    CHECK_FALSE(r.out.report["schedule"]["target_loop"].contains("targets_in_flight_at_stop"));
    CHECK(r.out.golden_equal);
}

TEST_CASE("A drained target loop runs the 3 targets in flight past each stop, a cycle each at II 1", "[end_to_end][in_flight]") {
    const small_run r("drained");
    const nlohmann::json& loop = r.out.report["schedule"]["target_loop"];
    REQUIRE(loop["ii"].get<int>() == 1);
    REQUIRE(loop["depth_cycles"].get<int>() == 4);
    CHECK(loop["targets_in_flight_at_stop"].get<int>() == 3);
    CHECK(loop["in_flight_targets_at_stop"] == "drained");
    const nlohmann::json& bm = r.out.report["stages"]["best_match"];
    const std::uint64_t iterations = r.golden_iterations(3);
    CHECK(bm["iterations"].get<std::uint64_t>() == iterations);
    // Each further iteration costs the II (latency = depth + II (trips - 1)), nothing else changes.
    CHECK(bm["busy_cycles"].get<std::uint64_t>() == kFlushedBusyCycles + (iterations - r.golden_iterations(0)));
    CHECK(r.out.golden_equal);   // the targets past the stop are not compared
}

TEST_CASE("A drained target loop over DDR reads every code of the targets in flight past a stop", "[end_to_end][in_flight]") {
    // Table 3 row 6 on the small scene: M = 16 reads a target, depth 64 + 15 + 4 = 83, II 16, so
    // ceil(83 / 16) - 1 = 5 targets have started at a stop (the flushed loop issues 67 of their reads
    // at most; test_end_to_end.cpp). Drained, each runs whole: one m_axi read per candidate inside.
    const small_run r("drained", "paper/06_combination.yaml", {});
    const nlohmann::json& loop = r.out.report["schedule"]["target_loop"];
    REQUIRE(loop["ii"].get<int>() == 16);
    REQUIRE(loop["targets_in_flight_at_stop"].get<int>() == 5);
    const nlohmann::json& bm = r.out.report["stages"]["best_match"];
    CHECK(bm["iterations"].get<std::uint64_t>() == r.golden_iterations(5));
    const auto stops = r.out.report["depth"]["work"]["stop_reasons"]["no_match_at_shorter"].get<std::uint64_t>();
    // The flushed loop's reads (measured 2026-12-24, the same run without the key) and, drained, the
    // fifth target's other 13 slots (80 - 67) at most per stop, those of candidates inside it.
    constexpr std::uint64_t kFlushedReads = 731236;
    const auto reads = bm["transactions"].get<std::uint64_t>();
    CHECK(reads > kFlushedReads);
    CHECK(reads - kFlushedReads <= stops * 13);
    CHECK(r.out.golden_equal);
}

// Table 3 row 6 on the small scene, flushed (the row's own setting): the best-match stage's stall
// cycles, waiting for census data later than HLS scheduled them. Pinned by the first test below.
constexpr std::uint64_t kFlushedDdrStallCycles = 84966;   // 85221 before the pixel loop's entry and exit (2026-12-25)

TEST_CASE("A flushed target loop over DDR waits only for the data of the targets it compares: pinned stall", "[end_to_end][in_flight][pinned]") {
    const small_run r("flushed", "paper/06_combination.yaml", {});
    CHECK(r.out.report["stages"]["best_match"]["stall_cycles"].get<std::uint64_t>() == kFlushedDdrStallCycles);
}

TEST_CASE("A drained target loop over DDR also waits for the data of the targets it drains", "[end_to_end][in_flight]") {
    // Drained, the loop issues the flushed loop's reads in the same cycles and more, and its
    // pipeline uses the data of every one of them: it stalls at least as long. (Counting only the
    // compared targets' data, it read about 65 k stall cycles, fewer than the flushed loop's.)
    const small_run r("drained", "paper/06_combination.yaml", {});
    CHECK(r.out.report["stages"]["best_match"]["stall_cycles"].get<std::uint64_t>() > kFlushedDdrStallCycles);
    CHECK(r.out.golden_equal);
}
