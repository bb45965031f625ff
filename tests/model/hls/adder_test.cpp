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
