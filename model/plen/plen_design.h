#pragma once
// Micro-architecture of the Plen-Module (paper Section 5, Table 3): how the hardware schedules
// the algorithm of kernels/. Filled from the `plen_module` section of a design file.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "kernels/params.h"
#include "model/hls/adder.h"
#include "model/hls/dsp.h"

namespace plensim::config {
class Config;
}

namespace plensim::plen {

enum class ScanOrder { row_major, column_major };        // slices are image rows or columns
const char* scan_order_name(ScanOrder s);                // the design file's word: row_major, column_major
enum class ImageLayout { row_major, column_blocks };     // Fig. 15a / 15b
const char* image_layout_name(ImageLayout l);            // the design file's word: row_major, column_blocks
// Where the target census codes live: DDR (one m_axi read per candidate), a local buffer of the
// target micro-images of one reference lens fetched from DDR in bursts (BS1bc "fetches the
// respective input data"), or the BRAM circular shift buffer of the whole frame (Fig. 16).
enum class CensusStorage { ddr, lens_buffer, bram };
const char* census_storage_name(CensusStorage s);   // the design file's word: ddr, lens_buffer, bram
enum class PartitionType { none, block, cyclic, complete };
const char* partition_type_name(PartitionType p);   // the design file's word: none, block, cyclic, complete
// How the target loop carries out the early termination of Section 5.2. `exit`: the loop leaves at
// the stop (a data-dependent break; its trip count is the targets the search visits). `predicated`:
// the loop has the plan's fixed trip count and the stop only disables the matching of the targets
// after it, which HLS's static schedule still charges an II each (no reads are issued for them).
enum class EarlyTermination { exit, predicated };
const char* early_termination_name(EarlyTermination e);   // the design file's word: exit, predicated

// When a pipelined target loop may start a target whose fate the early-termination flag decides.
// `overlapped`: before the flag of the target before it is known; the next targets' reads go out
// and the flag takes effect where their data meet the compare (the recurrence is the threshold
// compare alone: the next target's Hamming does not wait for the flag). `strict`: HLS's rule read literally: a loop's exit test is scheduled within its
// first II cycles (UG1448, HLS 200-878) and an m_axi read is not issued ahead of the decision that
// guards it, so the next target starts only once the flag is known, and the recurrence is the
// whole iteration. A predicated loop reading BRAM is not held (HLS may read a BRAM speculatively).
enum class FlagTiming { overlapped, strict };
const char* flag_timing_name(FlagTiming f);   // the design file's word: overlapped, strict

// What an exiting target loop does with the targets it started before the stop was known
// (`early_termination_flag: overlapped`). `drained`: HLS's rule for a pipelined loop of the pixel
// loop's body: an iteration once started runs to its end (all its reads issued), so the loop
// ends with the last of them, its depth after it started. `flushed`: the loop ends when the
// stopping target's flag is known, its depth after that target started; the targets started since
// have issued the reads their slots put before then and no more. That is close to a pixel and
// target loop flattened by hand into one pipelined loop that moves to the next pixel on the
// (stale) flag, where the next pixel's targets follow the stop's in-flight ones (docs/paper.md).
enum class InFlightAtStop { flushed, drained };
const char* in_flight_at_stop_name(InFlightAtStop f);   // the design file's word: flushed, drained

// The trip count of the candidate loop of one target (BS3bc). `target_span`: Section 5.3, "matching
// is performed within its physical boundaries", M being "the maximum number of pixels that can lie
// on an epipolar line": the loop runs from the first to the last candidate inside the target
// micro-image (Eq. 12) and not at all when none is; HLS's maximum latency takes M. `fixed`: every
// target runs all M candidates, those outside disabled. A candidate loop fully unrolled in a
// pipelined target loop is no loop and has no trip count.
enum class CandidateTripCount { target_span, fixed };
const char* candidate_trip_count_name(CandidateTripCount t);   // the design file's word: target_span, fixed

// One HLS loop of a stage.
struct LoopSchedule {
    bool pipelined = false;
    int target_ii = 0;                    // 0: derive as HLS does
    int unroll_factor = 1;                // spatial parallelisation (Section 5.3)
};

struct PreprocessingDesign {              // BS1pp (lens grid), BS2pp (per-pixel lens/validity)
    LoopSchedule lens_loop{true, 0, 1};
    LoopSchedule pixel_loop{true, 0, 1};
};

struct CensusDesign {                     // BS1ct
    LoopSchedule pixel_loop{true, 0, 1};
    PartitionType line_buffer_partition = PartitionType::complete;   // rows of the window line buffer
};

struct BestMatchDesign {                  // BS1bc, BS2bc, BS3bc
    CensusStorage census_storage = CensusStorage::bram;
    LoopSchedule target_loop{true, 0, 1};            // BS2bc
    LoopSchedule candidate_loop{false, 0, 1};        // BS3bc; unroll = M for full spatial parallelism
    hls::AdderStructure hamming = hls::AdderStructure::balanced_tree;   // Section 5.4, Fig. 14
    // Iterations between the target that produces the early-termination decision (Section 5.2) and
    // the first one that consumes it: 1 as written; 2 when the search checks the flag only at
    // distance-group boundaries (every group beyond l_n = 1 has >= 2 targets; HLS `dependence
    // distance=2`). The recurrence bound on the target loop's II is ceil(chain / distance): one
    // compare with the overlapped flag, the whole iteration with the strict one.
    int early_termination_distance = 1;
    EarlyTermination early_termination = EarlyTermination::exit;
    FlagTiming early_termination_flag = FlagTiming::overlapped;
    InFlightAtStop in_flight_targets_at_stop = InFlightAtStop::flushed;
    CandidateTripCount candidate_trip_count = CandidateTripCount::target_span;
    // Circular shift buffer of R x C0 census codes (Fig. 16) when census_storage = bram.
    int buffer_slices = 92;                          // C0 (paper: 4 micro-images of 23 px)
    // `buffer_slices: auto`: C0 = the slices this camera's targets reach and one more when it fits,
    // rounded up to a multiple of buffer_partition_slices_factor (resolved per frame, frame_context).
    bool buffer_slices_auto = false;
    std::string buffer_slices_origin;                // "file:line" of the value, for errors found per frame
    std::string buffer_partition_positions_factor_origin;   // "file:line", for report.json when the frame clamps it
    // array_partition of the 2-D buffer [slice][position]: one factor per dimension.
    PartitionType buffer_partition = PartitionType::cyclic;
    int buffer_partition_slices_factor = 1;
    int buffer_partition_positions_factor = 1;
    // `buffer_partition_*_factor: auto`: the banking for this camera and frame, chosen as the
    // fastest worst-case search, then the fewest BRAM_18K, among those that fit the device
    // (resolved per frame, frame_context; docs/plen-module.md).
    bool buffer_partition_slices_factor_auto = false;
    bool buffer_partition_positions_factor_auto = false;
    // `buffer_partition_fallback_auto`: when the given factors do not fit the device on this frame
    // (a large camera's long slices), bank as `auto` would instead; `buffer_partition_fell_back`
    // says the frame took it, `buffer_partition_given_factors` what the design gave (frame_context).
    bool buffer_partition_fallback_auto = false;
    bool buffer_partition_fell_back = false;
    std::pair<int, int> buffer_partition_given_factors{0, 0};
    // The design's positions factor when this frame's slices are shorter than it: the factor is
    // then taken as the slice's length (resolved per frame, frame_context); 0 when not.
    int buffer_partition_positions_factor_given = 0;
    bool validity_lut_in_bram = true;                // Section 5.5: validity lookup table
    // `validity_lut_in_bram: auto`: in BRAM when the design's buffers then fit the device, else in
    // DDR (resolved per frame, frame_context).
    bool validity_lut_auto = false;
};

struct DepthDesign {                      // depth evaluation, BS1de
    LoopSchedule pixel_loop{true, 0, 1};
};

struct MemoryDesign {                     // Section 5.5
    std::vector<int> image_hp_ports{0};   // S_AXI_HPn_FPD that read image blocks in parallel
    int output_hp_port = 0;               // the depth map's writes, and the census words' writes and reads when they are in DDR
    ImageLayout image_layout = ImageLayout::row_major;
    int block_columns = 32;               // width of a contiguous stripe for column_blocks (Fig. 15b)
    int data_width_bytes = 16;            // m_axi data width; 16 = widened to the 128-bit HP port (facts §4)
    int max_burst_beats = 16;             // m_axi max_read/write_burst_length (UG1399 default 16)
    int max_outstanding = 16;             // m_axi num_read/write_outstanding (UG1399 default 16)
};

struct PlenDesign {
    std::string name;
    std::string paper_section;            // which paragraph of the paper the design models
    double clock_mhz = 200.0;             // PL clock, read from the platform's clock.pl_clock_mhz (no design key; paper Section 6: 200 MHz)
    ScanOrder scan = ScanOrder::row_major;
    // `scan_order: auto`: the column scan of Section 5.5 (Fig. 16) when the buffers then fit the
    // device, else the row scan when they fit that way (frame_context.cpp).
    bool scan_auto = false;
    int channel_depth_slices = 2;         // depth of the match channel, best match -> depth (HLS dataflow default 2); the image and census channels follow the window and C0
    // Timing with worst-case trip counts: every pixel searches every target (as HLS's maximum
    // latency assumes), through the modelled memories. The data path is unchanged.
    bool worst_case_trip_counts = false;
    PreprocessingDesign preprocessing;
    CensusDesign census;
    BestMatchDesign best_match;
    DepthDesign depth;
    MemoryDesign memory;
    AlgorithmParams algorithm;            // what is computed (window, l_max, arithmetic)
    // Keys the design sets that this combination of its choices does not schedule (a target II of
    // a loop that is not pipelined, ...): "file:line: key 'k' has no effect: why". Warnings, not
    // errors, so that a sweep across the choices runs every point (report.json `design_notes`).
    std::vector<std::string> notes;
};

// Operator latencies of the HLS library at the PL clock, shared by every design (platform file,
// `hls_operators` section; calibrated, see docs/calibration-method.md).
struct OperatorLatencies {
    int bram_read_cycles = 2;             // bram.*: facts §2, 1 + the output register HLS enables
    int bram_ports = 2;                   // bram.port_count: UG573 true dual port
    int maxi_assumed_latency_cycles = 64; // facts §8: HLS schedules m_axi reads with 64 cycles
    int s_axilite_access_latency_cycles = 2;   // hls.*: the control registers' slave handshake (calibrated, L)
    int compare_cycles = 1;
    int float_divide_cycles = 16;
    int fixed_divide_cycles_per_bit = 1;
    int lens_grid_iteration_cycles = 12;  // BS1pp: centre, type and index of one lens
    int pixel_classify_iteration_cycles = 6;   // BS2pp: nearest-centre distance test of one pixel
    int loop_entry_exit_cycles = 2;       // facts §8: +1 entry, +1 exit per non-flattened loop
    hls::HammingTimingParams hamming{};
    hls::DspCosts dsp{};                  // DSP48E2 per operator instance (Table 3's DSP column)
};

PlenDesign plen_design_from_config(const config::Config& cfg);

// Whether the design file itself or the command line (a sweep's axis) sets `key`, not a file it
// includes: only such a key gets a "has no effect" note (an included file's key is that file's choice).
bool set_by_the_design_itself(const config::Config& c, const std::string& key);
OperatorLatencies operator_latencies_from_config(const config::Config& cfg);

}  // namespace plensim::plen
