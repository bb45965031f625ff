#pragma once
// DSP48E2 use of an HLS data path, as the csynth report counts it: every operator instance costs
// the DSP slices of its implementation, and one instance serves several operations of the same
// kind only where the schedule leaves it free: in a pipelined loop with II = k an instance can be
// shared by up to k operations of one iteration (UG1399 "Controlling Hardware Resources": sharing
// is limited by the II). A loop that is not pipelined is scheduled for its shortest latency (as
// soon as possible, no resource limit): operations of one step get an instance each, and one
// instance serves the steps after it, so it needs as many as the busiest step holds (more than
// the same loop pipelined at an II as long as its latency, which may share them all). Unrolled
// copies multiply.
#include <vector>

namespace plensim::hls {

// DSP48E2 per operator instance (configs/platform/hls_operators.yaml, `dsp48e2` section).
struct DspCosts {
    int float_multiply_dsp = 3;   // fmul, the HLS default (max_dsp) core
    int float_add_dsp = 2;        // fadd / fsub (full_dsp)
    int float_divide_dsp = 0;     // fdiv: the Floating-Point Operator's divider is fabric only
};

enum class OperatorKind {
    float_multiply,
    float_add,      // also subtract
    float_divide,
    fabric,         // compares, XOR, population count, integer adders, dividers: LUTs, no DSP
};

// Operations of one kind in one loop iteration (after unrolling inside the body), and how many of
// them the body's dataflow lets run side by side: the most that depend on none of the others in
// one as-soon-as-possible step (0: all of them, as for independent operations).
struct OperatorCount {
    OperatorKind kind = OperatorKind::fabric;
    int per_iteration = 0;
    int most_in_one_step = 0;
};

int dsp_per_instance(OperatorKind kind, const DspCosts& costs);

// Instances HLS allocates for `per_iteration` operations of one kind: ceil(n / II) when the loop
// is pipelined, n when it is not; times `copies` (spatial unrolling of the loop).
// Throws std::invalid_argument for a negative count, II < 1 or copies < 1.
int operator_instances(int per_iteration, bool pipelined, int ii, int copies);

// DSP48E2 of a loop body: the sum over its operator kinds; a loop that is not pipelined takes each
// kind's busiest step (OperatorCount::most_in_one_step).
int loop_dsp(const std::vector<OperatorCount>& body, bool pipelined, int ii, int copies, const DspCosts& costs);

}  // namespace plensim::hls
