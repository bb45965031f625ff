// Static schedule of the Plen-Module stages (model/plen/plen_schedule.h): depths and IIs follow
// the HLS rules of model/hls and the operator latencies; per-pixel cycles follow the loop nest.
#include <catch2/catch.hpp>

#include "kernels/best_match.h"
#include "model/plen/best_match_stage.h"
#include "model/config/config.h"
#include "model/plen/plen_design.h"
#include "model/plen/plen_schedule.h"

using namespace plensim;
using namespace plensim::plen;

namespace {

Calibration calib(double d, double rotation) {
    Calibration c;
    c.diameter_px = d;
    c.rotation_rad = rotation;
    c.lens_border_px = 1.0;
    c.lens_base_x = {std::cos(rotation), std::sin(rotation)};
    c.lens_base_y = {std::cos(rotation + M_PI / 3), std::sin(rotation + M_PI / 3)};
    c.lens_types[1].offset = c.lens_base_x;
    c.lens_types[2].offset = c.lens_base_x * -1.0;
    return c;
}

struct Setup {
    PlenDesign design;
    OperatorLatencies ops;
    SearchPlan plan;
    Setup(double d = 23.2, double rotation = M_PI / 2) {
        const Calibration c = calib(d, rotation);
        const LensLattice lattice(c, 512, 512);
        MlaGeometry g;
        g.diameter_px = d;
        g.lens_border_px = 1.0;
        plan = make_search_plan(lattice, g, design.algorithm);
        ops.hamming.adder_level_delay_ns = 0.6;
        ops.hamming.chain_delay_per_bit_ns = 0.6;
        ops.hamming.compare_select_delay_ns = 0.6;
    }
    StageSchedule schedule() const { return derive_schedule(design, ops, plan, 512); }
};

// Census codes in DDR (Table 3 rows 1-7) with the given best-match loops.
Setup census_in_ddr(LoopSchedule target_loop, LoopSchedule candidate_loop = {false, 0, 1}) {
    Setup s;
    s.design.best_match.census_storage = CensusStorage::ddr;
    s.design.best_match.target_loop = target_loop;
    s.design.best_match.candidate_loop = candidate_loop;
    return s;
}

// Column-major scan, pipelined target loop with the adder-tree Hamming, and a circular census buffer
// of 93 slices partitioned cyclic 32 x 32 (every candidate of a target in its own bank).
Setup column_major_cyclic_32x32() {
    Setup s;
    s.design.scan = ScanOrder::column_major;
    s.design.best_match.target_loop = {true, 0, 1};
    s.design.best_match.hamming = hls::AdderStructure::balanced_tree;
    s.design.best_match.buffer_slices = 93;
    s.design.best_match.buffer_partition = PartitionType::cyclic;
    s.design.best_match.buffer_partition_slices_factor = 32;
    s.design.best_match.buffer_partition_positions_factor = 32;
    return s;
}

}  // namespace

TEST_CASE("Census loop with a completely partitioned line buffer reaches II 1", "[plen_schedule]") {
    Setup s;
    s.design.census.line_buffer_partition = PartitionType::complete;
    CHECK(s.schedule().census.ii.ii == 1);
}

TEST_CASE("Census loop on an unpartitioned line buffer is port bound: (5 reads + 1 write) / 2 ports = II 3", "[plen_schedule]") {
    Setup s;
    s.design.census.line_buffer_partition = PartitionType::none;
    const StageSchedule sch = s.schedule();
    CHECK(sch.census.ii.ii == 3);
    CHECK(sch.census.ii.bound == hls::IIBound::memory_ports);
}

TEST_CASE("Adder-tree Hamming on 24 bits takes 1 cycle, the sequential chain 4 at 200 MHz", "[plen_schedule]") {
    // tree: 5 levels x 0.6 ns = 3 ns <= 5 ns x (1 - 0.125) = 4.375 ns -> 1 cycle
    // chain: 23 x 0.6 ns = 13.8 ns -> ceil(13.8 / 4.375) = 4 cycles
    Setup s;
    s.design.best_match.hamming = hls::AdderStructure::balanced_tree;
    CHECK(s.schedule().hamming_cycles == 1);
    s.design.best_match.hamming = hls::AdderStructure::sequential_chain;
    CHECK(s.schedule().hamming_cycles == 4);
}

