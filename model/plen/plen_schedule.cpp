#include "model/plen/plen_schedule.h"

#include <algorithm>
#include <numeric>

#include "kernels/positive_mod.h"
#include "model/hls/loop.h"


namespace plensim::plen {
namespace {

// `body_cycles` is the iteration's chain from its first access to its result; when the body itself
// issues the accesses of `c` (not a sub-loop's), the ones that wait for a port slot lengthen it.
LoopTiming pipelined_loop(const LoopSchedule& sched, std::int64_t body_cycles, hls::IIConstraints c,
                          bool accesses_in_body = true) {
    LoopTiming t;
    t.pipelined = sched.pipelined;
    t.depth_cycles = body_cycles + (accesses_in_body ? hls::access_spread_cycles(c) : 0);
    c.target_ii = sched.target_ii;
    t.ii = sched.pipelined ? hls::derive_ii(c) : hls::IIResult{};
    return t;
}

// Sorted, each value once.
void sort_unique(std::vector<int>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace

bool census_buffer_banked(const BestMatchDesign& d) {
    return d.buffer_partition == PartitionType::cyclic || d.buffer_partition == PartitionType::block;
}

std::int64_t LoopTiming::latency(std::int64_t trip) const {
    if (trip <= 0) return 0;
    return pipelined ? hls::pipelined_loop_latency(trip, depth_cycles, ii.ii) : hls::sequential_loop_latency(trip, depth_cycles);
}

std::int64_t LoopTiming::flattened_slice_cycles(std::int64_t length, bool first_slice, std::int64_t entry_exit_cycles) const {
    if (!pipelined) return latency(length) + entry_exit_cycles;
    return ii.ii * length + (first_slice ? depth_cycles - ii.ii : 0);
}

std::int64_t LoopTiming::frame_latency(std::int64_t slices, std::int64_t length, std::int64_t entry_exit_cycles) const {
    if (slices <= 0 || length <= 0) return 0;
    return pipelined ? latency(slices * length) : slices * (latency(length) + entry_exit_cycles);
}

int census_buffer_banks(const BestMatchDesign& d, int slice_length) {
    switch (d.buffer_partition) {
        case PartitionType::none: return 1;
        case PartitionType::complete: return d.buffer_slices * slice_length;
        default: return d.buffer_partition_slices_factor * d.buffer_partition_positions_factor;
    }
}

int census_buffer_slices_factor(const BestMatchDesign& d) { return census_buffer_banked(d) ? d.buffer_partition_slices_factor : 1; }

int census_buffer_positions_factor(const BestMatchDesign& d) { return census_buffer_banked(d) ? d.buffer_partition_positions_factor : 1; }

int smallest_census_buffer_slices(const BestMatchDesign& d, int reach_slices) {
    const int factor = census_buffer_slices_factor(d);
    return (reach_slices + factor - 1) / factor * factor;
}

int census_buffer_bank(const BestMatchDesign& d, int slice_length, int slice, int position) {
    const int fs = d.buffer_partition_slices_factor, fp = d.buffer_partition_positions_factor;
    switch (d.buffer_partition) {
        case PartitionType::none: return 0;
        case PartitionType::complete: return slice * slice_length + position;
        case PartitionType::cyclic: return (slice % fs) * fp + position % fp;
        case PartitionType::block: {
            const int bs = (d.buffer_slices + fs - 1) / fs, bp = (slice_length + fp - 1) / fp;
            return (slice / bs) * fp + position / bp;
        }
    }
    return 0;
}

hls::MemoryUse census_buffer_use(const PlenDesign& design, const std::vector<Candidate>& candidates, int slice_length,
                                 int bram_ports) {
    const BestMatchDesign& d = design.best_match;
    if (d.buffer_partition == PartitionType::complete)   // registers: every access has its own
        return {"census_buffer", static_cast<int>(candidates.size()), static_cast<int>(std::max<std::size_t>(1, candidates.size()))};
    // The candidates' offsets along and across slices.
    std::vector<std::pair<int, int>> offsets;
    for (const Candidate& c : candidates) {
        const int along = design.scan == ScanOrder::row_major ? c.dy : c.dx;
        const int across = design.scan == ScanOrder::row_major ? c.dx : c.dy;
        offsets.emplace_back(along, across);
    }
    const int fp = d.buffer_partition_positions_factor;
    std::vector<int> per_bank(static_cast<std::size_t>(census_buffer_banks(d, slice_length)), 0);
    // The busiest bank's accesses for a reference pixel at (base_slice, base_pos).
    std::vector<int> touched;
    touched.reserve(offsets.size());
    auto busiest_at = [&](int base_slice, int base_pos) {
        int busiest = 0;
        touched.clear();
        for (const auto& [along, across] : offsets) {
            const int slice = positive_mod(base_slice + along, d.buffer_slices);
            // Cyclic banks follow the index modulo the factor, as HLS's analysis of "p + offset" does,
            // so the offset itself decides (a slice shorter than the candidates' spread must not pile
            // them onto its end). Block banks depend on where the pixel lies, clamped to the slice.
            const int pos = d.buffer_partition == PartitionType::cyclic ? positive_mod(base_pos + across, fp)
                                                                        : std::clamp(base_pos + across, 0, slice_length - 1);
            const int bank = census_buffer_bank(d, slice_length, slice, pos);
            int& n = per_bank[static_cast<std::size_t>(bank)];
            if (n == 0) touched.push_back(bank);
            busiest = std::max(busiest, ++n);
        }
        for (int b : touched) per_bank[static_cast<std::size_t>(b)] = 0;
        return busiest;
    };
    int busiest = 0;
    if (d.buffer_partition != PartitionType::block) {
        // Banks that follow the offsets (cyclic) or one bank (none): any reference pixel will do.
        busiest = busiest_at(d.buffer_slices / 2, slice_length / 2);
    } else {
        // Block banks depend on where the reference pixel lies, and a static II must hold for every
        // pixel. Only positions whose candidates all lie inside the slice count: near its ends the
        // candidates beyond it are outside the frame and never read, and clamping them onto the end
        // would pile them into one bank. Inside, candidate o lies in block floor((p + o) / B), so
        // which candidates share a block depends on p mod B only, and changes where some candidate
        // enters the next block, at p = -o mod B: the first inside position of each such residue,
        // and the first inside position itself, take every arrangement there is. A slice shorter
        // than the candidates' spread keeps the middle pixel, clamped.
        int lowest = 0, highest = 0;
        for (const auto& offset : offsets) {
            lowest = std::min(lowest, offset.second);
            highest = std::max(highest, offset.second);
        }
        const int first_inside = -lowest, last_inside = slice_length - 1 - highest;
        const int block_positions = (slice_length + fp - 1) / fp;
        std::vector<int> positions;
        if (first_inside > last_inside) positions.push_back(slice_length / 2);
        else {
            positions.push_back(first_inside);
            for (const auto& offset : offsets) {
                const int residue = positive_mod(-offset.second, block_positions);
                const int p = first_inside + positive_mod(residue - first_inside, block_positions);
                if (p <= last_inside) positions.push_back(p);
            }
        }
        sort_unique(positions);
        // Along the slices likewise, but the circular buffer is not periodic in the blocks (its last
        // block may be shorter, and it wraps): a candidate enters another block of slices at every
        // multiple of the block's slices, or where the buffer wraps; every slice where that is fewer.
        const int fs = d.buffer_partition_slices_factor;
        const int block_slices = (d.buffer_slices + fs - 1) / fs;
        std::vector<int> along;   // the candidates' distinct offsets along the scan (few: a target is a line)
        for (const auto& offset : offsets) along.push_back(offset.first);
        sort_unique(along);
        std::vector<int> slices;
        if (static_cast<std::int64_t>(fs + 2) * static_cast<std::int64_t>(along.size()) >= d.buffer_slices) {
            slices.resize(static_cast<std::size_t>(d.buffer_slices));   // as many boundaries as slices: every slice
            std::iota(slices.begin(), slices.end(), 0);
        } else {
            for (int k = 0; k <= fs; ++k)
                for (int a : along) slices.push_back(positive_mod(k * block_slices - a, d.buffer_slices));
            for (int a : along) slices.push_back(positive_mod(d.buffer_slices - a, d.buffer_slices));
            sort_unique(slices);
        }
        for (int base_slice : slices)
            for (int base_pos : positions) busiest = std::max(busiest, busiest_at(base_slice, base_pos));
    }
    // Expressed as the busiest bank's accesses over one bank's ports (all of them with one bank).
    return {census_buffer_banks(d, slice_length) > 1 ? "census_buffer (busiest bank)" : "census_buffer", busiest, bram_ports};
}

StageSchedule derive_schedule(const PlenDesign& design, const OperatorLatencies& ops, const SearchPlan& plan,
                              int slice_length_px) {
    StageSchedule s;
    const int bram = ops.bram_read_cycles;
    const int ports = ops.bram_ports;   // per BRAM (bank): true dual port unless the platform says 1

    // BS1pp / BS2pp: one lens, one pixel per iteration; the validity LUT takes one write per cycle.
    s.lens_loop = pipelined_loop(design.preprocessing.lens_loop, ops.lens_grid_iteration_cycles, {});
    hls::IIConstraints lut;
    lut.memories.push_back({"validity_lut", 1, ports});
    s.pixel_classify = pipelined_loop(design.preprocessing.pixel_loop, ops.pixel_classify_iteration_cycles, lut);

    // BS1ct: the window slides by one pixel; a new window column of `w` pixels enters per
    // iteration. With the line buffer's rows partitioned completely each row is its own memory
    // (1 read + 1 write per iteration on its ports); unpartitioned, the w reads and the write share them.
    const int w = design.algorithm.census_window;
    hls::IIConstraints ct;
    if (design.census.line_buffer_partition == PartitionType::complete) ct.memories.push_back({"line_buffer_row", 2, ports});
    else ct.memories.push_back({"line_buffer", w + 1, ports});
    // Depth: the window's BRAM read, its w * w - 1 compares side by side, and a cycle to register
    // the code (Section 5.4: the comparison results are buffered before the code goes on).
    constexpr int code_register_cycles = 1;
    s.census = pipelined_loop(design.census.pixel_loop, bram + ops.compare_cycles + code_register_cycles, ct);

    // Hamming distance (Section 5.4): XOR, population count, compare with the running minimum.
    const int bits = census_bits(w);
    s.hamming_cycles = hls::hamming_timing(bits, design.best_match.hamming, ops.hamming).cycles;
    s.candidates_per_target = plan.candidates_per_target;
    const BestMatchDesign& bm = design.best_match;
    const bool ddr = bm.census_storage == CensusStorage::ddr;
    const int read_latency = ddr ? ops.maxi_assumed_latency_cycles : bram;

    // BS3bc: pipelining the target loop fully unrolls the candidate loop (UG1399).
    const int m = plan.candidates_per_target;
    const int unroll = design.best_match.target_loop.pipelined ? m : std::clamp(bm.candidate_loop.unroll_factor, 1, m);
    s.candidate_trip = hls::unrolled_trip(m, unroll);
    s.candidate_unroll = unroll;

    // Ports of the census storage: one m_axi port, or the buffer's banks. An m_axi interface has one
    // read channel, so it reads "only at one location" at a time (UG1399 "M_AXI Bundles"): one read
    // address a cycle, each candidate word its own read (they lie on an epipolar line, not contiguous).
    s.census_buffer_banks = census_buffer_banks(bm, slice_length_px);
    const bool lens_buffer = bm.census_storage == CensusStorage::lens_buffer;
    auto memory_for = [&](int first, int count, const TargetPlan& tp) {
        if (ddr) return hls::MemoryUse{"m_axi_census", count, 1};
        if (lens_buffer) return hls::MemoryUse{"lens_buffer", count, ports};   // one unpartitioned BRAM
        const auto begin = tp.candidates.begin() + first;
        const auto end = tp.candidates.begin() + std::min(m, first + count);
        return census_buffer_use(design, std::vector<Candidate>(begin, end), slice_length_px, ports);
    };
    // Static analysis as HLS does it: the worst access group over every target.
    hls::MemoryUse worst{"census_buffer", 0, ports};
    int worst_ii = 0;
    auto keep_worst = [](hls::MemoryUse& kept, int& kept_ii, const hls::MemoryUse& use) {
        const int ii = hls::memory_bound_ii(use);
        if (ii > kept_ii) {
            kept_ii = ii;
            kept = use;
        }
    };
    for (const TargetPlan& tp : plan.targets)
        for (int first = 0; first < m; first += unroll) keep_worst(worst, worst_ii, memory_for(first, unroll, tp));
    // The Hamming distances of the unrolled candidates, their minimum and the running minimum:
    // ceil_log2(U + 1) compare levels after the population count, chained with it within clock
    // cycles as HLS chains operators (model/hls/adder.h).
    const int reduce_levels = hls::ceil_log2(unroll + 1);
    auto hamming_then_compares = [&](int levels) {
        return hls::hamming_and_compare_cycles(bits, design.best_match.hamming, levels, ops.hamming);
    };
    // Spatial parallelism on BS2bc (Section 5.3): U_t targets per iteration of the target loop, each
    // with its own candidate datapath but sharing the census storage's ports. In a rolled target
    // loop the U_t copies of the candidate loop run as one loop, so their reads share its II. HLS
    // merges loops of variable bounds only at equal trip counts (UG1399 loop_merge), so the loop it
    // merges has the constant bound M (`fixed`, Table 3's BS2bc Spatial); over the targets' spans
    // it is one loop written over the U_t targets, as long as their longest span.
    // A factor at or above the number of targets unrolls the loop fully (UG1399 "pragma HLS unroll").
    const int targets = std::max(1, static_cast<int>(plan.targets.size()));
    s.target_unroll = std::clamp(design.best_match.target_loop.unroll_factor, 1, targets);
    s.candidate_trip_spans_target = !bm.target_loop.pipelined && bm.candidate_trip_count == CandidateTripCount::target_span;
    // The U_t targets' accesses of one iteration share the ports: one m_axi port or one lens buffer
    // takes their sum; in the census buffer each access goes to the bank its offset gives, so the
    // busiest bank over the U_t targets' candidates together decides.
    hls::MemoryUse shared = worst;
    if (ddr || lens_buffer || s.target_unroll == 1) {
        shared.accesses_per_iteration *= s.target_unroll;
    } else {
        int shared_ii = 0;
        shared = {"census_buffer", 0, ports};
        for (std::size_t t0 = 0; t0 < plan.targets.size(); t0 += static_cast<std::size_t>(s.target_unroll))
            for (int first = 0; first < m; first += unroll) {
                std::vector<Candidate> together;
                for (std::size_t t = t0; t < std::min(plan.targets.size(), t0 + static_cast<std::size_t>(s.target_unroll)); ++t) {
                    const std::vector<Candidate>& c = plan.targets[t].candidates;
                    together.insert(together.end(), c.begin() + first, c.begin() + std::min(m, first + unroll));
                }
                keep_worst(shared, shared_ii, census_buffer_use(design, together, slice_length_px, ports));
            }
    }
    hls::IIConstraints cand;
    cand.memories.push_back(design.best_match.target_loop.pipelined ? worst : shared);
    cand.recurrences.push_back({"running minimum", ops.compare_cycles, 1});
    s.candidate = pipelined_loop(bm.candidate_loop, read_latency + hamming_then_compares(reduce_levels), cand);

    // BS2bc: U_t targets per iteration. Early termination (Section 5.2) makes the next target
    // depend on whether the search has matched so far. Overlapped, the next target's reads and
    // Hamming distances do not wait for that: the flag takes effect where its minimum meets the
    // compare, so what is carried from one iteration to the next is the threshold compare and the
    // "matched so far" it updates, one compare, as for a running minimum (UG1399, loop-carried
    // dependencies: only the carried path bounds the II). The strict flag adds its own recurrence below.
    hls::IIConstraints tgt;
    tgt.memories.push_back(shared);
    tgt.recurrences.push_back({"early-termination flag", ops.compare_cycles, bm.early_termination_distance});
    // A pipelined target loop issues the unrolled candidates' reads itself, so those waiting for a
    // port slot lengthen its iteration; a rolled one's body is the candidate loop, whose depth
    // already holds them.
    s.span_bounds_cycles = s.candidate_trip_spans_target ? ops.compare_cycles : 0;
    const std::int64_t target_depth =
        bm.target_loop.pipelined
            ? read_latency + hamming_then_compares(reduce_levels + 1) + hls::access_spread_cycles(tgt)
            : s.span_bounds_cycles + s.candidate.latency(s.candidate_trip) + ops.loop_entry_exit_cycles + ops.compare_cycles;
    // Strictly, the flag holds the next target until the whole iteration has produced it: the exit
    // test of `exit`, or the m_axi reads a predicated iteration issues only when enabled.
    const bool flag_holds_next_target =
        bm.early_termination_flag == FlagTiming::strict && bm.target_loop.pipelined &&
        (bm.early_termination == EarlyTermination::exit || ddr);
    if (flag_holds_next_target)
        tgt.recurrences.push_back(
            {"early-termination flag before the next target (strict)", static_cast<int>(target_depth), bm.early_termination_distance});
    for (const auto& r : tgt.recurrences)
        s.early_termination_recurrence_cycles = std::max(s.early_termination_recurrence_cycles, r.chain_latency_cycles);
    s.target = pipelined_loop(bm.target_loop, target_depth, tgt, /*accesses_in_body=*/false);
    // Reads from DDR go out for the targets started past a stop; on chip they cost time only when
    // the loop drains them.
    s.in_flight_targets_drained = bm.in_flight_targets_at_stop == InFlightAtStop::drained &&
                                  bm.early_termination == EarlyTermination::exit;
    if ((ddr || s.in_flight_targets_drained) && s.target.pipelined && !flag_holds_next_target)
        // The iterations started within one iteration's depth, U_t targets each, and no more than
        // the loop has after the first.
        s.targets_in_flight_at_stop =
            std::min<std::int64_t>((s.target.depth_cycles + s.target.ii.ii - 1) / s.target.ii.ii - 1,
                                   hls::unrolled_trip(targets, s.target_unroll) - 1) *
            s.target_unroll;

    // BS1bc: the reference code and its validity are fetched before the search.
    const int validity_latency = bm.validity_lut_in_bram ? bram : read_latency;
    s.reference_fetch_cycles = std::max(read_latency, validity_latency) + ops.compare_cycles;
    s.invalid_pixel_cycles = validity_latency + ops.compare_cycles;
    s.loop_entry_exit_cycles = ops.loop_entry_exit_cycles;
    // The membership of a candidate with the codes in DDR is known before its read (from the
    // target's centre, Eq. 12); on chip it is the label read beside the code, so nothing is skipped.
    s.candidate_iterations_skip_outside = ddr && !bm.candidate_loop.pipelined && !bm.target_loop.pipelined;
    s.skipped_candidate_iteration_cycles = s.candidate_iterations_skip_outside ? ops.compare_cycles : 0;

    const int divide = design.algorithm.arithmetic == DepthArithmetic::floating_point
                           ? ops.float_divide_cycles
                           : ops.fixed_divide_cycles_per_bit *
                                 (design.algorithm.fixed_point.integer_bits + design.algorithm.fixed_point.fraction_bits);
    s.depth = pipelined_loop(design.depth.pixel_loop, bram + divide + ops.compare_cycles, {});
    return s;
}

PixelWork every_target_searched(std::size_t plan_targets, PixelWork work) {
    work.targets_visited = static_cast<std::uint8_t>(plan_targets);
    work.stop = StopReason::all_targets_searched;
    return work;
}

std::int64_t best_match_pixel_cycles(const StageSchedule& s, const PixelWork& work) {
    if (work.stop == StopReason::invalid_pixel) return s.invalid_pixel_cycles;
    // The target loop's trip count varies per pixel, so it is not flattened into the pixel loop:
    // +1 entry, +1 exit (facts §8).
    return s.reference_fetch_cycles + s.loop_entry_exit_cycles +
           s.target.latency(hls::unrolled_trip(work.targets_visited, s.target_unroll));
}

}  // namespace plensim::plen
