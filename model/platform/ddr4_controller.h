// PS DDR4 controller + one 64-bit DDR4-2133 rank (ZCU102, facts §3 / §10).
// Loosely-timed target: b_transport books the command queue, the bank state machines and
// the data bus, and returns the completion (last data beat) in the annotated delay.
//
// Address mapping (row : bank : bank group : column : byte), low to high bits:
//   [2:0]   byte in the 64-bit word          (bus_width_bytes = 8)
//   [12:3]  column, 10 bits                  (facts §3 preset.xml: column 10 bits -> 8 KiB page)
//   [14:13] bank group, 2 bits               (facts §3: 2 bank-group bits)
//   [16:15] bank, 2 bits                     (facts §3: 2 bank bits)
//   [31:17] row, 15 bits                     (facts §3: row 15 bits)  => 4 GiB
// Consecutive 8 KiB pages thus fall into different bank groups, so a linear stream opens a
// new row in a fresh bank instead of conflicting in the same one.
//
// Timing per request (all banks share one data bus; BL8 = 64 B = 4 tCK on it):
//   front end:  t0 = max(arrival, queue slot) + ctrl_phy_overhead
//   row hit:    COL at t0;                          data at COL + CL (CWL for writes)
//   row miss:   ACT at max(t0, tRC, tFAW, tRRD);   COL = ACT + tRCD
//   conflict:   PRE at max(t0, last ACT + tRAS, tRTP after a read's last COL, tWR after a
//               write's data);                     ACT = max(PRE + tRP, tRC, tFAW, tRRD); COL = ACT + tRCD
//   columns:    a request's BL8s are column commands tCCD_L apart (one bank, so one bank group);
//               column commands of one bank group tCCD_L apart, of different groups tCCD_S
//               (the bus's 4 tCK per BL8); a read's COL tWTR_L (same group) / tWTR_S after the
//               end of an earlier write's data; a write's COL RL + BL/2 - WL + turnaround after
//               an earlier read's last COL (JESD79-4 read to write), in any bank group
//   each data burst waits for a free gap on the data bus; all-bank refresh every tREFI blocks
//   everything for tRFC and closes every row.
// Not modelled: fine-granularity refresh (2x / 4x; DDR4 has no per-bank refresh), read/write
// reordering in the CAM.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "model/trace/vcd_sink.h"
#include "model/trace/timeline.h"
#include "tlm/resource_calendar.h"

namespace plensim::trace {
class tx_recorder;
}