TEST_CASE("Pipelined target loop: the overlapped flag carries one compare, so even the sequential Hamming keeps II 1", "[plen_schedule]") {
    Setup s;
    s.design.best_match.target_loop = {true, 0, 1};
    s.design.best_match.buffer_partition = PartitionType::complete;   // no port limit
    s.design.best_match.hamming = hls::AdderStructure::sequential_chain;
    const StageSchedule sch = s.schedule();
    // The next target's Hamming does not wait for the flag; only the threshold compare and the
    // "matched so far" it updates are carried: 1 cycle. The 23 chain steps + compares (14.4 ns over
    // the usable 4.375 ns: 4 cycles) lengthen the iteration, not the II.
    CHECK(sch.target.ii.ii == 1);
    CHECK(sch.target.ii.bound != hls::IIBound::recurrence);
    CHECK(sch.hamming_cycles == 4);
}

TEST_CASE("An unpartitioned census buffer serves the 22 unrolled candidates over 2 ports: II 11", "[plen_schedule]") {
    Setup s;
    s.design.best_match.target_loop = {true, 0, 1};
    s.design.best_match.buffer_partition = PartitionType::none;
    const StageSchedule sch = s.schedule();
    CHECK(sch.candidates_per_target == 22);
    CHECK(sch.target.ii.ii == 11);
    CHECK(sch.target.ii.bound == hls::IIBound::memory_ports);
}

TEST_CASE("A single-ported BRAM (bram.port_count 1) doubles the port-bound II: 22 candidates on 1 port, II 22", "[plen_schedule]") {
    Setup s;
    s.ops.bram_ports = 1;
    s.design.best_match.target_loop = {true, 0, 1};
    s.design.best_match.buffer_partition = PartitionType::none;
    const StageSchedule sch = s.schedule();
    CHECK(sch.target.ii.ii == 22);
    CHECK(sch.target.ii.bound == hls::IIBound::memory_ports);
}

TEST_CASE("A single-ported BRAM line buffer: (5 reads + 1 write) on 1 port, II 6", "[plen_schedule]") {
    Setup s;
    s.ops.bram_ports = 1;
    s.design.census.line_buffer_partition = PartitionType::none;
    CHECK(s.schedule().census.ii.ii == 6);
}

TEST_CASE("Without the BRAM output register a read takes 1 cycle and the census loop is 1 cycle shallower", "[plen_schedule]") {
    // census depth = BRAM read + compare + 1 (the bit shift): 2 + 1 + 1 = 4, and 1 + 1 + 1 = 3
    Setup s;
    const std::int64_t with_register = s.schedule().census.depth_cycles;
    s.ops.bram_read_cycles = 1;
    CHECK(with_register == 4);
    CHECK(s.schedule().census.depth_cycles == 3);
}

TEST_CASE("22 candidates unrolled by 4 run in 6 iterations of 4 candidates (the last holds 2)", "[plen_schedule]") {
    // ceil(22 / 4) = 6 iterations; candidate k is read in iteration k / 4 (0..5), not k / (22 / 6) = k / 3 (0..7)
    Setup s;
    s.design.best_match.target_loop = {false, 0, 1};   // a pipelined target loop would unroll it fully
    s.design.best_match.candidate_loop = {true, 0, 4};
    const StageSchedule sch = s.schedule();
    REQUIRE(sch.candidates_per_target == 22);
    CHECK(sch.candidate_trip == 6);
    CHECK(sch.candidate_unroll == 4);
}

TEST_CASE("Census codes in DDR: one m_axi read per candidate bounds the candidate loop at II 1 per read", "[plen_schedule]") {
    Setup s = census_in_ddr({false, 0, 1}, {true, 0, 2});   // two candidates per iteration -> 2 reads on one port
    const StageSchedule sch = s.schedule();
    CHECK(sch.candidate.ii.ii == 2);
    CHECK(sch.candidate_trip == 11);
    // depth = assumed m_axi latency 64 + 1 cycle for the second read to get the port + tree
    // Hamming (5 levels) and ceil(log2(3)) = 2 compares chained: 7 x 0.6 ns = 4.2 ns within the
    // usable 4.375 ns, 1 cycle
    CHECK(sch.candidate.depth_cycles == 66);
}

TEST_CASE("A pipelined target loop issues its 22 m_axi reads in the port's cycles 0-21, 21 cycles deeper than one read", "[plen_schedule]") {
    Setup s = census_in_ddr({true, 0, 1});
    s.design.best_match.hamming = hls::AdderStructure::sequential_chain;
    const StageSchedule sch = s.schedule();
    // One address a cycle on the one port: II 22, and the last read leaves 21 cycles after the
    // first (UG1399: each access gets its own port slot). Depth = 21 + the assumed m_axi latency
    // 64 + the sequential Hamming (23 x 0.6 ns) and the 6 compare levels of 22 candidates and the
    // threshold (3.6 ns) chained: 17.4 ns over the usable 4.375 ns, 4 cycles. 89 in all (Combination).
    CHECK(sch.target.ii.ii == 22);
    CHECK(sch.target.depth_cycles == 21 + 64 + 4);
}

