// II derivation: max(target, resource bound, recurrence bound) (facts §8, UG1399).
#include <catch2/catch.hpp>

#include "model/hls/ii.h"
#include "model/hls/partition.h"

using namespace plensim::hls;

TEST_CASE("four reads from one unpartitioned BRAM raise II to 2", "[hls]") {
    // 2 ports per true-dual-port BRAM (facts §2): ceil(4/2) = 2. UG1399: "Target II 1, Final II 2".
    IIConstraints c;
    c.target_ii = 1;
    c.memories = {memory_use("buf", {}, {0, 1, 2, 3}, 2)};
    const auto r = derive_ii(c);
    CHECK(r.ii == 2);
    CHECK(r.bound == IIBound::memory_ports);
    CHECK(r.describe() == "II=2 (memory ports: buf, 4 accesses/iteration over 2 ports)");
}

TEST_CASE("cyclic partition factor 2 restores II 1", "[hls]") {
    // a[4i..4i+3] cyclic 2 -> banks 0,1,0,1: 4 accesses over 2 banks x 2 ports -> ceil(4/4) = 1.
    IIConstraints c;
    c.memories = {memory_use("buf", {PartitionType::cyclic, 2, 1024}, {0, 1, 2, 3}, 2)};
    CHECK(derive_ii(c).ii == 1);
    CHECK(c.memories[0].ports_per_cycle == 4);
}

TEST_CASE("block partition does not help consecutive accesses", "[hls]") {
    // block 2 of 1024: elements 0..511 in bank 0, so a[0..3] all hit bank 0 -> ceil(4/2) = 2.
    IIConstraints c;
    c.memories = {memory_use("buf", {PartitionType::block, 2, 1024}, {0, 1, 2, 3}, 2)};
    CHECK(derive_ii(c).ii == 2);
}

TEST_CASE("uneven bank spread uses the busiest bank", "[hls]") {
    // cyclic 2, indices 0,2,4,1 -> bank 0 gets 3, bank 1 gets 1: ceil(3/2) = 2.
    const auto m = memory_use("buf", {PartitionType::cyclic, 2, 64}, {0, 2, 4, 1}, 2);
    CHECK(m.accesses_per_iteration == 3);
    CHECK(memory_bound_ii(m) == 2);
}

TEST_CASE("data-dependent indices get no benefit from partitioning", "[hls]") {
    const auto m = memory_use("buf", {PartitionType::cyclic, 4, 64}, {0, 1, 2, 3}, 2,
                              IndexKnowledge::data_dependent);
    CHECK(memory_bound_ii(m) == 2);
}

TEST_CASE("complete partition never bounds II", "[hls]") {
    const auto m = memory_use("regs", {PartitionType::complete, 0, 24}, {0, 1, 2, 3, 4, 5}, 2);
    CHECK(memory_bound_ii(m) == 1);
}

TEST_CASE("recurrence bound is ceil(chain latency / distance)", "[hls]") {
    IIConstraints c;
    c.recurrences = {{"early-termination flag", 3, 1}};
    const auto r = derive_ii(c);
    CHECK(r.ii == 3);
    CHECK(r.describe() == "II=3 (recurrence: early-termination flag, 3 cycles)");
    CHECK(recurrence_bound_ii({"acc", 5, 2}) == 3);  // ceil(5/2)
}

TEST_CASE("limited functional unit bounds II", "[hls]") {
    // pragma HLS allocation: 3 multiplies on 1 multiplier -> II 3.
    IIConstraints c;
    c.units = {{"mul", 3, 1}};
    CHECK(derive_ii(c).ii == 3);
    CHECK(derive_ii(c).bound == IIBound::functional_unit);
}

TEST_CASE("target II above every bound is kept and named", "[hls]") {
    IIConstraints c;
    c.target_ii = 4;
    c.recurrences = {{"acc", 2, 1}};
    const auto r = derive_ii(c);
    CHECK(r.ii == 4);
    CHECK(r.describe() == "II=4 (target)");
}

TEST_CASE("largest bound wins", "[hls]") {
    IIConstraints c;
    c.memories = {{"buf", 6, 2}};           // 3
    c.recurrences = {{"flag", 2, 1}};       // 2
    const auto r = derive_ii(c);
    CHECK(r.ii == 3);
    CHECK(r.source == "buf");
}

TEST_CASE("bank mapping for block and cyclic partitions", "[hls]") {
    // UG1399 array_partition: cyclic interleaves, block splits into contiguous ranges.
    CHECK(bank_of({PartitionType::cyclic, 4, 16}, 6) == 2);
    CHECK(bank_of({PartitionType::block, 4, 16}, 6) == 1);
    CHECK(bank_count({PartitionType::complete, 0, 24}) == 24);
}

TEST_CASE("invalid II inputs are rejected", "[hls]") {
    CHECK_THROWS_AS(memory_bound_ii({"m", 2, 0}), std::invalid_argument);
    CHECK_THROWS_AS(recurrence_bound_ii({"r", 2, 0}), std::invalid_argument);
}

TEST_CASE("an iteration's accesses beyond its ports' share wait for later cycles: the busiest memory's spread", "[hls]") {
    // 5 accesses on 2 ports take cycles 0, 0, 1, 1, 2: the last is 2 cycles after the first.
    // 22 reads on one m_axi port take cycles 0-21. The larger of the two spreads lengthens the iteration.
    IIConstraints c;
    c.memories.push_back({"line_buffer", 5, 2});
    CHECK(access_spread_cycles(c) == 2);
    c.memories.push_back({"m_axi", 22, 1});
    CHECK(access_spread_cycles(c) == 21);
    IIConstraints fits;
    fits.memories.push_back({"bank", 2, 2});   // both accesses in the first cycle
    CHECK(access_spread_cycles(fits) == 0);
    CHECK(access_spread_cycles(IIConstraints{}) == 0);
}
