#pragma once
// Static HLS schedule of the Plen-Module stages: iteration depths and initiation intervals
// derived from the design and the operator latencies with the rules of model/hls/, and the
// cycle counts of one slice / one reference pixel for given trip counts. No SystemC: the
// stages (model/plen/*_stage.h) charge these cycles and add what the memories make them wait.
#include <cstdint>
#include <string>

#include "kernels/best_match.h"
#include "model/hls/ii.h"
#include "model/plen/plen_design.h"

namespace plensim::plen {

struct LoopTiming {
    bool pipelined = false;
    std::int64_t depth_cycles = 0;   // latency of one iteration
    hls::IIResult ii;                // when pipelined
    [[nodiscard]] std::int64_t latency(std::int64_t trip) const;   // HLS: depth + II (trip - 1)
    // Cycles of one slice of `length` iterations of a loop over the frame. Pipelined, the nest is
    // flattened: II per iteration, the pipeline's fill once, with the first slice. Not pipelined,
    // it is not (facts §8): each slice runs the inner loop and pays its entry and exit.
    [[nodiscard]] std::int64_t flattened_slice_cycles(std::int64_t length, bool first_slice, std::int64_t entry_exit_cycles) const;
    // The same loop over `slices` slices of `length` (HLS's latency of the whole frame).
    [[nodiscard]] std::int64_t frame_latency(std::int64_t slices, std::int64_t length, std::int64_t entry_exit_cycles) const;
};

struct StageSchedule {
    LoopTiming lens_loop;            // BS1pp
    LoopTiming pixel_classify;       // BS2pp
    LoopTiming census;               // BS1ct
    LoopTiming candidate;            // BS3bc (one pass over the candidates of one target)
    LoopTiming target;               // BS2bc
    std::int64_t candidate_trip = 0; // iterations of the candidate loop after unrolling
    int candidate_unroll = 1;        // candidates per iteration of it (the last may hold fewer)
    int target_unroll = 1;           // targets searched side by side (spatial parallelism on BS2bc)
    std::int64_t candidates_per_target = 0;   // M (Eq. 15)
    std::int64_t reference_fetch_cycles = 0;  // BS1bc: reference code + validity before the search
    std::int64_t invalid_pixel_cycles = 0;    // validity test of a pixel that is not searched
    std::int64_t loop_entry_exit_cycles = 2;  // facts §8: a loop that is not flattened, per execution
    // The entry's share of them, before the loop's first iteration (an odd count's extra cycle), and the exit's.
    [[nodiscard]] std::int64_t loop_entry_cycles() const { return (loop_entry_exit_cycles + 1) / 2; }
    [[nodiscard]] std::int64_t loop_exit_cycles() const { return loop_entry_exit_cycles - loop_entry_cycles(); }
    // A candidate loop that is not pipelined, in a target loop that is not either, runs as a state
    // machine: an iteration whose candidates all lie outside the target skips the states of its
    // guarded m_axi reads and compares and costs only its membership test (HLS reports such an
    // iteration's latency as a range; its maximum, with every read taken, is the depth).
    bool candidate_iterations_skip_outside = false;
    std::int64_t skipped_candidate_iteration_cycles = 0;
    // A candidate loop (one not unrolled into a pipelined target loop) with `candidate_trip_count:
    // target_span` runs only over the target's span, the first to the last iteration with a
    // candidate inside the target; an empty span skips the loop. Its bounds come from the
    // reference pixel's position and the target's centre (Eq. 12), and taking them is one compare
    // in each target iteration. HLS's maximum latency, the worst-case run, takes all M candidates.
    bool candidate_trip_spans_target = false;
    std::int64_t span_bounds_cycles = 0;   // ahead of the candidate loop in a target iteration
    // A pipelined target loop whose next targets start before the early-termination flag is known
    // (`early_termination_flag: overlapped`), over DDR or drained: the targets already started
    // when the flag stops the search, U_t in each of the ceil(depth / II) - 1 iterations started
    // since the stopping one. Over DDR they have issued their m_axi reads (all of them when
    // drained); only their compares are disabled.
    std::int64_t targets_in_flight_at_stop = 0;
    // `in_flight_targets_at_stop: drained` with an exiting loop: the pixel's search ends with the
    // last target it started, not at the stopping target's flag.
    bool in_flight_targets_drained = false;
    // The longest recurrence `early_termination_distance` divides (the flag's compare, or strictly
    // the whole target iteration): at 1 cycle, ceil(1 / distance) is 1 whatever the distance.
    int early_termination_recurrence_cycles = 0;
    LoopTiming depth;                // depth evaluation per pixel
    int hamming_cycles = 0;
    int census_buffer_banks = 1;
};

// Derives every loop's depth and II. `plan` gives the candidate offsets (bank conflicts of the
// census buffer follow from them), `image_width` the buffer geometry.
StageSchedule derive_schedule(const PlenDesign& design, const OperatorLatencies& ops, const SearchPlan& plan,
                              int slice_length_px);

// Cycles of the best-match loop nest for one reference pixel with its exact work counters
// (memories at their scheduled latency; DDR stalls are added by the stage).
std::int64_t best_match_pixel_cycles(const StageSchedule& s, const PixelWork& work);
// The trip counts of a pixel that searches all `plan_targets` targets (HLS's maximum latency, a
// predicated target loop): `work` with every target visited and the search never stopped.
PixelWork every_target_searched(std::size_t plan_targets, PixelWork work = {});

// Bank of a census-buffer element [slice][position] for the design's 2-D array_partition.
int census_buffer_bank(const BestMatchDesign& d, int slice_length, int slice, int position);
int census_buffer_banks(const BestMatchDesign& d, int slice_length);
// The slices factor of the census buffer's banks (1 unless partitioned cyclic or block), and the
// smallest C0 that holds `reach_slices` and is a multiple of it (`buffer_slices: auto`).
// Whether the census buffer is split into banks along both dimensions (cyclic or block partition).
bool census_buffer_banked(const BestMatchDesign& d);
int census_buffer_slices_factor(const BestMatchDesign& d);
int census_buffer_positions_factor(const BestMatchDesign& d);   // likewise along a slice
int smallest_census_buffer_slices(const BestMatchDesign& d, int reach_slices);
// Resource-bound II of reading the given candidates of one iteration from the census buffer:
// the busiest bank's accesses over its 2 ports (UG1399 "Array Partitioning").
hls::MemoryUse census_buffer_use(const PlenDesign& design, const std::vector<Candidate>& candidates, int slice_length,
                                 int bram_ports);

}  // namespace plensim::plen