TEST_CASE("With the strict early-termination flag a target loop reading DDR starts a target only when the one before it is done", "[plen_schedule]") {
    Setup s = census_in_ddr({true, 0, 1});
    s.design.best_match.hamming = hls::AdderStructure::sequential_chain;
    s.design.best_match.early_termination_flag = FlagTiming::strict;
    // The exit test of the next target needs this target's flag, which comes at the end of its
    // 89-cycle iteration (21 port slots + 64 + 4, the test above): II 89 instead of the port's 22.
    const StageSchedule sch = s.schedule();
    CHECK(sch.target.depth_cycles == 89);
    CHECK(sch.target.ii.ii == 89);
    CHECK(sch.target.ii.bound == hls::IIBound::recurrence);
    // Consumed two targets later: ceil(89 / 2) = 45.
    s.design.best_match.early_termination_distance = 2;
    CHECK(s.schedule().target.ii.ii == 45);
}

TEST_CASE("The strict flag leaves a predicated target loop on BRAM at II 1 and holds an exiting one for its depth", "[plen_schedule]") {
    Setup s = column_major_cyclic_32x32();
    s.design.best_match.early_termination_flag = FlagTiming::strict;
    // Predicated: the BRAM reads of a disabled target may go out regardless (HLS speculates them),
    // so only the flag's own chain (tree Hamming and one compare, 3.6 ns: 1 cycle) bounds the II.
    s.design.best_match.early_termination = EarlyTermination::predicated;
    CHECK(s.schedule().target.ii.ii == 1);
    // Exit: the exit test waits for the whole iteration, BRAM read 2 + the tree Hamming (5 levels)
    // and 6 compare levels chained (6.6 ns over the usable 4.375 ns: 2 cycles) = 4 cycles.
    s.design.best_match.early_termination = EarlyTermination::exit;
    const StageSchedule sch = s.schedule();
    CHECK(sch.target.depth_cycles == 4);
    CHECK(sch.target.ii.ii == 4);
}

TEST_CASE("Best-match cycles of a pixel follow the pipelined target loop: fetch + 2 + depth + II (T - 1)", "[plen_schedule]") {
    Setup s;
    s.design.best_match.target_loop = {true, 0, 1};
    s.design.best_match.buffer_partition = PartitionType::complete;
    const StageSchedule sch = s.schedule();
    // Fetch: the code and its validity, BRAM reads of 2 cycles side by side, then 1 compare = 3.
    CHECK(sch.reference_fetch_cycles == 3);
    // Depth: BRAM read 2 + the tree Hamming and its compare levels chained in 2 cycles (as in the
    // exit case above) = 4; registers (complete partition) and the overlapped flag allow II 1.
    CHECK(sch.target.depth_cycles == 4);
    CHECK(sch.target.ii.ii == 1);
    PixelWork w;
    w.stop = StopReason::no_match_at_shorter;
    w.targets_visited = 4;
    // 3 + 2 (loop entry and exit) + 4 + 1 x (4 - 1) = 12
    CHECK(best_match_pixel_cycles(sch, w) == 12);
    // An invalid pixel reads its validity only: 2 + 1 compare = 3, no loop.
    PixelWork invalid;
    CHECK(best_match_pixel_cycles(sch, invalid) == 3);
}

TEST_CASE("A cyclic 2-D partition that gives every candidate of a target its own bank reaches II 1", "[plen_schedule]") {
    const Setup s = column_major_cyclic_32x32();   // R5-like rotation: targets lie up and to the right
    const StageSchedule sch = s.schedule();
    CHECK(sch.target.ii.ii == 1);   // recurrence: tree Hamming and compare chained, 3.6 ns: 1 cycle
    CHECK(sch.target.ii.bound != hls::IIBound::memory_ports);
}

