// Hamming distance adder structures (paper Section 5.4, Figure 14).
#include <catch2/catch.hpp>

#include "model/hls/adder.h"

using namespace plensim::hls;

TEST_CASE("balanced adder tree for 24 bits has 23 adders in 5 levels", "[hls]") {
    // Paper 5.4: 5x5 census -> n = 24 bits, n - 1 = 23 adders, 2^m >= 24 -> m = 5; ceil(log2 24) = 5.
    const auto t = adder_structure(24, AdderStructure::balanced_tree);
    CHECK(t.adders == 23);
    CHECK(t.levels == 5);
    CHECK(t.max_adder_width_bits == 5);
}

TEST_CASE("sequential adder chain for 24 bits has 23 levels", "[hls]") {
    const auto t = adder_structure(24, AdderStructure::sequential_chain);
    CHECK(t.adders == 23);
    CHECK(t.levels == 23);
}

TEST_CASE("hamming cycles follow from delays and the usable clock period", "[hls]") {
    // 200 MHz: 5 ns x (1 - 0.125) = 4.375 ns usable.
    // Tree: 5 levels x 0.8 ns = 4.0 ns -> 1 stage. Chain: 23 x 0.8 ns = 18.4 ns -> ceil(4.21) = 5.
    CHECK(hamming_latency_cycles(24, AdderStructure::balanced_tree, 200.0, 0.8, 0.8) == 1);
    CHECK(hamming_latency_cycles(24, AdderStructure::sequential_chain, 200.0, 0.8, 0.8) == 5);
    // Tree at 1.0 ns/level: 5.0 ns > 4.375 -> 2 stages.
    CHECK(hamming_latency_cycles(24, AdderStructure::balanced_tree, 200.0, 1.0, 1.0) == 2);
}

namespace {
HammingTimingParams at_200_mhz(double level_ns) {
    HammingTimingParams p;
    p.clock_mhz = 200.0;
    p.adder_level_delay_ns = level_ns;
    p.chain_delay_per_bit_ns = level_ns;
    p.compare_select_delay_ns = level_ns;
    return p;
}
}  // namespace

TEST_CASE("compare levels chain with the tree Hamming within the usable period", "[hls]") {
    // 0.6 ns a level, 4.375 ns usable at 200 MHz. Tree 5 levels = 3.0 ns; + 1 compare 3.6 ns -> 1 cycle;
    // + 2 compares 4.2 ns -> 1; + 3 compares 4.8 ns -> 2; + 6 compares (final design, ceil(log2 23) + 1) 6.6 ns -> 2.
    const HammingTimingParams p = at_200_mhz(0.6);
    CHECK(hamming_and_compare_cycles(24, AdderStructure::balanced_tree, 0, p) == 1);
    CHECK(hamming_and_compare_cycles(24, AdderStructure::balanced_tree, 1, p) == 1);
    CHECK(hamming_and_compare_cycles(24, AdderStructure::balanced_tree, 2, p) == 1);
    CHECK(hamming_and_compare_cycles(24, AdderStructure::balanced_tree, 3, p) == 2);
    CHECK(hamming_and_compare_cycles(24, AdderStructure::balanced_tree, 6, p) == 2);
}

TEST_CASE("compare levels chain with the sequential Hamming: one or two levels fit its fourth cycle", "[hls]") {
    // Chain 23 x 0.6 = 13.8 ns (4 cycles of 4.375 = 17.5 ns); + 1 compare 14.4, + 2 compares 15.0 ns: still 4
    // (Table 3 rows 3 and 4: the unrolled minimum's extra level costs no cycle).
    const HammingTimingParams p = at_200_mhz(0.6);
    CHECK(hamming_and_compare_cycles(24, AdderStructure::sequential_chain, 1, p) == 4);
    CHECK(hamming_and_compare_cycles(24, AdderStructure::sequential_chain, 2, p) == 4);
    // 7 compares: 18.0 ns > 17.5 -> 5
    CHECK(hamming_and_compare_cycles(24, AdderStructure::sequential_chain, 7, p) == 5);
}

TEST_CASE("chained compares reject a negative delay or level count", "[hls]") {
    HammingTimingParams p = at_200_mhz(0.6);
    CHECK_THROWS_AS(hamming_and_compare_cycles(24, AdderStructure::balanced_tree, -1, p), std::invalid_argument);
    p.compare_select_delay_ns = -0.1;
    CHECK_THROWS_AS(hamming_and_compare_cycles(24, AdderStructure::balanced_tree, 1, p), std::invalid_argument);
}

TEST_CASE("hamming timing rejects a non-positive clock", "[hls]") {
    CHECK_THROWS_AS(hamming_latency_cycles(24, AdderStructure::balanced_tree, 0.0, 1.0, 1.0),
                    std::invalid_argument);
}

TEST_CASE("ceil_log2 on small values", "[hls]") {
    CHECK(ceil_log2(1) == 0);
    CHECK(ceil_log2(2) == 1);
    CHECK(ceil_log2(8) == 3);
    CHECK(ceil_log2(9) == 4);
}