namespace plensim::platform {

struct ddr4_params {
  double tck_ns = 0.9375;            // facts §3: DDR4-2133P, DDR_CTRL 1067 MHz
  unsigned bus_width_bytes = 8;      // facts §3: 64-bit SODIMM
  unsigned burst_length_beats = 8;   // facts §10 ddr.burst_length: BL8 = 64 B
  unsigned cl_cycles = 15;           // facts §3 preset.xml CL 15
  unsigned cwl_cycles = 14;          // facts §3 CWL 14
  unsigned trcd_cycles = 15;         // facts §3 tRCD 15
  unsigned trp_cycles = 15;          // facts §3 tRP 15
  double tras_ns = 33.0;             // facts §3 tRAS(min)
  double trc_ns = 47.06;             // facts §3 tRC
  double tfaw_ns = 30.0;             // facts §3 tFAW
  double trefi_ns = 7800.0;          // JEDEC DDR4 tREFI (<= 85 C); not in facts: calibration candidate
  double trfc_ns = 350.0;            // JEDEC tRFC1 for 8 Gb dies (facts §3 rev 1.1: 8 Gb x16); calibration candidate
  double twr_ns = 15.0;              // JEDEC write recovery; not in facts: calibration candidate
  // JESD79-4 DDR4-2133P, x8 devices (1 KB page), in tCK; not in facts: calibration candidates.
  unsigned tccd_s_cycles = 4;        // column to column, different bank groups
  unsigned tccd_l_cycles = 6;        // column to column, same bank group: max(5 nCK, 5.355 ns)
  unsigned trrd_s_cycles = 4;        // ACT to ACT, different bank groups: max(4 nCK, 3.7 ns)
  unsigned trrd_l_cycles = 6;        // ACT to ACT, same bank group: max(4 nCK, 5.3 ns)
  unsigned twtr_s_cycles = 3;        // end of write data to read, different bank groups: max(2 nCK, 2.5 ns)
  unsigned twtr_l_cycles = 8;        // end of write data to read, same bank group: max(4 nCK, 7.5 ns)
  unsigned trtp_cycles = 8;          // read to precharge: max(4 nCK, 7.5 ns)
  // Read to write: the write's column command RL + BL/2 - WL + this many tCK after the read's
  // (JESD79-4 with a 1 tCK write preamble: 2), so the bus turns around between their data.
  unsigned read_to_write_turnaround_cycles = 2;
  unsigned bank_groups = 4;          // facts §3: 4 BG x 4 banks = 16
  unsigned banks_per_group = 4;
  unsigned column_bits = 10;         // facts §3
  unsigned row_bits = 15;            // facts §3
  unsigned queue_depth = 32;         // controller CAM entries; not in facts: calibration candidate
  // Fixed controller + PHY latency added in front of the DRAM commands. Calibration
  // candidate (facts §10 ddr.read_lat_idle = 60 ns is L): 60 ns - (tRCD + CL + 4) tCK.
  double ctrl_phy_overhead_ns = 28.125;
  bool refresh_enabled = true;
};

// DDR: 2 beats per tCK, but column commands at least tCCD_S apart, so a BC4 chop still holds
// the data bus for a BL8's 4 tCK.
inline double ddr4_burst_cycles(const ddr4_params& p) {
  return std::max(p.burst_length_beats / 2.0, static_cast<double>(p.tccd_s_cycles));
}
// Read column to write column (JESD79-4 tRTW = RL + BL/2 - WL + turnaround; AL 0), in tCK.
inline double ddr4_read_to_write_cycles(const ddr4_params& p) {
  return std::max(0.0, static_cast<double>(p.cl_cycles) + p.burst_length_beats / 2.0 - p.cwl_cycles +
                           p.read_to_write_turnaround_cycles);
}
// A minimum time given in ns (tRAS, tRC, tFAW, tWR, tRFC) as the controller programs it, in whole
// clocks: nCK = ceil(t / tCK) (JESD79-4's rounding of analogue timings). A quotient within 1e-6
// of a whole number is that number, so that 30 ns at 0.9375 ns stays 32 tCK; a time > 0 is at
// least one clock, however long the clock (a bare ceil would round 0.5 ns at tCK 1000 ns to 0).
inline double ddr4_clocks_of(const ddr4_params& p, double min_ns) {
  return min_ns <= 0 ? 0.0 : std::max(1.0, std::ceil(min_ns / p.tck_ns - 1e-6));
}
// tREFI, the longest average interval between refreshes, in whole clocks rounded down (at least
// one): a controller programmed in clocks refreshes no less often than the file asks.
inline double ddr4_refresh_interval_clocks(const ddr4_params& p) {
  return std::max(1.0, std::floor(p.trefi_ns / p.tck_ns + 1e-6));
}
// Column command spacing within one bank group (so between the BL8s of one request), in tCK.
inline double ddr4_same_group_column_cycles(const ddr4_params& p) {
  return std::max(static_cast<double>(p.tccd_l_cycles), ddr4_burst_cycles(p));
}

struct ddr4_stats {
  std::uint64_t reads = 0, writes = 0;
  std::uint64_t bytes_read = 0, bytes_written = 0;              // what the requests asked for
  std::uint64_t burst_bytes_read = 0, burst_bytes_written = 0;  // what the DRAM moved: whole BL8 bursts
  std::uint64_t row_hits = 0, row_misses = 0, row_conflicts = 0;
  std::uint64_t refresh_stalls = 0;            // requests pushed behind a refresh
  sc_core::sc_time queue_delay_total = sc_core::SC_ZERO_TIME;  // waiting for a queue slot
  sc_core::sc_time queue_delay_max = sc_core::SC_ZERO_TIME;
  sc_core::sc_time data_bus_busy = sc_core::SC_ZERO_TIME;
};

enum class row_outcome { hit, miss, conflict };

struct ddr4_address {
  unsigned bank;  // bank_group * banks_per_group + bank
  std::uint32_t row;
  std::uint32_t column;
};

class ddr4_controller : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<ddr4_controller> target_socket;  // from the interconnect (XPIs)

  ddr4_controller(sc_core::sc_module_name name, ddr4_params params = {});

