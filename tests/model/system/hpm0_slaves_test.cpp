// What the APU reaches through M_AXI_HPM0_FPD must fit the slaves' address windows, and the
// axi_lite register map must be the one the Plen-Module's control model implements: a platform
// file that says otherwise is refused when the system is elaborated, naming the key.
#include <catch2/catch.hpp>

#include <string>

#include "kernels/errors.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"
#include "model/config/config.h"
#include "model/system/plen_system.h"

using namespace plensim;

namespace {

// Elaborates the final design on the small scene (160 x 128) with `assignment`, without simulating.
void describe_with(const std::string& assignment) {
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml");
    cfg.set_assignment(assignment);
    const RenderedScene r = render_scene(builtin_scene("small"));
    (void)system::describe_design(cfg, {r.raw, r.calibration, r.truth, {{"scene", "small"}}});
}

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

TEST_CASE("An AXI BRAM controller window that ends before the LUT word the APU reads is refused naming the key", "[hpm0_slaves][config]") {
    // The small scene's LUT has one byte a pixel; the APU reads the word of lens (0, 0)'s centre
    // pixel, (80, 66) of 160 columns: byte 66 x 160 + 80 = 10640 = 0x2990, so the window needs
    // 0x2994 bytes (the probe was moved into the window before, reading another pixel's entry)
    CHECK_THROWS_WITH(describe_with("address_map.axi_bram_controller_size_bytes=0x2000"),
                      Catch::Matchers::Contains("key 'address_map.axi_bram_controller_size_bytes': 0x2000 bytes cannot hold the "
                                                "0x2994 bytes of the validity LUT up to the word the APU reads a result from"));
}

TEST_CASE("An AXI BRAM controller window that reaches the LUT word the APU reads is accepted", "[hpm0_slaves][config]") {
    CHECK_NOTHROW(describe_with("address_map.axi_bram_controller_size_bytes=0x4000"));   // 0x2994 rounded up to a power of two
}

TEST_CASE("An s_axilite register offset other than the HLS map the control model implements is refused", "[hpm0_slaves][config]") {
    // it was read, checked for alignment and then ignored: the run kept the map of plen_control.h
    CHECK_THROWS_WITH(describe_with("axi_lite.args_offset_bytes=0x20"),
                      "<command line>: key 'axi_lite.args_offset_bytes': expected 0x10 (the HLS register map the Plen-Module's "
                      "control model implements, model/plen/plen_control.h), got '0x20'");
}
