#pragma once
// What the Plen-Module's stages share for one frame: the design, the static schedule, the data
// each stage produces (computed with kernels/), the dataflow channels between the stages and the
// m_axi master through which they reach DDR.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <systemc>
#include <tlm>

#include "kernels/best_match.h"
#include "kernels/census.h"
#include "kernels/functional_cache.h"
#include "kernels/incremental_search.h"
#include "kernels/calibration.h"
#include "kernels/lattice.h"
#include "model/plen/plen_design.h"
#include "model/plen/plen_schedule.h"
#include "model/plen/slice_channel.h"

namespace plensim::platform {
class bram_array;
}

namespace plensim::plen {

// The accelerator's AXI4 master interfaces (HLS m_axi), one per HP port it is wired to.
class memory_master {
public:
    virtual ~memory_master() = default;
    // How a burst waits for one of the adapter's outstanding slots. `book_ahead`: booked at once
    // for when the slot frees, the caller's thread does not wait (a pipeline whose schedule is
    // computed ahead, the best-match stage's census reads). `wait_for_credit`: the caller's thread
    // waits until the slot is free (and `start` has come), as a posting master's pipeline does when all its bursts are
    // in flight; so a long transfer never books the port and the DDR far ahead of the present,
    // where an earlier request of another master would find queue entries and banks taken.
    // The caller accounts the wait (its stage's stall).
    enum class credit_policy { book_ahead, wait_for_credit };
    // Transfers `bytes` at `addr` starting no earlier than absolute time `start`, split into AXI4
    // bursts (<= max_burst_beats, never across 4 KB). Returns the completion of the last burst.
    virtual sc_core::sc_time transfer(int hp_port, tlm::tlm_command command, std::uint64_t addr, std::uint8_t* data,
                                      std::uint64_t bytes, const sc_core::sc_time& start, credit_policy credits) = 0;
    // A part of a transfer through one HP port.
    struct segment {
        int hp_port;
        std::uint64_t addr;
        std::uint8_t* data;
        std::uint64_t bytes;
    };
    // Segments through several ports at once (Section 5.5). The ports issue in parallel, so their
    // bursts are booked in turn, each port's n-th burst before any port's (n+1)-th (a port's own
    // segments one after the other): booked a port's whole share at a time, a second port's first
    // read waited behind the first port's share in the DDR queue (docs/timing-model.md §6 item 11).
    // Returns the completion of the last burst.
    virtual sc_core::sc_time transfer_parallel(tlm::tlm_command command, const std::vector<segment>& segments,
                                               const sc_core::sc_time& start, credit_policy credits) = 0;
};

// A contiguous run of bytes in DDR, one m_axi transfer: {address, bytes}.
struct byte_run {
    std::uint64_t addr;
    std::uint64_t bytes;
};

// Busy, stall and idle time of one stage, and what it did (report and VCD).
struct stage_stats {
    std::string name;
    std::uint64_t busy_cycles = 0;     // computing
    std::uint64_t stall_cycles = 0;    // waiting for memory data (reads, or the last write response)
    std::uint64_t blocked_cycles = 0;  // waiting for room in its output channel (back-pressure)
    std::uint64_t idle_cycles = 0;     // waiting for input from the stage before it
    std::uint64_t iterations = 0;      // innermost-loop iterations issued
    std::uint64_t transactions = 0;    // memory transactions issued
    std::uint64_t bytes = 0;
    sc_core::sc_time start_time = sc_core::SC_ZERO_TIME;
    sc_core::sc_time end_time = sc_core::SC_ZERO_TIME;
    [[nodiscard]] double achieved_ii() const {
        return iterations ? static_cast<double>(busy_cycles) / static_cast<double>(iterations) : 0.0;
    }
};

// What the device offers the design's `auto` choices (0 = no limit).
struct DeviceBudget {
    unsigned bram18k = 0;               // BRAM_18K, for the banks, C0 and the validity LUT
    std::uint64_t register_bits = 0;    // flip-flops, for a completely partitioned (register) buffer's C0
};

struct frame_context {
    // budget: for `validity_lut_in_bram: auto`, `buffer_partition_*_factor: auto` and `buffer_slices: auto`
    // (no BRAM budget: the LUT stays in BRAM, the banks are the fastest, then the fewest BRAM_18K).
    frame_context(const PlenDesign& design, const OperatorLatencies& ops, const Calibration& calibration, int width,
                  int height, DeviceBudget budget = {});