TEST_CASE("Cyclic banks follow the candidates' offsets modulo the factor, also on slices shorter than their spread", "[plen_schedule]") {
    // The design of the test above on a 40-px slice (a frame 40 px high, column-major): the targets'
    // candidates spread about 92 px across slices' positions, more than the slice holds. HLS maps the
    // index y + dy to bank (y + dy) mod 32 whatever the slice length, so the II stays at the recurrence
    // bound of 1 (the tree Hamming and compare chained), as on 512 px (it used to rise when positions
    // beyond the slice were clamped onto its end).
    const Setup s = column_major_cyclic_32x32();
    const StageSchedule short_slices = derive_schedule(s.design, s.ops, s.plan, 40);
    CHECK(short_slices.target.ii.ii == 1);
    CHECK(short_slices.target.ii.bound != hls::IIBound::memory_ports);
}

TEST_CASE("Section 5.4: the tree Hamming and the compare against the minimum take two clock cycles", "[plen_schedule]") {
    // The paper: "This implementation only requires two clock cycles to produce the results, which
    // includes [XOR, shift, sum of the set bits] and in the end a comparison to check if it is the
    // minimum distance". Chained at 0.6 ns a level: 5 adder levels and ceil(log2(22 + 1)) + 1 = 6
    // compare levels = 6.6 ns, over one usable period (4.375 ns) and within two.
    const Setup s = column_major_cyclic_32x32();
    const StageSchedule sch = s.schedule();
    REQUIRE(sch.candidate_unroll == 22);   // M = round(23.2 - 1), every candidate of a target at once
    CHECK(sch.target.depth_cycles - s.ops.bram_read_cycles == 2);
}

TEST_CASE("Two targets side by side in a rolled target loop share the m_axi port: the candidate loop's II doubles", "[plen_schedule]") {
    // Section 5.3 on BS2bc (Table 3 "BS2bc, Spatial"): codes in DDR, candidate loop pipelined and
    // unrolled x2, target loop rolled and unrolled x2: 2 candidates x 2 targets = 4 reads an
    // iteration on one m_axi port (one read a cycle), II 4 instead of the one target's 2.
    Setup s = census_in_ddr({false, 0, 2}, {true, 0, 2});
    const StageSchedule sch = s.schedule();
    CHECK(sch.candidate.ii.ii == 4);
    CHECK(sch.candidate.ii.bound == hls::IIBound::memory_ports);
    CHECK(sch.target_unroll == 2);
}

TEST_CASE("A rolled candidate loop over DDR skips the read of an iteration with no candidate in the target", "[plen_schedule]") {
    Setup s = census_in_ddr({false, 0, 1}, {false, 0, 1});
    const StageSchedule sch = s.schedule();
    // The state machine branches on the membership test (compare_cycles, 1) and skips the 64
    // scheduled m_axi cycles and the Hamming of a candidate outside the target.
    CHECK(sch.candidate_iterations_skip_outside);
    CHECK(sch.skipped_candidate_iteration_cycles == 1);
    // A read iteration: 64 + the tree Hamming and the compare chained in one cycle (3.6 ns).
    CHECK(sch.candidate.depth_cycles == 65);
}

TEST_CASE("A pipelined loop keeps its static schedule even for candidates outside the target", "[plen_schedule]") {
    Setup s = census_in_ddr({false, 0, 1}, {true, 0, 1});   // BS3bc pipelined (Table 3 row 3)
    CHECK_FALSE(s.schedule().candidate_iterations_skip_outside);
    s.design.best_match.candidate_loop = {false, 0, 1};
    s.design.best_match.target_loop = {true, 0, 1};      // the candidates unrolled in a pipelined target loop (row 2)
    CHECK_FALSE(s.schedule().candidate_iterations_skip_outside);
}

TEST_CASE("On chip a rolled candidate loop needs the label read beside the code and skips nothing", "[plen_schedule]") {
    Setup s;
    s.design.best_match.target_loop = {false, 0, 1};
    s.design.best_match.candidate_loop = {false, 0, 1};
    s.design.best_match.census_storage = CensusStorage::lens_buffer;
    CHECK_FALSE(s.schedule().candidate_iterations_skip_outside);
    s.design.best_match.census_storage = CensusStorage::bram;
    CHECK_FALSE(s.schedule().candidate_iterations_skip_outside);
}

