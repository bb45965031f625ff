// `buffer_slices: auto` (frame_context): C0 is the targets' reach along the scan plus one slice for
// the census stage to fill, when that slice costs nothing but memory the device has. Elaboration
// only: the frame's `auto` choices are resolved without a simulation.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "kernels/scenes.h"
#include "kernels/synth_camera.h"
#include "model/config/config.h"
#include "model/plen/frame_context.h"
#include "model/plen/plen_design.h"

using namespace plensim;
using namespace plensim::plen;

namespace {

// The final design's census buffer as resolved for the small scene (17.3 px lenses, column scan:
// the targets reach 69 columns) at width x height, with `overrides` and the device's `budget`.
BestMatchDesign resolved_on_small_scene(int width, int height, const std::vector<std::string>& overrides, DeviceBudget budget) {
    SceneDescription scene = builtin_scene("small");
    scene.width_px = width;
    scene.height_px = height;
    const Calibration calibration = render_scene(scene).calibration;
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml");
    for (const std::string& o : overrides) cfg.set_assignment(o);
    const frame_context frame(plen_design_from_config(cfg), operator_latencies_from_config(cfg), calibration, width, height, budget);
    return frame.design.best_match;
}

// One bank (no partition) with the validity label beside each code: 148-position columns of
// 24-bit codes + 8-bit labels, 32 bits wide = two RAMB18 of 1K x 18 side by side.
const std::vector<std::string> kOneBankLabelsInCodes = {"plen_module.best_match.buffer_partition=none",
                                                        "plen_module.best_match.validity_lut_in_bram=false"};

}  // namespace

TEST_CASE("buffer_slices: auto gives the census buffer one slice beyond the reach when the device has the BRAM", "[auto_census_slices]") {
    // 70 x 148 = 10360 words: 11 x 2 = 22 RAMB18, beside the line buffer's 6, the image stripe's 3
    // and the match channel's 1: 32 BRAM_18K, exactly the budget
    CHECK(resolved_on_small_scene(160, 148, kOneBankLabelsInCodes, {32, 0}).buffer_slices == 70);
}

TEST_CASE("buffer_slices: auto keeps C0 at the reach when the slice beyond it would not fit the device's BRAM", "[auto_census_slices]") {
    // 69 x 148 = 10212 words fit 10 x 2 = 20 RAMB18: 30 BRAM_18K in all; C0 = 70 would need 32
    CHECK(resolved_on_small_scene(160, 148, kOneBankLabelsInCodes, {31, 0}).buffer_slices == 69);
}

TEST_CASE("buffer_slices: auto does not move the validity LUT out of BRAM to buy the slice beyond the reach", "[auto_census_slices]") {
    // With the LUT auto and in BRAM (12 RAMB18) the codes are 24 bits wide, as the 32 bits with
    // labels: C0 = 69 takes 42 BRAM_18K, 70 would take 44; on a device of 42 the LUT could leave
    // BRAM (32) to make room, but the LUT outranks the slack slice.
    const BestMatchDesign bm =
        resolved_on_small_scene(160, 148, {"plen_module.best_match.buffer_partition=none", "plen_module.best_match.validity_lut_in_bram=auto"}, {42, 0});
    CHECK(bm.buffer_slices == 69);
    CHECK(bm.validity_lut_in_bram);
}

TEST_CASE("buffer_slices: auto holds a frame narrower than the reach whole, without a slice beyond it", "[auto_census_slices]") {
    // 60 columns, fewer than the 69 the targets reach: the buffer holds the frame, 60 columns
    // rounded up to the final design's 23-slice banks = 69 (with a slack slice, 61, it would be 92)
    CHECK(resolved_on_small_scene(60, 128, {}, {}).buffer_slices == 69);
}

TEST_CASE("buffer_slices: auto weighs a completely partitioned buffer's slice beyond the reach against the flip-flops", "[auto_census_slices]") {
    // 128-position columns of 32 bits in registers: C0 = 70 is 286720 bits, C0 = 69 is 282624
    const std::vector<std::string> registers = {"plen_module.best_match.buffer_partition=complete"};
    CHECK(resolved_on_small_scene(160, 128, registers, {0, 286720}).buffer_slices == 70);
    CHECK(resolved_on_small_scene(160, 128, registers, {0, 286719}).buffer_slices == 69);
}
