#include "model/plen/plen_resources.h"

namespace plensim::plen {
namespace {

using hls::OperatorCount;
using hls::OperatorKind;

int loop_dsp(const LoopTiming& loop, const std::vector<OperatorCount>& body, int copies, const hls::DspCosts& costs) {
    return hls::loop_dsp(body, loop.pipelined, loop.pipelined ? loop.ii.ii : 1, copies, costs);
}

}  // namespace

DspUse dsp_use(const PlenDesign& design, const StageSchedule& s, const hls::DspCosts& costs) {
    DspUse d;
    // Pre-processing runs in float32 in every design (the `arithmetic` knob is the depth data path's).
    // Lens centre (x, y) = origin + i * e_i + j * e_j: four products side by side, then two sums of
    // two products, then the two sums with the origin.
    d.lens_grid = loop_dsp(s.lens_loop, {{OperatorKind::float_multiply, 4, 4}, {OperatorKind::float_add, 4, 2}}, 1, costs);
    // (x - c_x)^2 + (y - c_y)^2 against the radius of Eq. 12: two differences, two squares, one sum.
    d.pixel_classify = loop_dsp(s.pixel_classify, {{OperatorKind::float_multiply, 2, 2}, {OperatorKind::float_add, 3, 2}}, 1, costs);
    // Census (Eqs. 13-14) and the search (Eq. 15, Hamming distance, running minimum) are compares,
    // XOR and population counts; candidate addresses are constant offsets per target: no DSP.
    d.census = 0;
    d.best_match = 0;
    // Eq. 3, v = b / delta d: float32 uses the fdiv core, fixed point a radix-2 divider in fabric.
    const OperatorKind divide =
        design.algorithm.arithmetic == DepthArithmetic::floating_point ? OperatorKind::float_divide : OperatorKind::fabric;
    d.depth = loop_dsp(s.depth, {{divide, 1}}, 1, costs);
    return d;
}

}  // namespace plensim::plen