TEST_CASE("An overlapped target loop over DDR has the targets of ceil(depth / II) - 1 iterations in flight at a stop", "[plen_schedule]") {
    Setup s = census_in_ddr({true, 0, 1});
    s.design.best_match.hamming = hls::AdderStructure::sequential_chain;
    StageSchedule sch = s.schedule();
    // 22 reads on the one port: II 22, depth 21 + 64 + 4 = 89, so targets start 22, 44, 66 and 88
    // cycles after the one whose flag stops the search, before that flag is known
    REQUIRE(sch.target.ii.ii == 22);
    REQUIRE(sch.target.depth_cycles == 89);
    CHECK(sch.targets_in_flight_at_stop == 4);
    // two targets an iteration: II 44, depth 43 + 64 + 4 = 111, two iterations of two targets each
    s.design.best_match.target_loop.unroll_factor = 2;
    sch = s.schedule();
    REQUIRE(sch.target.ii.ii == 44);
    REQUIRE(sch.target.depth_cycles == 111);
    CHECK(sch.targets_in_flight_at_stop == 4);
    s.design.best_match.target_loop.unroll_factor = 1;
    // strict: the next target waits for the flag
    s.design.best_match.early_termination_flag = FlagTiming::strict;
    CHECK(s.schedule().targets_in_flight_at_stop == 0);
    // codes on chip: the reads are BRAM reads, no m_axi transactions to issue
    s.design.best_match.early_termination_flag = FlagTiming::overlapped;
    s.design.best_match.census_storage = CensusStorage::bram;
    CHECK(s.schedule().targets_in_flight_at_stop == 0);
}

TEST_CASE("A candidate loop over the target's span takes its bounds in one compare a target", "[plen_schedule]") {
    // Section 5.3: matching "within its physical boundaries", M the most candidates an epipolar line
    // holds there. The rolled target loop's body: the bounds (compare_cycles, 1), then the candidate
    // loop, its entry and exit (2) and the flag's compare (1): with the loop pipelined at II 1 and
    // 65 cycles deep over DDR, 1 + (65 + 21) + 2 + 1 = 90 cycles for a target with all M inside.
    Setup s = census_in_ddr({false, 0, 1}, {true, 0, 1});
    s.design.best_match.candidate_trip_count = CandidateTripCount::target_span;
    const StageSchedule span = s.schedule();
    CHECK(span.candidate_trip_spans_target);
    REQUIRE(span.candidate.depth_cycles == 65);
    CHECK(span.target.depth_cycles == 90);
    // With the fixed trip count the loop runs all M candidates and needs no bounds: one cycle less
    s.design.best_match.candidate_trip_count = CandidateTripCount::fixed;
    const StageSchedule fixed = s.schedule();
    CHECK_FALSE(fixed.candidate_trip_spans_target);
    CHECK(fixed.target.depth_cycles == 89);
}

TEST_CASE("Candidates unrolled into a pipelined target loop form no loop and have no span", "[plen_schedule]") {
    Setup s = census_in_ddr({true, 0, 1});   // Table 3 rows 2, 6-8
    s.design.best_match.candidate_trip_count = CandidateTripCount::target_span;
    CHECK_FALSE(s.schedule().candidate_trip_spans_target);
}

TEST_CASE("A target-loop unroll factor above the number of targets unrolls the loop fully, as that number does", "[plen_schedule]") {
    // UG1399 "pragma HLS unroll": a factor at or above the trip count is a full unroll. The R5-like
    // plan has 18 targets: factors 18, 19 and 100 give one iteration of 18 targets, whose reads all
    // go through the one m_axi port, and no target is in flight at a stop (there is no next iteration).
    Setup s = census_in_ddr({true, 0, 18});
    REQUIRE(s.plan.targets.size() == 18);
    const StageSchedule full = s.schedule();
    for (int factor : {19, 100}) {
        s.design.best_match.target_loop.unroll_factor = factor;
        const StageSchedule over = s.schedule();
        CHECK(over.target_unroll == 18);
        CHECK(over.target.ii.ii == full.target.ii.ii);
        CHECK(over.target.depth_cycles == full.target.depth_cycles);
        CHECK(over.targets_in_flight_at_stop == 0);
    }
}

namespace {

// A census buffer of 4 slices of 8 positions, row-major, the target loop pipelined with the tree
// Hamming (its recurrence allows II 1), and a hand-made plan of `targets` with M candidates each.
StageSchedule banked_schedule(PartitionType partition, int slices_factor, int positions_factor, int target_unroll,
                              const std::vector<std::vector<Candidate>>& targets) {
    Setup s;
    s.design.best_match.census_storage = CensusStorage::bram;
    s.design.best_match.target_loop = {true, 0, target_unroll};
    s.design.best_match.hamming = hls::AdderStructure::balanced_tree;
    s.design.best_match.buffer_slices = 4;
    s.design.best_match.buffer_partition = partition;
    s.design.best_match.buffer_partition_slices_factor = slices_factor;
    s.design.best_match.buffer_partition_positions_factor = positions_factor;
    s.plan.targets.clear();
    for (const std::vector<Candidate>& c : targets) {
        TargetPlan t;
        t.candidates = c;
        s.plan.targets.push_back(t);
    }
    s.plan.candidates_per_target = static_cast<int>(targets.front().size());
    return derive_schedule(s.design, s.ops, s.plan, 8);
}

Candidate at(int dx, int dy) {
    Candidate c;
    c.dx = dx;
    c.dy = dy;
    return c;
}

}  // namespace

