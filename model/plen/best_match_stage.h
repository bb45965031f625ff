#pragma once
// Best-match computation (BS1bc, BS2bc, BS3bc; Sections 5.2-5.3). For each reference pixel of a
// slice: the pixel loop fetches its code and validity, the target loop (temporal parallelism)
// and the candidate loop (spatial parallelism) search the targets, with trip counts from the
// kernel's exact work counters. With the census codes in DDR every candidate is an m_axi read
// whose latency beyond what HLS scheduled stalls the pipeline; in the BRAM buffer (Fig. 16) the
// port conflicts are already in the II. Data: kernels' SliceSearch, or IncrementalSearch per pixel where
// the fast path does not apply (both = best_match_pixel_reference).
#include <cstdint>
#include <vector>

#include <systemc>

#include "model/plen/frame_context.h"

namespace plensim::plen {

// census_storage = lens_buffer (BS1bc): the DDR runs of census codes the buffer of `lens` bursts in,
// one per row of the valid disc's bounding box (clipped to the frame), of the lens's own
// micro-image and then of its first `targets` targets of the plan that lie in the frame.
std::vector<byte_run> lens_fetch_runs(const frame_context& f, const MlaGeometry& geometry, int lens, int targets);
// The cycles HLS schedules for those bursts: the m_axi latency, then a cycle for each beat of
// `beat_bytes` the runs touch, the last one's into the buffer (the bursts' requests overlap the data).
std::int64_t lens_fetch_scheduled_cycles(const std::vector<byte_run>& runs, int maxi_latency_cycles, unsigned beat_bytes);

class best_match_stage : public sc_core::sc_module {
public:
    sc_core::sc_out<bool> busy;
    sc_core::sc_out<bool> stalled;   // waiting for memory data
    sc_core::sc_out<bool> blocked;   // waiting for room in the output channel (back-pressure)

    best_match_stage(sc_core::sc_module_name name, frame_context& frame, const sc_core::sc_event& start);

private:
    void run();
    void run_by_lens();   // census_storage = lens_buffer: lens by lens, after fetching its micro-image and targets
    // Reads `runs` (lens_fetch_runs) from DDR, all issued at `start`; returns when the last burst arrives.
    sc_core::sc_time fetch_runs(const std::vector<byte_run>& runs, const sc_core::sc_time& start);
    // The DDR census reads of one reference pixel, issued in their scheduled cycles: those of
    // `work`'s targets; the stage waits for the data of the first `compared_targets` only (the
    // others were started before the early-termination flag stopped the search).
    struct pixel_reads {
        std::uint64_t stall_cycles = 0;     // the pipeline waits for data HLS scheduled too early
        std::uint64_t skipped_cycles = 0;   // a rolled candidate loop's iterations with nothing to read
    };
    // The candidates of `work`'s targets that lie in their target micro-image (inside_), and the
    // cycles the candidate loop does not spend on the others (saved_before_ per iteration; the
    // total is returned): the iterations outside a spanning loop's range, and those a rolled loop
    // over DDR skips.
    std::uint64_t candidate_iterations(int x, int y, const PixelWork& work);
    // The same saving for a searched pixel whose codes are on chip (the DDR path takes it in
    // ddr_reads): only a loop over the targets' spans has one there.
    std::uint64_t on_chip_span_savings(int x, int y, const PixelWork& w, const PixelWork& timed);
    // One m_axi read of census words from DDR at `issue`, counted and checked against the words
    // written (frame_context::verify_census_readback); returns its completion.
    sc_core::sc_time read_census(std::uint64_t addr, std::uint64_t bytes, const sc_core::sc_time& issue);
    // The read of pixel (x, y)'s census word (code and lens label) at `issue`; returns the cycles its
    // data come later than HLS scheduled them (the m_axi latency after the request).
    std::uint64_t read_word_late_cycles(int x, int y, const sc_core::sc_time& issue);
    // The candidates' reads in the order of their scheduled cycles. The in-order pipeline stalls
    // where late data are used, the m_axi latency after the request: a read moves by the stalls
    // (the reference word's first) whose use lies at or before its own cycle, and its data are
    // late by what they miss of their use moved by every stall before it.
    pixel_reads ddr_reads(int x, int y, const PixelWork& work, int compared_targets, const sc_core::sc_time& pixel_start,
                          std::uint64_t reference_stall_cycles);
    frame_context& f_;
    const sc_core::sc_event& start_;
    // Per pixel, filled by candidate_iterations and read by ddr_reads:
    std::vector<std::uint8_t> inside_;          // candidate in its target micro-image
    std::vector<std::uint64_t> saved_before_;   // cycles not spent before each candidate-loop iteration
    std::vector<std::int64_t> origin_;          // the candidate a target's first iteration starts at
    // candidate_iterations' own scratch (a member so that its storage is reused pixel by pixel):
    std::vector<std::int64_t> span_trip_;       // iterations of a target's span
    std::vector<std::uint8_t> read_buffer_;     // read_census's data, checked against the words written (the search takes its codes from the kernels)
    // ddr_reads' scratch: a pixel's reads by scheduled cycle, and the stalls so far by use cycle.
    struct scheduled_read {
        std::uint64_t issue_cycle;
        int x, y;
        bool waited_for;   // its data are used (compared, or drained after a stop)
    };
    std::vector<scheduled_read> reads_;
    struct stall_at {
        std::uint64_t use_cycle, cycles;
    };
    std::vector<stall_at> stalls_;
};

}  // namespace plensim::plen