    const OperatorLatencies ops;
    const Calibration calibration;
    const int width;
    const int height;
    // The camera's lens grid and the search it implies (kernels/): fixed by the calibration, and
    // what the design's `auto` choices are resolved against.
    LensLattice lattice;
    SearchPlan plan;
    const PlenDesign design;             // as requested, with its `auto` choices resolved
    const sc_core::sc_time clock;        // PL clock period

    // Slices along the scan order (Fig. 16: the buffer slides along slices).
    [[nodiscard]] bool row_major() const { return design.scan == ScanOrder::row_major; }
    [[nodiscard]] SliceAxis slice_axis() const { return row_major() ? SliceAxis::rows : SliceAxis::columns; }
    [[nodiscard]] int slice_count() const { return row_major() ? height : width; }
    [[nodiscard]] int slice_length() const { return row_major() ? width : height; }
    [[nodiscard]] int census_code_bytes() const { return census_word_bytes(design.algorithm.census_window); }
    // DDR address of pixel (x, y)'s census word: slice-major, as the census stage writes them.
    [[nodiscard]] std::uint64_t census_word_addr(int x, int y) const {
        const int slice = row_major() ? y : x, pos = row_major() ? x : y;
        return census_addr + (static_cast<std::uint64_t>(slice) * static_cast<std::uint64_t>(slice_length()) +
                              static_cast<std::uint64_t>(pos)) * static_cast<std::uint64_t>(census_code_bytes());
    }
    [[nodiscard]] std::size_t pixel_of(int slice, int position) const {
        return row_major() ? static_cast<std::size_t>(slice) * width + position
                           : static_cast<std::size_t>(position) * width + slice;
    }
    // Pixel (x, y)'s census word as the census stage writes it to DDR: its code and, above it,
    // its lens label (its validity).
    [[nodiscard]] std::uint64_t census_word_of(int x, int y) const;
    // Checks `bytes` read from DDR at `addr` (whole census words of the scratch) against the words
    // the census stage wrote there, and counts them in census_readback: the search takes its codes
    // from the kernels, so this is what shows that the words went through DDR and came back intact.
    void verify_census_readback(std::uint64_t addr, const std::uint8_t* data, std::uint64_t bytes);

    StageSchedule schedule;
    // Data (kernels/), filled by the stages as they run.
    MlaGeometry geometry;
    GreyImage image;                 // as read from DDR by the census stage
    Plane<CensusCode> census;
    std::unique_ptr<SliceCensus> slice_census;   // the census transform over the image as it arrives
    // Best-match search over the codes as they arrive: the vectorised slice search when the frame
    // suits it, otherwise the per-pixel search (one of the two is set).
    std::unique_ptr<SliceSearch> slice_search;
    std::unique_ptr<IncrementalSearch> search;
    // Functional results of this frame computed before (a timing-only re-simulation): the stages
    // take their data and trip counts from here instead of computing them. nullptr: compute.
    const FunctionalFrame* functional = nullptr;
    BestMatchResult matches;
    DepthMap depth;

    // Reach of the search along the scan axis: slices before/after the reference slice.
    int census_reach_back = 0;      // slices before the reference slice its candidates reach (within the frame)
    int census_reach_forward = 0;   // and after it
    // The slices the census buffer holds at once (C0's lower bound): back + forward + 1, at most the frame's.
    [[nodiscard]] int census_reach_slices() const;
    int window_half = 0;

    // Frame arguments from the control registers.
    std::uint64_t image_addr = 0;
    std::uint64_t depth_addr = 0;
    std::uint64_t census_addr = 0;   // DDR scratch for census codes when they live in DDR

    // Dataflow channels.
    slice_channel image_in{"image", 0};
    slice_channel geometry_out{"geometry", 0};
    slice_channel census_out{"census", 0};
    slice_channel match_out{"matches", 0};
    std::vector<sc_core::sc_time> image_ready;   // arrival of each image slice
    std::vector<sc_core::sc_time> census_ready;  // census slice usable by the best-match stage

