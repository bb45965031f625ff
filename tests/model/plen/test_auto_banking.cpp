// `buffer_partition_slices_factor: auto` / `buffer_partition_positions_factor: auto`: the census
// buffer's banks chosen for the camera and frame (model/plen/frame_context.cpp, best_banking).
// The elaboration alone decides them, so most cases describe the design without simulating.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "kernels/scenes.h"
#include "kernels/synth_camera.h"
#include "model/config/config.h"
#include "model/system/plen_system.h"

using namespace plensim;

namespace {

const std::string kSlicesAuto = "plen_module.best_match.buffer_partition_slices_factor=auto";
const std::string kPositionsAuto = "plen_module.best_match.buffer_partition_positions_factor=auto";

config::Config design(const std::string& file, const std::vector<std::string>& overrides) {
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/" + file);
    for (const std::string& o : overrides) cfg.set_assignment(o);
    return cfg;
}

system::frame_inputs r5_scene() {
    const RenderedScene r = render_scene(builtin_scene(kDefaultSceneName));
    return {r.raw, r.calibration, r.truth, {{"scene", kDefaultSceneName}}};
}

// The final design on the embedded R5-like 512 x 512 scene, described without simulating.
nlohmann::json describe(const std::vector<std::string>& overrides, const std::string& file = "designs/final.yaml") {
    return system::describe_design(design(file, overrides), r5_scene());
}

int census_buffer_bram18k(const nlohmann::json& r) {
    for (const auto& b : r["bram_buffers"])
        if (b["name"] == "census_buffer") return b["bram18k"].get<int>();
    FAIL("no census buffer");
    return 0;
}

}  // namespace

TEST_CASE("auto banks the R5 census buffer 11 x 12 at C0 = 88: II 1 as the paper's 23 x 32, 439 BRAM_18K instead of 1647", "[auto_banking]") {
    // A target's 22 candidates on true-dual-port banks need at least 11 banks for II 1. 11 x 12 =
    // 132 banks of (88 / 11) x ceil(512 / 12) = 8 x 43 = 344 words of 24 + 8 bits; in true dual
    // port a RAMB18 is at most 18 bits wide, so 2 each: 264. The other buffers as in the paper's
    // banking: validity LUT 160, image stripe 8, line buffer 6, match channel 1 -> 439.
    const nlohmann::json r = describe({kSlicesAuto, kPositionsAuto});
    CHECK(r["census_buffer_partition"]["slices_factor"].get<int>() == 11);
    CHECK(r["census_buffer_partition"]["positions_factor"].get<int>() == 12);
    CHECK(r["census_buffer_slices"].get<int>() == 88);
    CHECK(census_buffer_bram18k(r) == 264);
    CHECK(r["bram18k"].get<int>() == 439);
    CHECK(r["validity_lut"] == "bram");
    CHECK(r["schedule"]["target_loop"]["ii"].get<int>() == 1);
    CHECK(r["hls_estimate_cycles"] == describe({})["hls_estimate_cycles"]);   // the same schedule as 23 x 32
}

TEST_CASE("auto with a given C0 chooses a slices factor that divides it", "[auto_banking]") {
    // The Memory_Opt. row fixes C0 = 92 = 2 x 2 x 23: of its divisors 23 gives II 1.
    const nlohmann::json r = describe({kSlicesAuto, kPositionsAuto}, "paper/08_memory_opt.yaml");
    CHECK(r["census_buffer_slices"].get<int>() == 92);
    CHECK(92 % r["census_buffer_partition"]["slices_factor"].get<int>() == 0);
    CHECK(r["schedule"]["target_loop"]["ii"].get<int>() == 1);
    CHECK(r["bram18k"].get<int>() < 1647);
}

TEST_CASE("auto on one factor keeps the other as given", "[auto_banking]") {
    const nlohmann::json r = describe({kPositionsAuto});   // slices factor 23 from the design
    CHECK(r["census_buffer_partition"]["slices_factor"].get<int>() == 23);
    CHECK(r["census_buffer_slices"].get<int>() == 92);
    CHECK(r["schedule"]["target_loop"]["ii"].get<int>() == 1);
    CHECK(r["census_buffer_partition"]["positions_factor"].get<int>() <= 32);
}

TEST_CASE("auto takes the validity LUT out of BRAM before it slows the search: 279 BRAM_18K on a 400 BRAM_18K device", "[auto_banking]") {
    // 200 RAMB36 = 400 BRAM_18K: the 11 x 12 banking with the LUT (439) does not fit, without it
    // (439 - 160 = 279) it does, at the same II 1; keeping the LUT would need a slower banking.
    const nlohmann::json r = describe({kSlicesAuto, kPositionsAuto, "bram.ramb36_count=200"});
    CHECK(r["validity_lut"] == "with_census_codes");
    CHECK(r["census_buffer_partition"]["slices_factor"].get<int>() == 11);
    CHECK(r["census_buffer_partition"]["positions_factor"].get<int>() == 12);
    CHECK(r["bram18k"].get<int>() == 279);
    CHECK(r["schedule"]["target_loop"]["ii"].get<int>() == 1);
}

TEST_CASE("auto takes the fastest banking that fits when no II-1 banking does: 6 x 8 at II 2 on a 220 BRAM_18K device", "[auto_banking]") {
    // 110 RAMB36 = 220 BRAM_18K: even without the LUT the II-1 banking needs 279. 6 x 8 = 48 banks
    // of (84 / 6) x (512 / 8) = 14 x 64 = 896 words, 2 RAMB18 each: 96, + stripe 8 + line buffer 6
    // + match channel 1 = 111; three of a target's candidates share a bank, so II 2.
    const nlohmann::json r = describe({kSlicesAuto, kPositionsAuto, "bram.ramb36_count=110"});
    CHECK(r["census_buffer_partition"]["slices_factor"].get<int>() == 6);
    CHECK(r["census_buffer_partition"]["positions_factor"].get<int>() == 8);
    CHECK(r["census_buffer_slices"].get<int>() == 84);
    CHECK(r["bram18k"].get<int>() == 111);
    CHECK(r["schedule"]["target_loop"]["ii"].get<int>() == 2);
}

TEST_CASE("auto on an unpartitioned census buffer is one bank", "[auto_banking]") {
    const nlohmann::json r = describe({kSlicesAuto, kPositionsAuto, "plen_module.best_match.buffer_partition=none"});
    CHECK(r["census_buffer_partition"]["slices_factor"].get<int>() == 1);
    CHECK(r["census_buffer_partition"]["positions_factor"].get<int>() == 1);
}

TEST_CASE("A partition factor other than a number or auto is an error naming the key", "[auto_banking][config]") {
    CHECK_THROWS_WITH(describe({"plen_module.best_match.buffer_partition_positions_factor=autox"}),
                      Catch::Matchers::Contains("key 'plen_module.best_match.buffer_partition_positions_factor': expected an integer "
                                                "from 1 to 65536 or 'auto', got 'autox'"));
}

TEST_CASE("The R5 frame with auto banks simulates in the paper banking's time, equal to the golden model", "[auto_banking][end_to_end]") {
    // Same schedule (II 1), so the same 5406478 timer cycles as the final design (README example).
    const system::frame_outputs out = system::run_frame(design("designs/final.yaml", {kSlicesAuto, kPositionsAuto}), r5_scene());
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() == 5406478);
    CHECK(out.report["bram18k"].get<int>() == 439);
    CHECK(out.golden_equal);
}
