// GIC-400 (GICv2) subset for the PL->PS interrupt path (facts §6; PG201, UG1085).
// 16 level-sensitive lines IRQ_F2P[15:0] -> SPI IDs 121..128 (lines 0..7) and 136..143
// (lines 8..15). Distributor enable per ID, pending while the line is high, acknowledge
// (GICC_IAR: lowest pending enabled ID becomes active; 1023 = spurious, also while an interrupt
// is active, since all lines share one priority), end of interrupt (an EOI of 1023 is ignored).
// The APU model waits on irq_event(), notified irq_latency_ns after an enabled line rises.
#pragma once

#include <bitset>
#include <cstdint>

#include <systemc>

namespace plensim::platform {

inline constexpr unsigned gic_f2p_lines = 16;
inline constexpr unsigned gic_spurious_id = 1023;  // GICv2 spurious interrupt ID

struct gic_params {
  // IRQ assertion to first ISR instruction, bare metal. Calibration candidate
  // (facts §6 / §10 irq.latency_baremetal = 500 ns, L).
  double irq_latency_ns = 500.0;
};

class gic : public sc_core::sc_module {
 public:
  sc_core::sc_vector<sc_core::sc_in<bool>> irq_f2p;  // IRQ_F2P[15:0], level, from the PL

  gic(sc_core::sc_module_name name, gic_params params = {});

  static unsigned id_of_f2p(unsigned line);  // PG201: 121 + line, or 136 + (line - 8)
  void enable(unsigned id);                  // GICD_ISENABLER
  void disable(unsigned id);                 // GICD_ICENABLER
  bool enabled(unsigned id) const;
  bool pending(unsigned id) const;           // line high and not yet acknowledged
  bool active(unsigned id) const;
  unsigned acknowledge();                    // GICC_IAR
  void end_of_interrupt(unsigned id);        // GICC_EOIR
  bool irq_asserted() const;                 // nIRQ to the CPU: some enabled pending ID
  const sc_core::sc_event& irq_event() const { return irq_event_; }
  std::uint64_t interrupts_raised() const { return raised_; }

 private:
  static constexpr unsigned max_id = 1020;
  void on_lines();
  bool line_of(unsigned id, unsigned& line) const;
  bool level(unsigned id) const;
  void signal_if_pending();

  gic_params p_;
  std::bitset<max_id> enabled_, active_;
  std::bitset<gic_f2p_lines> last_level_;
  sc_core::sc_event irq_event_;
  std::uint64_t raised_ = 0;
};

}  // namespace plensim::platform
