// What the APU reaches through M_AXI_HPM0_FPD must fit the slaves' address windows, and the
// axi_lite register map must be the one the Plen-Module's control model implements: a platform
// file that says otherwise is refused when the system is elaborated, naming the key.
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

// Elaborates the final design on the small scene (160 x 128) with `assignments`, without simulating.
nlohmann::json describe_with(const std::vector<std::string>& assignments) {
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml");
    for (const std::string& a : assignments) cfg.set_assignment(a);
    const RenderedScene r = render_scene(builtin_scene("small"));
    return system::describe_design(cfg, {r.raw, r.calibration, r.truth, {{"scene", "small"}}});
}
nlohmann::json describe_with(const std::string& assignment) { return describe_with(std::vector<std::string>{assignment}); }

}  // namespace

TEST_CASE("A Plen-Module control window smaller than its s_axilite registers is refused naming the key", "[hpm0_slaves][config]") {
    // UG1399: control, GIE, IER, ISR at 0x00-0x0C, then five 64-bit arguments of 8 bytes from 0x10:
    // 0x10 + 5 x 8 = 0x38 bytes (it was an internal error when the driver's access failed)
    CHECK_THROWS_WITH(describe_with("address_map.plen_control_size_bytes=0x20"),
                      "<command line>: key 'address_map.plen_control_size_bytes': 0x20 bytes cannot hold the 0x38 bytes of the "
                      "Plen-Module's s_axilite registers (control, interrupts and five 64-bit arguments, UG1399)");
}

TEST_CASE("An AXI Timer window smaller than its registers is refused naming the key", "[hpm0_slaves][config]") {
    // PG079: TCSR0/TLR0/TCR0 at 0x00-0x08, TCSR1/TLR1/TCR1 at 0x10-0x18: 0x20 bytes
    CHECK_THROWS_WITH(describe_with("address_map.axi_timer_size_bytes=0x10"),
                      "<command line>: key 'address_map.axi_timer_size_bytes': 0x10 bytes cannot hold the 0x20 bytes of the "
                      "AXI Timer's registers (PG079)");
}

TEST_CASE("An AXI BRAM controller window smaller than the result word the APU reads is refused naming the key", "[hpm0_slaves][config]") {
    // the APU reads one 32-bit word through it (it was an internal error when that read failed)
    CHECK_THROWS_WITH(describe_with("address_map.axi_bram_controller_size_bytes=0x2"),
                      "<command line>: key 'address_map.axi_bram_controller_size_bytes': 0x2 bytes cannot hold the 0x4 bytes of the "
                      "32-bit result word the APU reads through the AXI BRAM controller");
}

TEST_CASE("An AXI BRAM controller window is checked with the results in the match channel too", "[hpm0_slaves][config]") {
    // without the validity LUT in BRAM the APU reads the match channel's first word instead
    CHECK_THROWS_WITH(describe_with(std::vector<std::string>{"address_map.axi_bram_controller_size_bytes=0x2",
                                                              "plen_module.best_match.validity_lut_in_bram=false"}),
                      Catch::Matchers::Contains("0x2 bytes cannot hold the 0x4 bytes of the 32-bit result word"));
}

TEST_CASE("An AXI BRAM controller window shorter than the validity LUT is accepted: the APU reads its last word", "[hpm0_slaves]") {
    // The small scene's lens (0, 0) is at byte 0x2990 of its one-byte-a-pixel LUT; a 0x2000 window
    // ends before it, so the APU reads the window's last word, 0x1ffc, and finds the entries there
    // (the paper's 512 KiB window is the LUT of a 512 x 512 frame; larger frames keep it)
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml");
    cfg.set_assignment("address_map.axi_bram_controller_size_bytes=0x2000");
    const RenderedScene r = render_scene(builtin_scene("small"));
    const nlohmann::json read = system::run_frame(cfg, {r.raw, r.calibration, r.truth, {{"scene", "small"}}}).report["apu_result_read"];
    CHECK(read["offset_bytes"] == 0x1ffc);
    CHECK(read["equal"] == true);
}

TEST_CASE("A frame whose lens (0, 0) lies past its last pixel has the APU read the validity LUT's last whole word", "[hpm0_slaves]") {
    // 161 x 127 = 20447 pixels of one-byte entries (the scene has fewer than 255 lenses): lens
    // (0, 0) far beyond the bottom-right corner clamps to pixel 20446, whose word 20444..20447
    // runs a byte past the LUT; the APU reads the last whole word, 20440..20443 (before: the read
    // failed, an internal error)
    SceneDescription scene = builtin_scene("small");
    scene.width_px = 161;
    scene.height_px = 127;
    scene.calibration.offset_px = {1000.0, -1000.0};   // XML frame, y up: right of and below the frame
    const RenderedScene r = render_scene(scene);
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml");
    const nlohmann::json read = system::run_frame(cfg, {r.raw, r.calibration, r.truth, {{"scene", "cropped"}}}).report["apu_result_read"];
    CHECK(read["offset_bytes"] == 20440);
    CHECK(read["equal"] == true);
}

TEST_CASE("An s_axilite register offset other than the HLS map the control model implements is refused", "[hpm0_slaves][config]") {
    // it was read, checked for alignment and then ignored: the run kept the map of plen_control.h
    CHECK_THROWS_WITH(describe_with("axi_lite.args_offset_bytes=0x20"),
                      "<command line>: key 'axi_lite.args_offset_bytes': expected 0x10 (the HLS register map the Plen-Module's "
                      "control model implements, model/plen/plen_control.h), got '0x20'");
}
