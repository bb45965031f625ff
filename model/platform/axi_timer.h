// AXI Timer (PG079) on AXI4-Lite: two 32-bit timers, cascadable into one 64-bit counter.
// Counts one tick per s_axi_aclk cycle (facts §7: 5 ns at 200 MHz). Registers (PG079):
//   0x00 TCSR0  0x04 TLR0  0x08 TCR0  0x10 TCSR1  0x14 TLR1  0x18 TCR1
// TCSR bits: MDT 0, UDT 1 (1 = down), GENT 2, CAPT 3, ARHT 4, LOAD 5, ENIT 6, ENT 7,
//            TINT 8 (write 1 to clear), PWMA 9, ENALL 10, CASC 11 (TCSR0 only).
// Modelled: load (LOAD holds the counter at TLR, also through TLR writes), start/stop, ENALL
// (written in either TCSR it sets ENT in both and starts both; the bit reads back in both),
// up/down counting, read, cascade, and generate mode's carry (MDT 0): TINT is set and the
// counter holds at its terminal count (ARHT 0) or reloads TLR and goes on counting (ARHT 1).
// Not modelled: capture (MDT 1 counts and wraps freely), PWM and the interrupt output. VCD: each
// timer's `counting` (ENT in effect), changing at the register write's own time.
#pragma once

#include <array>
#include <cstdint>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_target_socket.h>

#include "model/trace/vcd_sink.h"
#include "model/trace/timeline.h"

namespace plensim::platform {

struct axi_timer_params {
  double clock_mhz = 200.0;             // facts §7 / §10 timer.tick: AXI clock, 5 ns per tick
  unsigned access_latency_cycles = 2;   // slave's own AXI-Lite handshake; calibration candidate (not in facts)
};

namespace axi_timer_reg {
inline constexpr std::uint64_t tcsr0 = 0x00, tlr0 = 0x04, tcr0 = 0x08;
inline constexpr std::uint64_t tcsr1 = 0x10, tlr1 = 0x14, tcr1 = 0x18;
inline constexpr std::uint64_t map_end = 0x20;   // PG079: two timers' registers, 0x00-0x1F
inline constexpr std::uint32_t mdt = 1u << 0, udt = 1u << 1, arht = 1u << 4, load = 1u << 5, ent = 1u << 7,
                               tint = 1u << 8, enall = 1u << 10, casc = 1u << 11;
}  // namespace axi_timer_reg

class axi_timer : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<axi_timer> s_axi;  // AXI4-Lite, from M_AXI_HPM0_FPD

  axi_timer(sc_core::sc_module_name name, axi_timer_params params = {});

  // Counter value at time t (untimed read of TCRn; cascade gives TCR1:TCR0).
  std::uint32_t counter(unsigned timer, const sc_core::sc_time& t) const;
  std::uint64_t counter64(const sc_core::sc_time& t) const;
  const axi_timer_params& params() const { return p_; }
  // Optional VCD hooks (nullptr = off): timer0.counting, timer1.counting (those the sink takes).
  void trace(trace::vcd_sink* vcd);

 private:
  struct timer_state {
    std::uint32_t tcsr = 0, tlr = 0;
    std::uint64_t base = 0;           // counter value at start_tick (64-bit in cascade)
    std::uint64_t start_tick = 0;
    bool running = false;
  };
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  std::uint64_t tick_at(const sc_core::sc_time& t) const;
  std::uint64_t value(unsigned timer, std::uint64_t tick) const;
  // Generate mode's carry (MDT 0, the counter passing its terminal count) since the timer's start.
  bool carried(unsigned timer, std::uint64_t tick) const;
  std::uint64_t load_value(unsigned timer) const;    // TLR (TLR1:TLR0 in cascade mode)
  std::uint64_t count_mask(unsigned timer) const;    // 32 bits, 64 for timer 0 in cascade mode
  // Re-anchors a timer at `tick`: its count there becomes the base and a carry before it is
  // latched in TINT, so later changes of its registers apply from then on.
  void settle(unsigned timer, std::uint64_t tick);
  void start(unsigned timer, std::uint64_t tick);
  void write_tcsr(unsigned timer, std::uint32_t v, std::uint64_t tick);
  void write_tcsr_state(unsigned timer, std::uint32_t v, std::uint64_t tick);
  bool cascaded() const { return (t_[0].tcsr & axi_timer_reg::casc) != 0; }

  axi_timer_params p_;
  sc_core::sc_time tick_;
  std::array<timer_state, 2> t_{};
  bool traced_ = false;
  trace::timeline counting_trace_{2, 0};   // 1 while a timer counts; booked only when traced
  void apply_trace_changes() { counting_trace_.apply(); }
};

}  // namespace plensim::platform