TEST_CASE("Two targets side by side on a banked census buffer load each bank with their own candidates only", "[plen_schedule]") {
    // Cyclic 2 x 2 banks, row-major (a slice is a row): bank = (row mod 2, column mod 2). Target A's
    // candidates (0, 0) and (2, 0) share a bank, target B's (1, 1) and (3, 1) share the diagonal one.
    // Side by side the busiest bank still holds 2 accesses, which its 2 ports take in one cycle: II 1
    // (adding the two targets' 2 accesses up, as for one m_axi port, would give 4 / 2 = II 2).
    const StageSchedule sch =
        banked_schedule(PartitionType::cyclic, 2, 2, 2, {{at(0, 0), at(2, 0)}, {at(1, 1), at(3, 1)}});
    CHECK(sch.target.ii.ii == 1);
    CHECK(sch.target.ii.bound != hls::IIBound::memory_ports);
}

TEST_CASE("Two targets side by side whose candidates meet in one bank share its ports", "[plen_schedule]") {
    // Both targets' candidates (0, 0), (2, 0) and (0, 2), (2, 2) lie in bank (0, 0): 4 accesses on
    // 2 ports, II 2.
    const StageSchedule sch =
        banked_schedule(PartitionType::cyclic, 2, 2, 2, {{at(0, 0), at(2, 0)}, {at(0, 2), at(2, 2)}});
    CHECK(sch.target.ii.ii == 2);
    CHECK(sch.target.ii.bound == hls::IIBound::memory_ports);
}

TEST_CASE("Block banks are analysed at every reference position: the II holds where the candidates bunch", "[plen_schedule]") {
    // Block banks of 4 positions along a row of 8 (positions factor 2, one slice block): candidates
    // at dx -1, 0, +1. A reference pixel at position 4 puts them in banks 0, 1, 1 (2 accesses at
    // most, II 1); at position 1 all three lie in bank 0: 3 accesses on 2 ports, II 2, which the
    // static schedule must hold for every pixel.
    const StageSchedule sch = banked_schedule(PartitionType::block, 1, 2, 1, {{at(-1, 0), at(0, 0), at(1, 0)}});
    CHECK(sch.target.ii.ii == 2);
    CHECK(sch.target.ii.bound == hls::IIBound::memory_ports);
}

TEST_CASE("Block banks: candidates beyond the slice's end are never read, so they do not pile into its end bank", "[plen_schedule]") {
    // Blocks of one position (positions factor 8 on a row of 8): candidates at dx -2, -1, 0 always
    // lie in three banks when all are inside the row (reference at positions 2 to 7): II 1. A
    // reference at position 0 would clamp all three onto position 0, but there two of them are
    // outside the frame and disabled, so that position does not bind the II.
    const StageSchedule sch = banked_schedule(PartitionType::block, 1, 8, 1, {{at(-2, 0), at(-1, 0), at(0, 0)}});
    CHECK(sch.target.ii.ii == 1);
    CHECK(sch.target.ii.bound != hls::IIBound::memory_ports);
}

TEST_CASE("A per-lens buffer's bursts are scheduled at the m_axi latency, then a beat a cycle", "[plen_schedule]") {
    // Two bounding rows of 15 codes of 4 B: from byte 8 of a 16 B beat the first touches 5 beats
    // (bytes 8-67), the aligned second 4 (60 B); HLS schedules 64 cycles of m_axi latency, then a
    // cycle for each of the 9 beats: 64 + 9 = 73 cycles.
    const std::vector<plen::byte_run> runs = {{0x1008, 60}, {0x2000, 60}};
    CHECK(plen::lens_fetch_scheduled_cycles(runs, 64, 16) == 64 + 5 + 4);
    // nothing to fetch (every micro-image outside the frame): no burst, no latency
    CHECK(plen::lens_fetch_scheduled_cycles({}, 64, 16) == 0);
}

