// Loop-nest latency rules (facts §8). Expected values are worked by hand in the comments.
#include <catch2/catch.hpp>

#include "model/hls/loop.h"

using namespace plensim::hls;

namespace {
Loop pipelined_loop(std::int64_t trip, std::int64_t depth, int target_ii) {
    Loop loop;
    loop.name = std::string("L");  // not `= "L"`: GCC 12 -Wrestrict false positive at -O2 (PR 105329)
    loop.trip = trip;
    loop.pipelined = true;
    loop.iteration_latency_cycles = depth;
    loop.ii.target_ii = target_ii;
    return loop;
}
}  // namespace

TEST_CASE("pipelined loop latency is depth + II x (trip - 1)", "[hls]") {
    // UG1393 "Identify Loops Requiring Optimization": Lat = Depth + II*(TripCount-1).
    CHECK(loop_nest_latency({{pipelined_loop(100, 5, 1)}}).latency_cycles == 5 + 1 * 99);  // 104
    CHECK(loop_nest_latency({{pipelined_loop(100, 5, 2)}}).latency_cycles == 5 + 2 * 99);  // 203
}

TEST_CASE("pipelined loop with no target II derives II 1", "[hls]") {
    // UG1399 "pragma HLS pipeline": no II given -> target II = 1.
    const auto result = loop_nest_latency({{pipelined_loop(10, 3, 0)}});
    CHECK(result.ii.ii == 1);
    CHECK(result.latency_cycles == 3 + 9);
}

TEST_CASE("pipelined loop with trip 0 takes no cycles", "[hls]") {
    CHECK(pipelined_loop_latency(0, 5, 1) == 0);
}

TEST_CASE("unrolling divides the trip count rounding up", "[hls]") {
    // UG1399 "pragma HLS unroll": factor U -> ceil(trip/U) iterations. 100/3 -> 34.
    Loop loop = pipelined_loop(100, 5, 1);
    loop.unroll_factor = 3;
    CHECK(unrolled_trip(100, 3) == 34);
    CHECK(loop_nest_latency({{loop}}).latency_cycles == 5 + 33);  // 38
}

TEST_CASE("non-pipelined loop latency is trip x body latency", "[hls]") {
    Loop loop;
    loop.name = "seq";
    loop.trip = 10;
    loop.iteration_latency_cycles = 4;
    CHECK(loop_nest_latency({{loop}}).latency_cycles == 40);
}

TEST_CASE("non-flattened nest adds one entry and one exit cycle per inner execution", "[hls]") {
    // UG1399 "Flattening Nested Loops": 100 outer iterations -> 200 extra cycles.
    Loop outer;
    outer.name = "outer";
    outer.trip = 100;
    Loop inner = pipelined_loop(10, 5, 1);  // 5 + 9 = 14 per execution
    LoopNest nest{{outer, inner}, NestShape::perfect, Flatten::off};
    const auto result = loop_nest_latency(nest);
    CHECK_FALSE(result.flattened);
    CHECK(result.transition_cycles == 200);
    CHECK(result.latency_cycles == 100 * 14 + 200);  // 1600
}

TEST_CASE("a non-flattened nest charges the entry and exit cycles it is given per inner execution", "[hls]") {
    // hls_operators.yaml's loop_entry_exit_cycles reaches the nest: 3 a transition instead of 2.
    Loop outer;
    outer.name = "outer";
    outer.trip = 100;
    LoopNest nest{{outer, pipelined_loop(10, 5, 1)}, NestShape::perfect, Flatten::off};
    nest.entry_exit_cycles = 3;
    const auto result = loop_nest_latency(nest);
    CHECK(result.transition_cycles == 300);
    CHECK(result.latency_cycles == 100 * 14 + 300);  // 1700
    nest.entry_exit_cycles = -1;
    CHECK_THROWS_AS(loop_nest_latency(nest), std::invalid_argument);
}

TEST_CASE("perfect nest with pipelined inner loop flattens automatically", "[hls]") {
    // UG1399: pipelining the inner loop of a perfect nest flattens it: one loop of 100*10 trips.
    Loop outer;
    outer.name = "outer";
    outer.trip = 100;
    LoopNest nest{{outer, pipelined_loop(10, 5, 1)}};
    const auto result = loop_nest_latency(nest);
    CHECK(result.flattened);
    CHECK(result.transition_cycles == 0);
    CHECK(result.latency_cycles == 5 + 999);  // 1004
}

TEST_CASE("imperfect nest does not flatten and pays body cycles", "[hls]") {
    Loop outer;
    outer.name = "outer";
    outer.trip = 4;
    outer.iteration_latency_cycles = 3;  // work beside the inner loop -> imperfect
    LoopNest nest{{outer, pipelined_loop(10, 5, 1)}, NestShape::imperfect};
    // per outer iteration: 3 + 14 + 2 = 19; x4 = 76
    CHECK(loop_nest_latency(nest).latency_cycles == 76);
}

