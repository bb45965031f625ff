#include "model/plen/best_match_stage.h"

#include <algorithm>
#include <cmath>

#include "tlm/burst_rules.h"

namespace plensim::plen {
namespace {

// best_match_pixel_cycles depends only on whether the pixel is searched and on its target count:
// one entry per count (the frame has ~260 k pixels, the plan <= 255 targets).
class pixel_cycles_by_targets {
public:
    explicit pixel_cycles_by_targets(const StageSchedule& s, std::size_t targets) {
        PixelWork w;
        invalid_ = static_cast<std::uint64_t>(best_match_pixel_cycles(s, w));
        w.stop = StopReason::all_targets_searched;
        for (std::size_t t = 0; t <= targets; ++t) {
            w.targets_visited = static_cast<std::uint8_t>(t);
            searched_.push_back(static_cast<std::uint64_t>(best_match_pixel_cycles(s, w)));
        }
    }
    [[nodiscard]] std::uint64_t operator()(const PixelWork& w) const {
        return w.stop == StopReason::invalid_pixel ? invalid_ : searched_[w.targets_visited];
    }

private:
    std::uint64_t invalid_ = 0;
    std::vector<std::uint64_t> searched_;
};

// The targets a search that stops early still runs: the whole iteration of U_t targets side by
// side in which it stops (the loop leaves, or the flag is known, only after it), within the plan.
PixelWork whole_iterations(const PixelWork& w, const StageSchedule& s, std::size_t plan_targets) {
    PixelWork r = w;
    if (w.stop == StopReason::no_match_at_shorter) {
        const std::int64_t u = s.target_unroll;
        r.targets_visited = static_cast<std::uint8_t>(
            std::min<std::int64_t>(static_cast<std::int64_t>(plan_targets), (w.targets_visited + u - 1) / u * u));
    }
    return r;
}

// Past an early stop, the targets a pipelined target loop had started before the flag was known
// as well (StageSchedule::targets_in_flight_at_stop), within the plan.
PixelWork with_targets_in_flight(const PixelWork& w, const StageSchedule& s, std::size_t plan_targets) {
    PixelWork r = whole_iterations(w, s, plan_targets);
    if (w.stop == StopReason::no_match_at_shorter && s.targets_in_flight_at_stop > 0)
        r.targets_visited = static_cast<std::uint8_t>(std::min<std::int64_t>(
            static_cast<std::int64_t>(plan_targets), r.targets_visited + s.targets_in_flight_at_stop));
    return r;
}

// The trip counts a pixel is charged with: every target for every pixel with worst-case trip
// counts (as HLS's maximum latency assumes); the plan's fixed trip count for a searched pixel when
// the early termination is predicated instead of leaving the loop; past a stop, the targets in
// flight too where the loop drains them.
PixelWork charged_trips(const PixelWork& w, const PlenDesign& design, const StageSchedule& s, std::size_t plan_targets) {
    const bool predicated_search =
        design.best_match.early_termination == EarlyTermination::predicated && w.stop != StopReason::invalid_pixel;
    if (design.worst_case_trip_counts || predicated_search) return every_target_searched(plan_targets, w);
    return s.in_flight_targets_drained ? with_targets_in_flight(w, s, plan_targets) : w;
}

// The targets whose census codes may be read: those of the iterations run and, past an early
// stop, the targets the pipelined target loop had started before the flag was known; ddr_reads
// issues only the reads scheduled before the flag (all of a drained target's). A later
// predicated-off target issues no read.
PixelWork read_trips(const PixelWork& w, const PixelWork& timed, const PlenDesign& design, const StageSchedule& s,
                     std::size_t plan_targets) {
    if (design.worst_case_trip_counts) return timed;
    return with_targets_in_flight(w, s, plan_targets);
}

}  // namespace

best_match_stage::best_match_stage(sc_core::sc_module_name name, frame_context& frame, const sc_core::sc_event& start)
    : sc_module(name), busy("busy"), stalled("stalled"), blocked("blocked"), f_(frame), start_(start) {
    SC_HAS_PROCESS(best_match_stage);
    SC_THREAD(run);
}

std::uint64_t best_match_stage::candidate_iterations(int x, int y, const PixelWork& work) {
    const StageSchedule& s = f_.schedule;
    const MlaGeometry& g = f_.geometry;
    const MicroLens& ref = g.lenses[static_cast<std::size_t>(g.lens_of_pixel.at(x, y))];
    const std::int64_t unroll = std::max(1, s.candidate_unroll), m = static_cast<std::int64_t>(s.candidates_per_target);
    const std::int64_t trip = std::max<std::int64_t>(1, s.candidate_trip);
    const std::int64_t interval = s.candidate.pipelined ? s.candidate.ii.ii : s.candidate.depth_cycles;
    const int targets = work.targets_visited;

    // Which candidates lie in their target micro-image (Eq. 12): the validity lookup gates the
    // read, so only those are fetched.
    inside_.assign(static_cast<std::size_t>(targets * m), 0);
    for (int t = 0; t < targets; ++t) {
        const TargetPlan& tp = f_.plan.targets[static_cast<std::size_t>(t)];
        const int lens = g.lens_index({ref.lattice.a + tp.target.offset.a, ref.lattice.b + tp.target.offset.b});
        if (lens < 0) continue;
        for (std::size_t k = 0; k < tp.candidates.size(); ++k) {
            const int qx = x + tp.candidates[k].dx, qy = y + tp.candidates[k].dy;
            inside_[static_cast<std::size_t>(t * m) + k] =
                g.valid.contains(qx, qy) && g.valid.at(qx, qy) && g.lens_of_pixel.at(qx, qy) == lens;
        }
    }
    // Where each target's iterations start and how many it has. Over the span the loop runs from
    // the target's first candidate inside to its last (HLS unrolls a loop of variable bounds from
    // its lower bound, so an iteration holds U candidates from there); U_t targets side by side run
    // as many iterations as the longest of their spans. Otherwise every target runs all M.
    const bool worst = f_.design.worst_case_trip_counts;
    const bool spans = s.candidate_trip_spans_target && !worst;
    const bool skips = s.candidate_iterations_skip_outside && !worst;
    const std::int64_t groups = (targets + s.target_unroll - 1) / s.target_unroll;
    saved_before_.assign(static_cast<std::size_t>(groups * trip), 0);
    origin_.assign(static_cast<std::size_t>(targets), 0);
    if (!spans && !skips) return 0;   // the static schedule: every iteration of every target
    span_trip_.assign(static_cast<std::size_t>(targets), trip);
    if (spans)
        for (int t = 0; t < targets; ++t) {
            const auto begin = inside_.begin() + t * m, end = begin + m;
            const auto first = std::find(begin, end, 1);
            if (first == end) {
                span_trip_[static_cast<std::size_t>(t)] = 0;
                continue;
            }
            const auto last = std::find(std::make_reverse_iterator(end), std::make_reverse_iterator(first), 1);
            const std::int64_t lo = first - begin, hi = (last.base() - 1) - begin;
            origin_[static_cast<std::size_t>(t)] = lo;
            span_trip_[static_cast<std::size_t>(t)] = (hi - lo) / unroll + 1;
        }
    // Cycles saved before each iteration of the candidate loop of each group of U_t targets: the
    // iterations past the group's span that the loop does not run (an empty span skips the whole
    // loop), and those the state machine skipped (no candidate to read). HLS's maximum latency,
    // the worst-case run, takes every iteration and every branch.
    std::uint64_t saved = 0;
    for (std::int64_t group = 0; group < groups; ++group) {
        const std::int64_t t0 = group * s.target_unroll, t1 = std::min<std::int64_t>(targets, t0 + s.target_unroll);
        std::int64_t group_trip = 0;
        for (std::int64_t t = t0; t < t1; ++t) group_trip = std::max(group_trip, span_trip_[static_cast<std::size_t>(t)]);
        if (group_trip == 0) {   // nothing in the targets: the loop is not entered
            saved_before_[static_cast<std::size_t>(group * trip)] = saved;
            saved += static_cast<std::uint64_t>(s.candidate.latency(trip));
            continue;
        }
        if (spans) {
            ++f_.candidate_spans.loops_run;
            f_.candidate_spans.iterations_run += static_cast<std::uint64_t>(group_trip);
        }
        auto any_inside = [&](std::int64_t j) {
            for (std::int64_t t = t0; t < t1; ++t)
                for (std::int64_t u = 0; u < unroll; ++u) {
                    const std::int64_t k = origin_[static_cast<std::size_t>(t)] + j * unroll + u;
                    if (k < m && inside_[static_cast<std::size_t>(t * m + k)]) return true;
                }
            return false;
        };
        for (std::int64_t j = 0; j < trip; ++j) {
            saved_before_[static_cast<std::size_t>(group * trip + j)] = saved;
            if (j >= group_trip) saved += static_cast<std::uint64_t>(interval);
            else if (skips && !any_inside(j)) saved += static_cast<std::uint64_t>(s.candidate.depth_cycles - s.skipped_candidate_iteration_cycles);
        }
    }
    return saved;
}

std::uint64_t best_match_stage::on_chip_span_savings(int x, int y, const PixelWork& w, const PixelWork& timed) {
    if (!f_.schedule.candidate_trip_spans_target || w.stop == StopReason::invalid_pixel) return 0;
    // The iteration a search stops in runs as long as the longest span of its U_t targets.
    return candidate_iterations(x, y, whole_iterations(timed, f_.schedule, f_.plan.targets.size()));
}

sc_core::sc_time best_match_stage::read_census(std::uint64_t addr, std::uint64_t bytes, const sc_core::sc_time& issue) {
    read_buffer_.resize(bytes);
    ++f_.best_match_stats.transactions;
    f_.best_match_stats.bytes += bytes;
    const sc_core::sc_time done =
        f_.memory->transfer(f_.design.memory.output_hp_port, tlm::TLM_READ_COMMAND, addr, read_buffer_.data(), bytes, issue,
                            memory_master::credit_policy::book_ahead);
    f_.verify_census_readback(addr, read_buffer_.data(), bytes);
    return done;
}

std::uint64_t best_match_stage::read_word_late_cycles(int x, int y, const sc_core::sc_time& issue) {
    const sc_core::sc_time done = read_census(f_.census_word_addr(x, y), static_cast<std::uint64_t>(f_.census_code_bytes()), issue);
    // HLS scheduled the use of the data the m_axi latency after the request.
    const sc_core::sc_time scheduled = issue + f_.clock * static_cast<double>(f_.ops.maxi_assumed_latency_cycles);
    return done > scheduled ? f_.cycles(done - scheduled) : 0;
}

best_match_stage::pixel_reads best_match_stage::ddr_reads(int x, int y, const PixelWork& work, int compared_targets,
                                                          const sc_core::sc_time& pixel_start,
                                                          std::uint64_t reference_stall_cycles) {
    const StageSchedule& s = f_.schedule;
    const std::int64_t target_interval = s.target.pipelined ? s.target.ii.ii : s.target.depth_cycles;
    const std::int64_t candidate_interval = s.candidate.pipelined ? s.candidate.ii.ii : s.candidate.depth_cycles;
    const std::int64_t unroll = std::max(1, s.candidate_unroll), m = static_cast<std::int64_t>(s.candidates_per_target);
    const std::int64_t trip = std::max<std::int64_t>(1, s.candidate_trip);
    const int targets = work.targets_visited;
    pixel_reads r;
    r.stall_cycles = reference_stall_cycles;   // the in-order pipeline issues the rest that much later
    r.skipped_cycles = candidate_iterations(x, y, work);

    // Past an early stop a flushed loop ends when the stopping target's flag is known, its depth
    // after it started: the targets started since have issued the reads scheduled before then, and
    // no more. A drained loop runs them to their end, every read issued.
    const std::int64_t compared_groups = (compared_targets + s.target_unroll - 1) / s.target_unroll;
    // The target loop is entered after the reference fetch, and a rolled target iteration enters
    // its candidate loop after the span's bounds: one cycle each (facts §8: +1 entry, +1 exit).
    const std::int64_t targets_from = s.reference_fetch_cycles + s.loop_entry_cycles();
    const std::int64_t candidates_from = s.span_bounds_cycles + (s.target.pipelined ? 0 : s.loop_entry_cycles());
    const std::int64_t flag_known_cycle = targets_from + (compared_groups - 1) * target_interval + s.target.depth_cycles;

    reads_.clear();
    for (int t = 0; t < targets; ++t) {
        for (std::int64_t kk = 0; kk < m; ++kk) {
            if (!inside_[static_cast<std::size_t>(t * m + kk)]) continue;
            const TargetPlan& tp = f_.plan.targets[static_cast<std::size_t>(t)];
            const int qx = x + tp.candidates[static_cast<std::size_t>(kk)].dx, qy = y + tp.candidates[static_cast<std::size_t>(kk)].dy;
            // One m_axi port takes one address a cycle, so each read of an iteration has its own
            // slot: the U_t targets' U candidates, in order (the schedule's access spread), counted
            // from where the target's iterations start, after the span's bounds.
            const std::int64_t from_origin = kk - origin_[static_cast<std::size_t>(t)];
            const std::int64_t iteration = from_origin / unroll;
            const std::int64_t slot = (t % s.target_unroll) * unroll + from_origin % unroll;
            const std::uint64_t saved = saved_before_[static_cast<std::size_t>((t / s.target_unroll) * trip + iteration)];
            const std::uint64_t issue_cycle = static_cast<std::uint64_t>(
                targets_from + (t / s.target_unroll) * target_interval + candidates_from + iteration * candidate_interval + slot) -
                saved;
            if (!s.in_flight_targets_drained && t >= compared_targets && static_cast<std::int64_t>(issue_cycle) >= flag_known_cycle)
                break;   // flushed
            // A drained loop runs the targets started before the stop to their end: their data are used too.
            reads_.push_back({issue_cycle, qx, qy, t < compared_targets || s.in_flight_targets_drained});
        }
    }
    // Targets side by side in one iteration interleave their reads: the port takes them in cycle order.
    const auto by_cycle = [](const scheduled_read& a, const scheduled_read& b) { return a.issue_cycle < b.issue_cycle; };
    if (!std::is_sorted(reads_.begin(), reads_.end(), by_cycle)) std::stable_sort(reads_.begin(), reads_.end(), by_cycle);

    const auto latency = static_cast<std::uint64_t>(f_.ops.maxi_assumed_latency_cycles);
    const auto code_bytes = static_cast<std::uint64_t>(f_.census_code_bytes());
    stalls_.clear();
    std::size_t stalls_before_issue = 0;
    std::uint64_t stalled_before_issue = reference_stall_cycles;   // the reference word is used before any candidate's request
    for (const scheduled_read& read : reads_) {
        while (stalls_before_issue < stalls_.size() && stalls_[stalls_before_issue].use_cycle <= read.issue_cycle)
            stalled_before_issue += stalls_[stalls_before_issue++].cycles;
        const sc_core::sc_time issue = pixel_start + f_.clock * static_cast<double>(read.issue_cycle + stalled_before_issue);
        const sc_core::sc_time done = read_census(f_.census_word_addr(read.x, read.y), code_bytes, issue);
        // HLS scheduled the use the m_axi latency after the request; every stall so far moved it.
        const sc_core::sc_time use = pixel_start + f_.clock * static_cast<double>(read.issue_cycle + latency + r.stall_cycles);
        if (!read.waited_for || done <= use) continue;
        const std::uint64_t late = f_.cycles(done - use);
        r.stall_cycles += late;
        stalls_.push_back({read.issue_cycle + latency, late});
    }
    return r;
}

std::vector<byte_run> lens_fetch_runs(const frame_context& f, const MlaGeometry& g, int lens, int targets) {
    const MicroLens& ref = g.lenses[static_cast<std::size_t>(lens)];
    const auto code_bytes = static_cast<std::uint64_t>(f.census_code_bytes());
    const double r = g.valid_radius_px;
    std::vector<byte_run> runs;
    // The reference micro-image first (the pixels' own codes), then the targets'.
    for (int t = -1; t < targets; ++t) {
        int tl = lens;
        if (t >= 0) {
            const TargetPlan& tp = f.plan.targets[static_cast<std::size_t>(t)];
            tl = g.lens_index({ref.lattice.a + tp.target.offset.a, ref.lattice.b + tp.target.offset.b});
        }
        if (tl < 0) continue;
        const Vec2 c = g.lenses[static_cast<std::size_t>(tl)].centre_px;
        // The valid disc's bounding box, clipped to the frame; slice-major codes in DDR.
        const int x0 = std::max(0, static_cast<int>(std::ceil(c.x - r))), x1 = std::min(f.width - 1, static_cast<int>(std::floor(c.x + r)));
        const int y0 = std::max(0, static_cast<int>(std::ceil(c.y - r))), y1 = std::min(f.height - 1, static_cast<int>(std::floor(c.y + r)));
        if (x0 > x1 || y0 > y1) continue;
        // one run per slice: the box's positions along it
        const auto positions = static_cast<std::uint64_t>(f.row_major() ? x1 - x0 + 1 : y1 - y0 + 1);
        for (int s = f.row_major() ? y0 : x0, s1 = f.row_major() ? y1 : x1; s <= s1; ++s)
            runs.push_back({f.row_major() ? f.census_word_addr(x0, s) : f.census_word_addr(s, y0), positions * code_bytes});
    }
    return runs;
}

std::int64_t lens_fetch_scheduled_cycles(const std::vector<byte_run>& runs, int maxi_latency_cycles, unsigned beat_bytes) {
    if (runs.empty()) return 0;
    std::int64_t beats = 0;
    for (const byte_run& run : runs) beats += axi::beats_touched(run.addr, run.bytes, beat_bytes);
    return maxi_latency_cycles + beats;
}

sc_core::sc_time best_match_stage::fetch_runs(const std::vector<byte_run>& runs, const sc_core::sc_time& start) {
    sc_core::sc_time done = start;
    for (const byte_run& run : runs) done = std::max(done, read_census(run.addr, run.bytes, start));
    return done;
}

void best_match_stage::run_by_lens() {
    stage_stats& st = f_.best_match_stats;
    const int slices = f_.slice_count();
    const MlaGeometry& g = f_.geometry;
    // The codes are in DDR: wait until the census stage has written the frame.
    sc_core::sc_time t0 = sc_core::sc_time_stamp();
    f_.census_out.wait_for(slices);
    sc_core::sc_time census_done = sc_core::SC_ZERO_TIME;
    for (const sc_core::sc_time& t : f_.census_ready) census_done = std::max(census_done, t);
    wait_until(census_done);
    st.idle_cycles += f_.cycles_since(t0);
    const pixel_cycles_by_targets pixel_cycles(f_.schedule, f_.plan.targets.size());
    std::vector<std::vector<std::int32_t>> pixels_of_lens(g.lenses.size());
    for (std::size_t p = 0; p < g.lens_of_pixel.data.size(); ++p)
        pixels_of_lens[static_cast<std::size_t>(g.lens_of_pixel.data[p])].push_back(static_cast<std::int32_t>(p));
    for (std::size_t l = 0; l < g.lenses.size(); ++l) {
        // The lens's pixel loop, not flattened into the lens loop: +1 entry, +1 exit (facts §8).
        auto compute = static_cast<std::uint64_t>(f_.schedule.loop_entry_exit_cycles);
        int targets = 0;
        for (const std::int32_t p : pixels_of_lens[l]) {
            const int x = p % f_.width, y = p / f_.width;
            BestMatch& m = f_.matches.matches.data[static_cast<std::size_t>(p)];
            PixelWork& w = f_.matches.work.data[static_cast<std::size_t>(p)];
            if (f_.functional) {
                m = f_.functional->matches.matches.data[static_cast<std::size_t>(p)];
                w = f_.functional->matches.work.data[static_cast<std::size_t>(p)];
            } else {
                f_.search->search(x, y, m, w);
            }
            const PixelWork timed = charged_trips(w, f_.design, f_.schedule, f_.plan.targets.size());
            targets = std::max<int>(targets, read_trips(w, timed, f_.design, f_.schedule, f_.plan.targets.size()).targets_visited);
            compute += pixel_cycles(timed);
            compute -= on_chip_span_savings(x, y, w, timed);
            st.iterations += timed.targets_visited;
        }
        // BS1bc: the micro-image and the targets any pixel of this lens searches, then the search. The
        // burst loop takes the cycles HLS scheduled for it (busy) and waits for data that come later.
        const sc_core::sc_time fetch_start = sc_core::sc_time_stamp();
        const std::vector<byte_run> runs = lens_fetch_runs(f_, g, static_cast<int>(l), targets);
        const sc_core::sc_time fetched = fetch_runs(runs, fetch_start);
        const auto scheduled = static_cast<std::uint64_t>(lens_fetch_scheduled_cycles(
            runs, f_.ops.maxi_assumed_latency_cycles, static_cast<unsigned>(f_.design.memory.data_width_bytes)));
        spend_busy(busy, st, f_.clock, scheduled, 0);
        spend_stalled(stalled, st, f_, [&] { wait_until(fetched); });
        busy.write(true);
        sc_core::wait(f_.clock * static_cast<double>(compute));
        busy.write(false);
        st.busy_cycles += compute;
    }
    f_.match_out.set_capacity(0);   // the depth stage gets the frame when every lens is done
    f_.match_out.publish(slices);
    f_.census_out.release(slices);   // every lens is searched: no code in DDR is needed any more
    st.end_time = sc_core::sc_time_stamp();
}

void best_match_stage::run() {
    busy.write(false);
    stalled.write(false);
    blocked.write(false);
    sc_core::wait(start_);
    if (f_.design.best_match.census_storage == CensusStorage::lens_buffer) {
        f_.best_match_stats.start_time = sc_core::sc_time_stamp();
        run_by_lens();
        return;
    }
    stage_stats& st = f_.best_match_stats;
    st.start_time = sc_core::sc_time_stamp();
    const int slices = f_.slice_count(), length = f_.slice_length();
    const bool from_ddr = f_.design.best_match.census_storage == CensusStorage::ddr;
    sc_core::sc_time census_needed_at = sc_core::SC_ZERO_TIME;
    int census_seen = 0;
    const pixel_cycles_by_targets pixel_cycles(f_.schedule, f_.plan.targets.size());
    for (int s = 0; s < slices; ++s) {
        const int need = std::min(slices, s + f_.census_reach_forward + 1);
        sc_core::sc_time t0 = sc_core::sc_time_stamp();
        f_.census_out.wait_for(need);
        for (; census_seen < need; ++census_seen)
            census_needed_at = std::max(census_needed_at, f_.census_ready[static_cast<std::size_t>(census_seen)]);
        wait_until(census_needed_at);
        st.idle_cycles += f_.cycles_since(t0);
        spend_blocked(blocked, st, f_, [&] { f_.match_out.wait_for_space(s); });

        // Cycles of this slice so far, and how many of them have elapsed: with the codes in DDR the
        // stage keeps its local time close to the kernel's, computing (busy) and then waiting for
        // the m_axi data HLS scheduled too early (stalled) pixel by pixel.
        std::uint64_t compute = 0, stall = 0, compute_waited = 0, stall_waited = 0;
        auto catch_up = [&] {
            if (compute > compute_waited) spend_busy(busy, st, f_.clock, compute - compute_waited, 0);
            if (stall > stall_waited)
                spend_stalled(stalled, st, f_, [&] { sc_core::wait(f_.clock * static_cast<double>(stall - stall_waited)); });
            compute_waited = compute;
            stall_waited = stall;
        };
        if (f_.slice_search) f_.slice_search->search_slices(s, s + 1, f_.matches);   // = best_match on this slice
        // The pixel loop holds the target loop, whose trip count varies, so it is neither pipelined
        // nor flattened into the slice loop: +1 entry, +1 exit on every slice (facts §8).
        compute += static_cast<std::uint64_t>(f_.schedule.loop_entry_cycles());
        for (int i = 0; i < length; ++i) {
            const std::size_t p = f_.pixel_of(s, i);
            const int x = static_cast<int>(p % static_cast<std::size_t>(f_.width));
            const int y = static_cast<int>(p / static_cast<std::size_t>(f_.width));
            BestMatch& m = f_.matches.matches.data[p];
            PixelWork& w = f_.matches.work.data[p];
            if (f_.functional) {
                m = f_.functional->matches.matches.data[p];
                w = f_.functional->matches.work.data[p];
            } else if (f_.search) {
                f_.search->search(x, y, m, w);   // = best_match_pixel_reference (tests/kernels/test_best_match.cpp)
            }
            const PixelWork timed = charged_trips(w, f_.design, f_.schedule, f_.plan.targets.size());
            pixel_reads reads;
            if (from_ddr) {
                // With m_axi reads in flight the memories must see requests in time order (and forget
                // finished ones), so the stage catches up with the kernel before each pixel's reads.
                catch_up();
                const sc_core::sc_time pixel_start = sc_core::sc_time_stamp();
                // BS1bc: the pixel loop first reads the pixel's own census word in its first cycle, a
                // valid pixel for its code; an invalid one too unless the validity LUT in BRAM tells it.
                const bool reads_own_word =
                    timed.stop != StopReason::invalid_pixel || !f_.design.best_match.validity_lut_in_bram;
                const std::uint64_t reference_stall = reads_own_word ? read_word_late_cycles(x, y, pixel_start) : 0;
                if (timed.stop == StopReason::invalid_pixel) {
                    reads.stall_cycles = reference_stall;
                } else {
                    // The search waits only for the data of the targets it compares: those of the
                    // iterations it runs, the one it stops in whole.
                    reads = ddr_reads(x, y, read_trips(w, timed, f_.design, f_.schedule, f_.plan.targets.size()),
                                      f_.design.worst_case_trip_counts
                                          ? timed.targets_visited
                                          : whole_iterations(w, f_.schedule, f_.plan.targets.size()).targets_visited,
                                      pixel_start, reference_stall);
                }
                stall += reads.stall_cycles;
            } else {
                reads.skipped_cycles = on_chip_span_savings(x, y, w, timed);
            }
            compute += pixel_cycles(timed) - reads.skipped_cycles;   // the schedule takes every iteration
            st.iterations += timed.targets_visited;
        }
        compute += static_cast<std::uint64_t>(f_.schedule.loop_exit_cycles());
        catch_up();   // counts the slice's busy and stall cycles
        f_.match_out.publish(s + 1);
        // The slices no later reference reaches; with the codes in DDR the channel is unbounded and
        // this frees nothing, but its traced occupancy is then the same: the slices still searched.
        f_.census_out.release(std::max(0, s + 1 - f_.census_reach_back));
    }
    f_.census_out.release(f_.slice_count());   // the search is done with every slice
    st.end_time = sc_core::sc_time_stamp();
}

}  // namespace plensim::plen