TEST_CASE("Keys a design sets that its other choices leave unscheduled become notes naming the key and why", "[schedule]") {
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/07_hamm_distance.yaml");
    CHECK(plen_design_from_config(cfg).notes.empty());   // the paper's rows set no such key
    // Hamm_Distance: target loop pipelined (the candidate loop unrolled inside it), codes in DDR
    cfg.set_assignment("plen_module.best_match.candidate_loop.target_ii=2");
    cfg.set_assignment("plen_module.best_match.buffer_slices=5");
    cfg.set_assignment("plen_module.depth.pixel_loop.pipelined=false");
    cfg.set_assignment("plen_module.depth.pixel_loop.target_ii=3");
    const std::vector<std::string> notes = plen_design_from_config(cfg).notes;
    REQUIRE(notes.size() == 3);
    CHECK(notes[0] == "<command line>: key 'plen_module.best_match.candidate_loop.target_ii' has no effect: HLS fully unrolls the "
                      "candidate loop inside the pipelined target loop (plen_module.best_match.target_loop.pipelined: true)");
    CHECK(notes[1] == "<command line>: key 'plen_module.depth.pixel_loop.target_ii' has no effect: the loop is not pipelined "
                      "(plen_module.depth.pixel_loop.pipelined: false)");
    CHECK(notes[2] == "<command line>: key 'plen_module.best_match.buffer_slices' has no effect: the census codes are not in the "
                      "circular buffer (plen_module.best_match.census_storage: ddr)");
}

TEST_CASE("A candidate trip count set for a pipelined target loop is noted as without effect", "[schedule]") {
    // Combination: the target loop pipelined, so HLS unrolls all M = 22 candidates (docs/paper.md row 6).
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/06_combination.yaml");
    cfg.set_assignment("plen_module.best_match.candidate_trip_count=target_span");
    const std::vector<std::string> notes = plen_design_from_config(cfg).notes;
    REQUIRE(notes.size() == 1);
    CHECK(notes[0] == "<command line>: key 'plen_module.best_match.candidate_trip_count' has no effect: HLS fully unrolls the "
                      "candidate loop inside the pipelined target loop (plen_module.best_match.target_loop.pipelined: true)");
}

TEST_CASE("The early-termination flag's timing and distance set for a rolled target loop are noted as without effect", "[schedule]") {
    // BS3bc Temporal: the target loop rolled, one target after the other (docs/paper.md rows 3, 4).
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/03_bs3bc_temporal.yaml");
    cfg.set_assignment("plen_module.best_match.early_termination_flag=overlapped");
    cfg.set_assignment("plen_module.best_match.early_termination_distance=2");
    const std::vector<std::string> notes = plen_design_from_config(cfg).notes;
    REQUIRE(notes.size() == 2);
    CHECK(notes[0] == "<command line>: key 'plen_module.best_match.early_termination_flag' has no effect: the target loop is not "
                      "pipelined (plen_module.best_match.target_loop.pipelined: false)");
    CHECK(notes[1].find("key 'plen_module.best_match.early_termination_distance' has no effect") != std::string::npos);
}

TEST_CASE("What to do with the targets in flight at a stop is noted as without effect where none start past it", "[schedule]") {
    const std::string key = "plen_module.best_match.in_flight_targets_at_stop";
    auto notes_of = [&](const std::string& row, const std::vector<std::string>& more) {
        config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/" + row + ".yaml");
        cfg.set_assignment(key + "=drained");
        for (const std::string& m : more) cfg.set_assignment(m);
        return plen_design_from_config(cfg).notes;
    };
    // Row 2: the strict flag starts no target before the stop is known.
    const std::vector<std::string> strict = notes_of("02_bs2bc_temporal", {});
    REQUIRE(strict.size() == 1);
    CHECK(strict[0] == "<command line>: key '" + key + "' has no effect: no target starts before the stop is known "
                       "(plen_module.best_match.early_termination_flag: strict)");
    // Row 8: a predicated loop does not leave at the stop; row 3: a rolled target loop.
    CHECK(notes_of("08_memory_opt", {}).at(0).find("the loop does not leave at the stop") != std::string::npos);
    CHECK(notes_of("03_bs3bc_temporal", {}).at(0).find("the target loop is not pipelined") != std::string::npos);
    // Row 6 (overlapped, exiting): the key has its effect.
    CHECK(notes_of("06_combination", {}).empty());
}