namespace {
// An outer loop of `trip` iterations unrolled by `unroll` around a rolled inner loop of 3
// iterations of 1 cycle (5 cycles an execution with its entry and exit).
LoopNest unrolled_outer_over_rolled_inner(std::int64_t trip, int unroll) {
    Loop outer;
    outer.name = "outer";
    outer.trip = trip;
    outer.unroll_factor = unroll;
    Loop inner;
    inner.name = "inner";
    inner.trip = 3;
    inner.iteration_latency_cycles = 1;
    return {{outer, inner}};
}
}  // namespace

TEST_CASE("an unrolled outer loop runs its copies of the inner loop one after the other", "[hls]") {
    // UG1399: unrolling copies the body, inner loop included; unmerged copies run in sequence.
    // Outer trip 4, unroll 2: 2 iterations of 2 copies of 5 cycles -> 4 x 5 = 20, as without unrolling.
    const auto result = loop_nest_latency(unrolled_outer_over_rolled_inner(4, 2));
    CHECK(result.latency_cycles == 20);
    CHECK(result.transition_cycles == 8);
}

TEST_CASE("an unrolled outer loop with a remainder runs only the copies it has left", "[hls]") {
    // Outer trip 5, unroll 2: iterations of 2, 2 and 1 copies, 5 inner executions of 5 cycles = 25.
    CHECK(loop_nest_latency(unrolled_outer_over_rolled_inner(5, 2)).latency_cycles == 25);
}

TEST_CASE("a perfect nest whose outer loop is unrolled does not flatten", "[hls]") {
    // Two copies of the pipelined inner loop in the body make the nest imperfect: 2 iterations of
    // 2 x (5 + 9 + 2) = 64 cycles, not one flattened loop of 40 trips (5 + 39 = 44).
    Loop outer;
    outer.name = "outer";
    outer.trip = 4;
    outer.unroll_factor = 2;
    const auto result = loop_nest_latency({{outer, pipelined_loop(10, 5, 1)}});
    CHECK_FALSE(result.flattened);
    CHECK(result.latency_cycles == 64);
}

TEST_CASE("data-dependent inner trip counts from a vector", "[hls]") {
    Loop outer;
    outer.name = "rows";
    outer.trip = 3;
    Loop inner = pipelined_loop(0, 2, 1);
    inner.trip = std::vector<std::int64_t>{1, 4, 0};
    LoopNest nest{{outer, inner}};
    // Not static -> not flattened. Executions: (2+0) + (2+3) + 0, plus 3 x 2 transitions = 13.
    const auto result = loop_nest_latency(nest);
    CHECK_FALSE(result.flattened);
    CHECK(result.inner_iterations == 5);
    CHECK(result.latency_cycles == 2 + 5 + 0 + 6);
}

TEST_CASE("data-dependent trip counts from a callback", "[hls]") {
    Loop outer;
    outer.name = "rows";
    outer.trip = 4;
    Loop inner;
    inner.name = "cols";
    inner.iteration_latency_cycles = 1;
    inner.trip = TripCount::Callback([](std::int64_t k) { return k + 1; });  // 1,2,3,4
    // sequential: 10 cycles of body, plus 4 x 2 transitions = 18.
    CHECK(loop_nest_latency({{outer, inner}}).latency_cycles == 18);
}

TEST_CASE("vector trip counts that run out are an error", "[hls]") {
    Loop outer;
    outer.trip = 3;
    Loop inner;
    inner.trip = std::vector<std::int64_t>{1, 2};
    CHECK_THROWS_AS(loop_nest_latency({{outer, inner}}), std::invalid_argument);
}

TEST_CASE("pipelined outer loop is rejected", "[hls]") {
    Loop outer = pipelined_loop(4, 2, 1);
    CHECK_THROWS_AS(loop_nest_latency({{outer, pipelined_loop(4, 2, 1)}}), std::invalid_argument);
}

TEST_CASE("non-pipelined function interval is latency + 1", "[hls]") {
    // UG1399 "Analyzing RTL Simulations".
    CHECK(function_interval_cycles(104, false) == 105);
    CHECK(function_interval_cycles(104, true, 3) == 3);
}

TEST_CASE("semi-perfect nest with a variable outer bound still flattens", "[hls]") {
    // UG1399 "Imperfect Nested Loops": semi-perfect = only the outermost bound varies.
    Loop outer;
    outer.name = "rows";
    outer.trip = std::vector<std::int64_t>{8};
    LoopNest nest{{outer, pipelined_loop(10, 4, 1)}, NestShape::semi_perfect};
    const auto result = loop_nest_latency(nest);
    CHECK(result.flattened);
    CHECK(result.latency_cycles == 4 + 79);  // 80 iterations: 4 + 1 x 79
}

TEST_CASE("pipelined loop latency uses the derived II", "[hls]") {
    // recurrence 3 cycles -> II 3: 5 + 3 x 99 = 302.
    Loop loop = pipelined_loop(100, 5, 1);
    loop.ii.recurrences = {{"flag", 3, 1}};
    const auto result = loop_nest_latency({{loop}});
    CHECK(result.ii.ii == 3);
    CHECK(result.latency_cycles == 302);
}