    memory_master* memory = nullptr;
    platform::bram_array* validity_lut = nullptr;   // the Eq. 12 mask, in BRAM when the design keeps it there
    stage_stats preprocessing_stats{"preprocessing"}, census_stats{"census"}, best_match_stats{"best_match"},
        depth_stats{"depth_evaluation"};
    // A candidate loop over the targets' spans: the loops entered and the iterations they ran.
    struct candidate_span_stats {
        std::uint64_t loops_run = 0;
        std::uint64_t iterations_run = 0;
    } candidate_spans;
    // The census words read back from DDR (verify_census_readback): a word that differs from the
    // one written makes the run differ from the golden model.
    struct census_readback_stats {
        std::uint64_t words_checked = 0;
        std::uint64_t words_differing = 0;
    } census_readback;
    std::uint64_t bram18k = 0;       // BRAM_18K of the buffers of this design
    sc_core::sc_time last_write_done = sc_core::SC_ZERO_TIME;
    sc_core::sc_time started_at = sc_core::SC_ZERO_TIME;   // ap_start reached the control registers

    [[nodiscard]] std::uint64_t cycles(const sc_core::sc_time& t) const {
        return static_cast<std::uint64_t>(t / clock + 0.5);
    }
    // The cycles from `from` to now, as the difference of the two times' cycle numbers: a stage's
    // waits and busy spans then add up to its end cycle minus its start cycle exactly, where each
    // interval rounded apart could gain a cycle (at clocks whose edges the DDR's data miss).
    [[nodiscard]] std::uint64_t cycles_since(const sc_core::sc_time& from) const {
        return cycles(sc_core::sc_time_stamp()) - cycles(from);
    }
};

// Entry of the validity lookup table for pixel p (row-major): 0 when invalid (Eq. 12), else lens + 1.
inline std::uint64_t pixel_class(const MlaGeometry& g, std::size_t p) {
    return g.valid.data[p] ? static_cast<std::uint64_t>(g.lens_of_pixel.data[p]) + 1 : 0;
}

// A stage spends `cycles` computing `iterations` innermost iterations: busy on its trace signal,
// time advanced, counted.
inline void spend_busy(sc_core::sc_out<bool>& busy, stage_stats& st, const sc_core::sc_time& clock, std::uint64_t cycles,
                       std::uint64_t iterations) {
    busy.write(true);
    sc_core::wait(clock * static_cast<double>(cycles));
    busy.write(false);
    st.busy_cycles += cycles;
    st.iterations += iterations;
}

// The stage waits (`wait_for_it`) with `level` high meanwhile; the time, in whole cycles, adds to `cycles`.
template <typename WaitForIt>
void spend_waiting(sc_core::sc_out<bool>& level, std::uint64_t& cycles, const frame_context& f, WaitForIt&& wait_for_it) {
    const sc_core::sc_time t0 = sc_core::sc_time_stamp();
    level.write(true);
    wait_for_it();
    level.write(false);
    cycles += f.cycles_since(t0);
}

// Waiting for memory (its data, or a free outstanding write of the m_axi adapter): the stage's
// `stalled` signal, its stall cycles.
template <typename WaitForIt>
void spend_stalled(sc_core::sc_out<bool>& stalled, stage_stats& st, const frame_context& f, WaitForIt&& wait_for_it) {
    spend_waiting(stalled, st.stall_cycles, f, std::forward<WaitForIt>(wait_for_it));
}

// Waiting for room in the output channel (the next stage is behind): `blocked`, blocked cycles.
template <typename WaitForIt>
void spend_blocked(sc_core::sc_out<bool>& blocked, stage_stats& st, const frame_context& f, WaitForIt&& wait_for_it) {
    spend_waiting(blocked, st.blocked_cycles, f, std::forward<WaitForIt>(wait_for_it));
}

// Waits until absolute time t (no-op when t is not in the future).
inline void wait_until(const sc_core::sc_time& t) {
    if (t > sc_core::sc_time_stamp()) sc_core::wait(t - sc_core::sc_time_stamp());
}

}  // namespace plensim::plen
