// `scan_order: auto` (the final design's): the scan the image layout is stored for (the column
// scan of Section 5.5, Fig. 16, for its column blocks) when the buffers fit the device, else the
// other (model/plen/frame_context.cpp, with_scan_resolved).
// The elaboration alone decides it, so most cases describe the design without simulating.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "kernels/errors.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"
#include "model/config/config.h"
#include "model/system/plen_system.h"

using namespace plensim;

namespace {

config::Config final_design(const std::vector<std::string>& overrides) {
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml");
    for (const std::string& o : overrides) cfg.set_assignment(o);
    return cfg;
}

// The small scene's camera (17.3 px lenses) on a tall 128 x 400 px frame: its columns are 400 px
// long, its rows 128.
system::frame_inputs tall_frame() {
    SceneDescription s = builtin_scene("small");
    s.name = "small_tall";
    s.width_px = 128;
    s.height_px = 400;
    const RenderedScene r = render_scene(s);
    return {r.raw, r.calibration, r.truth, {{"scene", s.name}}};
}

// One bank for the census buffer, so its BRAM_18K follow its words: C0 slices of the scan's
// slice length. 30 RAMB36 = 60 BRAM_18K.
const std::string kOneBank = "plen_module.best_match.buffer_partition=none";
const std::string kSmallDevice = "bram.ramb36_count=30";

}  // namespace

TEST_CASE("auto scans a frame stored in column blocks by columns, as Section 5.5 does, when the buffers fit", "[auto_scan_order]") {
    const nlohmann::json r = system::describe_design(final_design({kOneBank}), tall_frame());
    CHECK(r["memory"]["scan_order"] == "column_major");
    CHECK(r["memory"]["scan_order_auto"] == true);
}

TEST_CASE("auto scans an image stored row by row by rows: a column of it would be one read a pixel", "[auto_scan_order]") {
    const nlohmann::json r = system::describe_design(final_design({kOneBank, "plen_module.memory.image_layout=row_major"}), tall_frame());
    CHECK(r["memory"]["scan_order"] == "row_major");
    CHECK(r["memory"]["scan_order_auto"] == true);
}

TEST_CASE("auto scans a tall frame by rows when its columns make the buffers too large for the device", "[auto_scan_order]") {
    // By columns the census buffer alone is 92 slices x 400 px of 32-bit words = 1.18 Mbit, 64
    // BRAM_18K of 18 Kbit, more than the 60 of the device; by rows 69 x 128 words take 16 and the
    // design fits with the validity LUT still in BRAM.
    const nlohmann::json r = system::describe_design(final_design({kOneBank, kSmallDevice}), tall_frame());
    CHECK(r["memory"]["scan_order"] == "row_major");
    CHECK(r["validity_lut"] == "bram");
    CHECK(r["bram18k"].get<int>() <= 60);
}

TEST_CASE("A column scan given for a tall frame that does not fit says the row scan would shrink it", "[auto_scan_order]") {
    CHECK_THROWS_WITH(system::describe_design(final_design({kOneBank, kSmallDevice, "plen_module.scan_order=column_major"}), tall_frame()),
                      Catch::Matchers::Contains("or scan along its shorter side (plen_module.scan_order: row_major, slices of 128 px; "
                                                "auto takes it when it fits)"));
}

TEST_CASE("A tall frame scanned by rows under auto simulates equal to the golden model", "[auto_scan_order][end_to_end]") {
    const system::frame_outputs out = system::run_frame(final_design({kOneBank, kSmallDevice}), tall_frame());
    CHECK(out.report["memory"]["scan_order"] == "row_major");
    CHECK(out.golden_equal);
}