TEST_CASE("A key inherited from an included file is no note: each Table 3 row carries the knobs of the rows before it", "[schedule]") {
    // Rows 3-5 inherit row 2's strict flag with a rolled target loop, rows 6-8 row 5's fixed trip
    // count with a pipelined one: the rows' own files set no key without effect.
    for (const char* row : {"01_bs1pp_bs2pp_bs1ct", "02_bs2bc_temporal", "03_bs3bc_temporal", "04_bs3bc_spatial", "05_bs2bc_spatial",
                            "06_combination", "07_hamm_distance", "08_memory_opt"}) {
        INFO(row);
        CHECK(plen_design_from_config(config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/" + row + ".yaml")).notes.empty());
    }
    // final.yaml sets buffer_slices and the banking fallback itself and inherits the banks from
    // 08_memory_opt.yaml: with the codes in DDR only its own two keys are noted.
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml");
    cfg.set_assignment("plen_module.best_match.census_storage=ddr");
    const std::vector<std::string> notes = plen_design_from_config(cfg).notes;
    REQUIRE(notes.size() == 2);
    CHECK(notes[0].find("final.yaml:") != std::string::npos);
    CHECK(notes[0].find("key 'plen_module.best_match.buffer_slices' has no effect") != std::string::npos);
    CHECK(notes[1].find("final.yaml:") != std::string::npos);
    CHECK(notes[1].find("key 'plen_module.best_match.buffer_partition_fallback_auto' has no effect") != std::string::npos);
}

TEST_CASE("Partition factors of a circular buffer partitioned completely are noted as without effect, with their file and line", "[schedule]") {
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/08_memory_opt.yaml");
    cfg.set_assignment("plen_module.best_match.buffer_partition=complete");
    const std::vector<std::string> notes = plen_design_from_config(cfg).notes;
    REQUIRE(notes.size() == 2);   // 08_memory_opt.yaml gives both factors (23 x 32)
    CHECK(notes[0].find("08_memory_opt.yaml:") != std::string::npos);
    CHECK(notes[0].find("key 'plen_module.best_match.buffer_partition_slices_factor' has no effect: the circular buffer is not "
                        "banked by factors (plen_module.best_match.buffer_partition: complete)") != std::string::npos);
    CHECK(notes[1].find("key 'plen_module.best_match.buffer_partition_positions_factor' has no effect") != std::string::npos);
}

TEST_CASE("A stripe width set for an image stored row by row is noted as without effect", "[schedule]") {
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/08_memory_opt.yaml");
    cfg.set_assignment("plen_module.memory.image_layout=row_major");   // 08_memory_opt.yaml sets block_columns: 32
    const std::vector<std::string> notes = plen_design_from_config(cfg).notes;
    REQUIRE(notes.size() == 1);
    CHECK(notes[0].find("08_memory_opt.yaml:") != std::string::npos);
    CHECK(notes[0].find("key 'plen_module.memory.block_columns' has no effect: the image is stored row by row "
                        "(plen_module.memory.image_layout: row_major)") != std::string::npos);
}

TEST_CASE("A fixed-point format set for a float32 depth is noted as without effect, both its keys", "[schedule]") {
    config::Config cfg = config::Config::load(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/07_hamm_distance.yaml");
    cfg.set_assignment("plen_module.algorithm.arithmetic=float32");   // 07_hamm_distance.yaml sets Q8.8
    const std::vector<std::string> notes = plen_design_from_config(cfg).notes;
    REQUIRE(notes.size() == 2);
    CHECK(notes[0].find("key 'plen_module.algorithm.fixed_integer_bits' has no effect: the depth is divided in float32 "
                        "(plen_module.algorithm.arithmetic: float32)") != std::string::npos);
    CHECK(notes[1].find("key 'plen_module.algorithm.fixed_fraction_bits' has no effect") != std::string::npos);
}

TEST_CASE("A frame loop's HLS latency: flattened when pipelined, else each slice's loop with its entry and exit", "[schedule]") {
    // facts §8: Lat = depth + II (trip - 1) over the whole frame when the nest is flattened; not
    // pipelined, trip x depth per slice + 1 entry + 1 exit. 160 slices of 128 at depth 19:
    LoopTiming pipelined;
    pipelined.pipelined = true;
    pipelined.depth_cycles = 19;
    pipelined.ii.ii = 1;
    CHECK(pipelined.frame_latency(160, 128, 2) == 19 + 1 * (160 * 128 - 1));
    LoopTiming rolled;
    rolled.depth_cycles = 19;
    CHECK(rolled.frame_latency(160, 128, 2) == 160 * (128 * 19 + 2));
    CHECK(rolled.flattened_slice_cycles(128, true, 2) == 128 * 19 + 2);
}