  ddr4_address decode(std::uint64_t addr) const;
  const ddr4_params& params() const { return p_; }
  const ddr4_stats& stats() const;
  std::uint64_t capacity_bytes() const;
  // Outcome of the most recent request (for tests and traces).
  row_outcome last_outcome() const { return last_outcome_; }
  // Optional VCD hooks (nullptr = off): per-bank open row id, from its ACT to the PRE of a
  // conflict or the refresh that closes it (-1: no row open).
  void trace(trace::vcd_sink* vcd);
  // Optional transaction trace (nullptr = off): one slice per DRAM access on its bank's track,
  // from the first DRAM command (PRE, ACT or column) to the last data beat.
  void record_transactions(trace::tx_recorder* recorder);

 private:
  struct bank_state {
    std::optional<std::uint32_t> open_row;
    sc_core::sc_time last_act = sc_core::SC_ZERO_TIME;  // valid once ever_activated
    bool ever_activated = false;
    sc_core::sc_time next_col = sc_core::SC_ZERO_TIME;  // earliest next column command (tCCD_L after the last)
    sc_core::sc_time pre_ok = sc_core::SC_ZERO_TIME;    // earliest PRE (tRTP after a read's last column, tWR after write data)
    std::uint64_t refresh_epoch = 0;                 // index of the last refresh seen
  };

  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  unsigned transport_dbg(tlm::tlm_generic_payload& gp);
  sc_core::sc_time tck(double cycles) const { return sc_core::sc_time(cycles * p_.tck_ns, sc_core::SC_NS); }
  std::uint64_t refresh_epoch(const sc_core::sc_time& t) const;
  sc_core::sc_time skip_refresh(const sc_core::sc_time& t) const;
  // Earliest ACT >= t of bank group `group` that keeps tFAW and tRRD_S/L to the booked ACTs.
  sc_core::sc_time act_ready(const sc_core::sc_time& t, unsigned group) const;
  void record_act(const sc_core::sc_time& t, unsigned group);
  // Earliest first column command >= t of `bursts` BL8s of bank group `group` that keeps tCCD_L
  // within the group, tWTR and tRTW to the booked writes and reads on either side, and finds each
  // burst a gap on the bus.
  sc_core::sc_time column_ready(sc_core::sc_time t, unsigned group, std::uint64_t bursts, bool write) const;
  void record_write(const sc_core::sc_time& column, const sc_core::sc_time& data_end, unsigned group);
  void record_read(const sc_core::sc_time& first_column, const sc_core::sc_time& last_column, unsigned group);

  ddr4_params p_;
  // The parameters as times, converted once: the DDR-census rows book ~14 M requests a frame.
  struct timings {
    sc_core::sc_time burst, ccd_l, cl, cwl, trcd, trp, tras, trc, tfaw, rrd_s, rrd_l, wtr_s, wtr_l, wtr_max, rtw, trtp, twr,
        overhead, trefi, trfc;
  } t_;
  std::vector<bank_state> banks_;
  axi::slot_pool queue_;
  axi::reservation_calendar data_bus_;
  std::vector<axi::reservation_calendar> group_columns_;  // per bank group: column commands, tCCD_L each
  struct timed_group {
    sc_core::sc_time t;
    unsigned group;
  };
  std::vector<timed_group> acts_;          // recent ACTs (sorted by time) for tFAW and tRRD
  struct booked_write {
    sc_core::sc_time column, data_end;
    unsigned group;
  };
  std::vector<booked_write> writes_;       // recent writes for tWTR and tRTW
  sc_core::sc_time writes_last_end_ = sc_core::SC_ZERO_TIME;   // latest data end among them
  struct booked_read {
    sc_core::sc_time first_column, last_column;
    unsigned group;
  };
  std::vector<booked_read> reads_;         // recent reads for tRTW and tWTR
  sc_core::sc_time reads_last_column_ = sc_core::SC_ZERO_TIME;  // latest last column among them
  std::unordered_map<std::uint64_t, std::vector<std::uint8_t>> pages_;  // sparse 4 KiB backing store
  mutable ddr4_stats stats_;
  row_outcome last_outcome_ = row_outcome::miss;
  trace::timeline open_row_trace_;   // one channel per bank; booked only when traced
  bool traced_ = false;
  void apply_trace_changes() { open_row_trace_.apply(); }
  void book_open_row_trace(unsigned bank, row_outcome outcome, std::uint32_t row, const sc_core::sc_time& pre,
                           const sc_core::sc_time& act, const sc_core::sc_time& end, const sc_core::sc_time& previous_act);
  trace::tx_recorder* tx_ = nullptr;
  std::vector<std::size_t> tx_bank_tracks_;
};

}  // namespace plensim::platform
