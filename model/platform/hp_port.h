// One PL->PS high-performance port, S_AXI_HPn_FPD, through the AXI FIFO interface (AFI)
// (UG1085 "PL-PS Interface Specifics", "AXI Interface Programming"; facts §4).
//
// s_axi (PL side, AXI4, 128 bit @ 200 MHz) --> [command queues, slicing, FIFOs, CDC] --> m_axi_ps (AXI3, to the
// axi_interconnect). Per PL command:
//   accept : a read/write command-queue entry (8 deep) is held until the command completes
//   slice  : the burst is cut into <= 16-beat AXI3 bursts (burst_rules.h slice_burst) of the PS
//            side's 128-bit beats: narrow PL beats are packed into them when the burst is
//            modifiable (AxCACHE[1], "upsizing"), else each takes a PS beat ("expansion", facts §4)
//   issue  : per slice an issuing credit (min(issuing capability, data FIFO / slice)), one
//            address command per PL cycle, then the AFI/CDC/switch latency
//   data   : reads stream back over the PL R channel at 1 beat per PL cycle; writes first move
//            their beats over the W channel (1 beat/cycle) into the write FIFO
//   done   : reads at the last R beat; writes when BRESP returns from the DDR controller
//            (no early BRESP, UG1085)
//   order  : responses of one AXI ID return in issue order (AXI ordering; an HLS m_axi adapter
//            drives one ID), and a command of an ID not in flight waits while max_ids IDs are
//            (tlm/id_ordering.h)
#pragma once

#include <cstdint>
#include <string>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include "model/trace/vcd_sink.h"
#include "model/trace/timeline.h"
#include "tlm/id_ordering.h"
#include "tlm/payload_pool.h"
#include "tlm/resource_calendar.h"

namespace plensim::trace {
class tx_recorder;
}

namespace plensim::platform {

// The PS side of every HP port is 128 bit (facts §4), whatever the PL side's width.
inline constexpr unsigned hp_ps_side_width_bytes = 16;

struct hp_port_params {
  double clock_mhz = 200.0;                 // facts §10 hp.clk (PL clock of the design)
  unsigned data_width_bytes = 16;           // facts §4: 128-bit PL data width
  unsigned read_cmd_queue_depth = 8;        // facts §4: 8-deep read command queue, acceptance 8
  unsigned write_cmd_queue_depth = 8;       // facts §4: 8-deep write command queue
  unsigned max_ids = 8;                     // facts §4: <= 8 unique IDs in flight per channel
  unsigned issuing_capability = 16;         // facts §4: programmable up to 16
  unsigned read_fifo_beats = 128;           // facts §4: 128 x 128-bit read data FIFO
  unsigned write_fifo_beats = 128;          // facts §4: 128 x 128-bit write data FIFO
  unsigned ps_max_burst_beats = 16;         // facts §4: AXI3 bursts inside the PS
  // AFI + CDC + switch latency, PL cycles each way. Calibration candidate (facts §4 is L:
  // ~150 ns idle first-beat read latency, CDC 2-3 PL clocks each way + switch).
  unsigned afi_request_latency_cycles = 8;
  unsigned afi_response_latency_cycles = 8;
};

struct hp_port_stats {
  std::uint64_t read_transactions = 0, write_transactions = 0;  // PL commands
  std::uint64_t ps_bursts = 0;                                  // AXI3 slices issued
  std::uint64_t bytes_read = 0, bytes_written = 0;
  std::uint64_t read_busy_cycles = 0, write_busy_cycles = 0;    // R / W data channel beats (PL side)
  std::size_t max_outstanding_reads = 0, max_outstanding_writes = 0;  // PL commands in flight
  sc_core::sc_time accept_wait_total = sc_core::SC_ZERO_TIME;   // arrival to acceptance: a command-queue entry, its ID admitted (max_ids), the PL edge
  // Responses held back behind an earlier response of the same ID, and for how long in total.
  std::uint64_t responses_held_for_order = 0;
  sc_core::sc_time order_hold_total = sc_core::SC_ZERO_TIME;
};

class hp_port : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket_optional<hp_port> s_axi;  // from the PL master (accelerator m_axi); may be unused
  tlm_utils::simple_initiator_socket<hp_port> m_axi_ps;  // to the PS interconnect (XPI)

  hp_port(sc_core::sc_module_name name, hp_port_params params = {});

  const hp_port_params& params() const { return p_; }
  const hp_port_stats& stats() const { return stats_; }
  sc_core::sc_time cycle() const { return cycle_; }
  // Optional VCD hooks (nullptr = off): PL reads/writes outstanding (accepted, not yet complete),
  // each change at its own time.
  void trace(trace::vcd_sink* vcd);
  // Optional transaction trace (nullptr = off): one slice per PL command on the "read" / "write"
  // tracks of this port, from the command-queue accept to completion.
  void record_transactions(trace::tx_recorder* recorder);

 private:
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  unsigned transport_dbg(tlm::tlm_generic_payload& gp);

  hp_port_params p_;
  sc_core::sc_time cycle_;
  axi::slot_pool rd_cmd_queue_, wr_cmd_queue_;    // PL-side acceptance
  axi::slot_pool rd_credits_, wr_credits_;        // PS-side issuing capability
  axi::id_ordering rd_order_, wr_order_;          // per-ID response order and the ID limit
  axi::reservation_calendar ar_chan_, aw_chan_;   // one address command per PL cycle
  axi::reservation_calendar r_chan_, w_chan_;     // one data beat per PL cycle
  axi::payload_pool sub_payloads_;                // the PS-side bursts a PL burst is cut into
  hp_port_stats stats_;
  trace::timeline outstanding_trace_{2, 0};   // channel 0 reads, 1 writes; booked only when traced
  bool traced_ = false;
  void apply_trace_changes() { outstanding_trace_.apply(); }
  trace::tx_recorder* tx_ = nullptr;
  std::size_t tx_read_track_ = 0, tx_write_track_ = 0;
};

}  // namespace plensim::platform
