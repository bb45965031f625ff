// DSP48E2 allocation rules (model/hls/dsp.h). Expected values are worked by hand in the comments.
#include <catch2/catch.hpp>

#include <stdexcept>

#include "model/hls/dsp.h"

using namespace plensim::hls;

TEST_CASE("A loop pipelined at II 1 gets one operator instance per operation", "[hls][dsp]") {
    CHECK(operator_instances(4, true, 1, 1) == 4);
}

TEST_CASE("A loop pipelined at II k shares one instance among up to k operations", "[hls][dsp]") {
    // ceil(4 / 2) = 2, ceil(4 / 3) = 2, ceil(4 / 4) = 1, ceil(4 / 8) = 1
    CHECK(operator_instances(4, true, 2, 1) == 2);
    CHECK(operator_instances(4, true, 3, 1) == 2);
    CHECK(operator_instances(4, true, 4, 1) == 1);
    CHECK(operator_instances(4, true, 8, 1) == 1);
}

TEST_CASE("Independent operations of a loop that is not pipelined get an instance each", "[hls][dsp]") {
    CHECK(operator_instances(4, false, 1, 1) == 4);
}

TEST_CASE("Unrolled copies of a loop body multiply its instances", "[hls][dsp]") {
    // 2 x ceil(3 / 2) = 4
    CHECK(operator_instances(3, true, 2, 2) == 4);
}

TEST_CASE("A loop with no operations of a kind allocates none", "[hls][dsp]") {
    CHECK(operator_instances(0, true, 1, 4) == 0);
}

TEST_CASE("Operator instance counts reject a negative count, II 0 and zero copies", "[hls][dsp]") {
    CHECK_THROWS_AS(operator_instances(-1, true, 1, 1), std::invalid_argument);
    CHECK_THROWS_AS(operator_instances(1, true, 0, 1), std::invalid_argument);
    CHECK_THROWS_AS(operator_instances(1, true, 1, 0), std::invalid_argument);
}

TEST_CASE("DSP48E2 of a loop body: instances times each kind's cost, fabric operators free", "[hls][dsp]") {
    DspCosts costs;
    costs.float_multiply_dsp = 3;
    costs.float_add_dsp = 2;
    costs.float_divide_dsp = 0;
    // II 1: 4 fmul x 3 + 4 fadd x 2 + 1 fdiv x 0 + 6 compares x 0 = 20
    const std::vector<OperatorCount> body{{OperatorKind::float_multiply, 4},
                                          {OperatorKind::float_add, 4},
                                          {OperatorKind::float_divide, 1},
                                          {OperatorKind::fabric, 6}};
    CHECK(loop_dsp(body, true, 1, 1, costs) == 20);
    // II 2: 2 fmul x 3 + 2 fadd x 2 = 10
    CHECK(loop_dsp(body, true, 2, 1, costs) == 10);
}
