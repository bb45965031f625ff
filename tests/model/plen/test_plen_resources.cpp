// DSP48E2 of the Plen-Module's data path (model/plen/plen_resources.h, Table 3's DSP column):
// float32 pre-processing holds the only multipliers and adders on DSPs; the search and census
// are compares, XOR and population counts, and the dividers are fabric. Costs as in
// configs/platform/hls_operators.yaml: fmul 3, fadd 2, fdiv 0.
#include <catch2/catch.hpp>

#include "model/plen/plen_resources.h"

using namespace plensim;
using namespace plensim::plen;

namespace {

LoopTiming pipelined(int ii) {
    LoopTiming t;
    t.pipelined = true;
    t.depth_cycles = 8;
    t.ii.ii = ii;
    return t;
}

StageSchedule schedule(int lens_ii, int pixel_ii) {
    StageSchedule s;
    s.lens_loop = pipelined(lens_ii);
    s.pixel_classify = pipelined(pixel_ii);
    s.census = pipelined(1);
    s.candidate = pipelined(1);
    s.target = pipelined(1);
    s.depth = pipelined(1);
    return s;
}

const hls::DspCosts kCosts{3, 2, 0};

}  // namespace

TEST_CASE("Pre-processing at II 1: the lens grid takes 20 DSP48E2, the pixel classification 12", "[plen][dsp]") {
    // lens grid: 4 fmul x 3 + 4 fadd x 2 = 20; classification: 2 fmul x 3 + 3 fadd x 2 = 12
    const DspUse d = dsp_use(PlenDesign{}, schedule(1, 1), kCosts);
    CHECK(d.lens_grid == 20);
    CHECK(d.pixel_classify == 12);
    CHECK(d.total() == 32);
}

TEST_CASE("A lens loop pipelined at II 4 shares one multiplier and one adder: 5 DSP48E2", "[plen][dsp]") {
    // ceil(4 / 4) fmul x 3 + ceil(4 / 4) fadd x 2 = 5
    CHECK(dsp_use(PlenDesign{}, schedule(4, 1), kCosts).lens_grid == 5);
}

TEST_CASE("A lens loop that is not pipelined takes an operator for each of its busiest step's operations: 16 DSP48E2", "[plen][dsp]") {
    // ASAP: the four products in one step (4 fmul x 3), then two sums and two sums again, which share
    // two adders (2 fadd x 2); at II 1 it would be 20, at an II as long as its latency 5
    StageSchedule s = schedule(1, 1);
    s.lens_loop.pipelined = false;
    CHECK(dsp_use(PlenDesign{}, s, kCosts).lens_grid == 16);
}

TEST_CASE("A pixel classification that is not pipelined shares its third adder with the first two: 10 DSP48E2", "[plen][dsp]") {
    // the two differences side by side (2 fadd), the two squares (2 fmul x 3), then their sum on one of
    // the two adders: 2 x 3 + 2 x 2 = 10, against 12 at II 1
    StageSchedule s = schedule(1, 1);
    s.pixel_classify.pipelined = false;
    CHECK(dsp_use(PlenDesign{}, s, kCosts).pixel_classify == 10);
}

TEST_CASE("Census and best match use no DSP48E2, however far the search is unrolled", "[plen][dsp]") {
    PlenDesign design;
    design.best_match.target_loop.unroll_factor = 4;
    StageSchedule s = schedule(1, 1);
    s.target_unroll = 4;
    const DspUse d = dsp_use(design, s, kCosts);
    CHECK(d.census == 0);
    CHECK(d.best_match == 0);
}

TEST_CASE("The depth divide costs the fdiv core's DSP48E2 in float32 and none in fixed point", "[plen][dsp]") {
    PlenDesign design;
    design.algorithm.arithmetic = DepthArithmetic::floating_point;
    CHECK(dsp_use(design, schedule(1, 1), hls::DspCosts{3, 2, 4}).depth == 4);   // a divider core with DSPs
    design.algorithm.arithmetic = DepthArithmetic::fixed_point;
    CHECK(dsp_use(design, schedule(1, 1), hls::DspCosts{3, 2, 4}).depth == 0);   // radix-2 divider in fabric
}
