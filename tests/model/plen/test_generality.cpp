// Cameras and frames the designs were not written for, end to end through the SystemC model: odd
// frame sizes, non-integer pitches, rotated lattices, shifted lens-type phases. Each case draws
// one camera from a fixed seed (so it is reproducible), renders it with the synthetic camera and
// checks that the simulated depth map, census, matches and work counters equal the golden model's
// bit for bit and that the timer counted a plausible frame. One simulation per test case.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "kernels/scenes.h"
#include "kernels/synth_camera.h"
#include "model/config/config.h"
#include "model/system/plen_system.h"

using namespace plensim;

namespace {

// A frame of width x height with a camera drawn from `seed`: pitch 9.5-30 px (at most a fifth of
// the shorter side), any rotation, an offset within one lens, any type phase, a slanted background
// and a nearer disc.
SceneDescription random_camera_scene(std::uint64_t seed, int width, int height) {
    std::mt19937_64 rng(seed);
    auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    auto integer = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    SceneDescription s = builtin_scene("small");   // its texture, noise and optics; new camera and frame
    s.name = "random camera " + std::to_string(seed);
    s.width_px = width;
    s.height_px = height;
    s.seed = seed;
    s.supersampling = 1;   // fast: the test is about geometry, not image quality
    SyntheticMla mla;
    mla.diameter_px = uniform(9.5, std::min(30.0, std::min(width, height) / 5.0));
    mla.rotation_rad = uniform(-std::numbers::pi, std::numbers::pi);
    mla.offset_px = {uniform(-mla.diameter_px, mla.diameter_px), uniform(-mla.diameter_px, mla.diameter_px)};
    mla.lens_border_px = uniform(0.0, 1.5);
    mla.type0_lattice = {integer(-3, 3), integer(-3, 3)};
    s.calibration = make_calibration(mla);
    s.focus_virtual_depth = default_focus_depths(s.calibration);
    s.surfaces.at(0).virtual_depth = uniform(2.0, 3.5);
    if (s.surfaces.size() > 1) s.surfaces[1].virtual_depth = uniform(3.8, 6.5);
    validate_scene(s);
    return s;
}

system::frame_outputs run_random(const std::string& design_path, std::uint64_t seed, int width, int height,
                                 const std::vector<std::string>& overrides = {}) {
    const RenderedScene r = render_scene(random_camera_scene(seed, width, height));
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/" + design_path);
    for (const std::string& o : overrides) cfg.set_assignment(o);
    return system::run_frame(cfg, {r.raw, r.calibration, r.truth, {{"scene", r.scene.name}}});
}

// A random camera of width x height from `seed` through the design: the simulated frame equals
// the golden model's and the timer counted a plausible frame.
void check_random_camera_equals_golden(const std::string& design_path, std::uint64_t seed, int width, int height,
                                       const std::vector<std::string>& overrides = {}) {
    const system::frame_outputs out = run_random(design_path, seed, width, height, overrides);
    CHECK(out.golden_equal);
    CHECK(out.depth.width == width);
    CHECK(out.depth.height == height);
    // At least one AXI Timer cycle per pixel: the depth stage writes one result per pixel at II 1.
    CHECK(out.report["execution_cycles"].get<std::uint64_t>() >= static_cast<std::uint64_t>(width) * height);
    CHECK(out.report["depth"]["metrics"]["valid_pixels"].get<std::uint64_t>() > 0);
}

}  // namespace

TEST_CASE("generality: the final design on a random camera of 203 x 157 px equals the golden model", "[generality]") {
    check_random_camera_equals_golden("designs/final.yaml", 11, 203, 157);
}

TEST_CASE("generality: the final design on another random camera of 128 x 241 px equals the golden model", "[generality]") {
    check_random_camera_equals_golden("designs/final.yaml", 12, 128, 241);
}

TEST_CASE("generality: the paper's Memory_Opt. banking on a random camera of 250 x 190 px equals the golden model", "[generality]") {
    // The paper's 23 x 32 banks and row-major image blocks; C0 = 92 holds only the R5's reach
    // (a larger one is refused, tests/model/plen/test_end_to_end.cpp), so it is sized for this camera.
    check_random_camera_equals_golden("paper/08_memory_opt.yaml", 13, 250, 190, {"plen_module.best_match.buffer_slices=auto"});
}

TEST_CASE("generality: two targets side by side with the codes in DDR on a random camera of 150 x 150 px equal the golden model", "[generality]") {
    check_random_camera_equals_golden("paper/05_bs2bc_spatial.yaml", 15, 150, 150);
}

TEST_CASE("generality: the census codes in DDR on a random camera of 97 x 130 px equal the golden model", "[generality]") {
    check_random_camera_equals_golden("paper/07_hamm_distance.yaml", 14, 97, 130);
}

TEST_CASE("generality: the final design on a frame 24 px high partitions its 24-position slices completely and equals the golden model", "[generality]") {
    // The final design scans column-major with 32 banks along a slice (08_memory_opt.yaml); a slice
    // of 24 positions leaves 8 of them without a word, which is the slice completely partitioned.
    SceneDescription s = random_camera_scene(16, 200, 200);
    s.width_px = 200;
    s.height_px = 24;
    SyntheticMla mla;
    mla.diameter_px = 7.5;   // random_camera_scene's pitch is at most a fifth of the shorter side
    mla.rotation_rad = 0.3;
    mla.offset_px = {2.5, -1.0};
    mla.lens_border_px = 0.5;
    mla.type0_lattice = {0, 1};
    s.calibration = make_calibration(mla);
    s.focus_virtual_depth = default_focus_depths(s.calibration);
    validate_scene(s);
    const RenderedScene r = render_scene(s);
    const config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml");
    const system::frame_outputs out = system::run_frame(cfg, {r.raw, r.calibration, r.truth, {{"scene", s.name}}});
    CHECK(out.golden_equal);
    CHECK(out.report["census_buffer_partition"]["positions_factor"] == 24);
    CHECK(out.report["census_buffer_partition"]["positions_factor_given"] == 32);
    CHECK(out.report["census_buffer_partition"]["positions_factor_given_at"].get<std::string>().find("08_memory_opt.yaml:") !=
          std::string::npos);
    CHECK(out.report["census_buffer_partition"]["slices_factor"] == 23);
}
