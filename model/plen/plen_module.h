#pragma once
// The Plen-Module (Fig. 17): the HLS accelerator in the PL. AXI4-Lite control slave, an AXI4
// master per HP port it uses, an interrupt line, BRAM buffers, and the four dataflow stages of
// Fig. 8 (pre-processing, census, best match, depth evaluation) joined by slice channels.
#include <array>
#include <memory>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>

#include "model/trace/vcd_sink.h"
#include "model/plen/best_match_stage.h"
#include "model/plen/census_stage.h"
#include "model/plen/depth_stage.h"
#include "model/plen/frame_context.h"
#include "model/plen/plen_buffers.h"
#include "model/plen/plen_control.h"
#include "model/plen/plen_resources.h"
#include "model/plen/preprocessing_stage.h"
#include "model/platform/bram_array.h"
#include "tlm/payload_pool.h"
#include "tlm/resource_calendar.h"

namespace plensim::trace {
class tx_recorder;
}

namespace plensim::plen {

class plen_module;

struct plen_buffer {
    std::string name;
    std::unique_ptr<platform::bram_array> array;
    // The accelerator reaches its buffers directly; the array's bus port (for an AXI BRAM
    // controller) is tied off.
    std::unique_ptr<tlm_utils::simple_initiator_socket<plen_module>> bus_tie_off;   // null: bus port given out
};

class plen_module : public sc_core::sc_module, public memory_master {
public:
    using m_axi_socket = tlm_utils::simple_initiator_socket<plen_module>;
    std::array<std::unique_ptr<m_axi_socket>, 4> m_axi;   // to S_AXI_HPn_FPD; only the design's ports exist
    sc_core::sc_out<bool> interrupt;                        // to IRQ_F2P

    // Throws InputError when the design does not fit the frame (buffer smaller than the reach of
    // the targets, a port outside HP0..HP3).
    // budget: the device's BRAM_18K and flip-flops, for the design's `auto` choices (frame_context).
    plen_module(sc_core::sc_module_name name, const PlenDesign& design, const OperatorLatencies& ops,
                const Calibration& calibration, int width, int height, DeviceBudget budget = {});

    sc_core::sc_time transfer(int hp_port, tlm::tlm_command command, std::uint64_t addr, std::uint8_t* data,
                              std::uint64_t bytes, const sc_core::sc_time& start, credit_policy credits) override;
    sc_core::sc_time transfer_parallel(tlm::tlm_command command, const std::vector<segment>& segments,
                                       const sc_core::sc_time& start, credit_policy credits) override;

    tlm::tlm_target_socket<>& s_axi_control() { return control_.s_axi_control; }   // AXI4-Lite, from M_AXI_HPM0_FPD
    const frame_context& frame() const { return frame_; }
    // Before sc_start: reuse the frame's functional results (kernels/functional_cache.h).
    void use_functional_results(const FunctionalFrame* results) { frame_.functional = results; }
    const std::vector<plen_buffer>& buffers() const { return buffers_; }
    // The bus port of the buffer the APU reads results from through an AXI BRAM controller
    // (Section 6): the validity lookup table when it is in BRAM, else the match channel.
    tlm::tlm_target_socket<>& result_bram_port();
    const std::string& result_bram_name() const { return result_buffer_; }
    // Bytes per validity-LUT entry on the BRAM controller's bus; 0 when the design has no LUT in BRAM.
    unsigned validity_lut_entry_bytes() const;
    std::uint64_t bram18k() const;
    std::uint64_t register_bits() const;       // flip-flops of the buffers held in registers (complete partitions)
    DspUse dsp48e2() const;                    // DSP48E2 of the data path, per stage
    void trace(trace::vcd_sink* vcd);
    // Optional transaction trace (nullptr = off): each stage's busy and stall intervals on tracks of their own and
    // ap_start, ap_done and the interrupt as instants, observed from the same signals the VCD
    // shows. Call during elaboration (before sc_start).
    void record_transactions(trace::tx_recorder* recorder);

private:
    void controller();
    void add_buffer(const BufferSpec& spec);
    // One AXI4 burst of a transfer, booked through its port; returns its completion.
    sc_core::sc_time issue_burst(int hp_port, tlm::tlm_command command, const axi::burst& b, std::uint8_t* data,
                                 const sc_core::sc_time& start, credit_policy credits);
    std::string result_buffer_;

    frame_context frame_;
    // HLS m_axi adapter: at most `max_outstanding` reads and, apart from them, `max_outstanding`
    // writes in flight per port (num_read_outstanding, num_write_outstanding: two limits, UG1399).
    std::array<std::unique_ptr<axi::slot_pool>, 4> read_outstanding_, write_outstanding_;
    // Its address channels: one AR (AW) handshake per PL cycle, on the clock's edges.
    std::array<axi::reservation_calendar, 4> read_address_, write_address_;
    axi::payload_pool payloads_;   // the m_axi bursts' payloads, reused across bursts
    plen_control control_;
    sc_core::sc_event frame_start_;
    preprocessing_stage preprocessing_;
    census_stage census_;
    best_match_stage best_match_;
    depth_stage depth_;
    std::vector<plen_buffer> buffers_;
    sc_core::sc_signal<bool> busy_pp_{"busy_preprocessing"}, busy_ct_{"busy_census"}, busy_bm_{"busy_best_match"},
        busy_de_{"busy_depth"}, ap_start_{"ap_start"}, ap_done_{"ap_done"};
    sc_core::sc_signal<bool> stalled_ct_{"stalled_census"}, stalled_bm_{"stalled_best_match"}, stalled_de_{"stalled_depth"};
    sc_core::sc_signal<bool> blocked_ct_{"blocked_census"}, blocked_bm_{"blocked_best_match"};
    // Slices held by the image line buffer (0), the census channel (1) and the match channel (2),
    // each rising when the slice's data has arrived; booked only when traced.
    trace::timeline occupancy_trace_{3, 0};
    void observe_for_trace();   // the transaction-trace observer (a method spawned only when tracing)
    trace::tx_recorder* tx_ = nullptr;
    std::array<std::size_t, 4> tx_stage_tracks_{};
    std::array<std::size_t, 3> tx_stall_tracks_{};     // census, best_match, depth_evaluation
    std::array<std::size_t, 2> tx_blocked_tracks_{};   // census, best_match
    std::size_t tx_control_track_ = 0;
};

}  // namespace plensim::plen
