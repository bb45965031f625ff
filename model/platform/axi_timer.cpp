#include "model/platform/axi_timer.h"

#include <cstring>

#include "tlm/base_protocol.h"

namespace plensim::platform {

using sc_core::sc_time;
using sc_core::SC_NS;
namespace reg = axi_timer_reg;

axi_timer::axi_timer(sc_core::sc_module_name name, axi_timer_params params)
    : sc_module(name), s_axi("s_axi"), p_(params), tick_(1000.0 / params.clock_mhz, SC_NS) {
  s_axi.register_b_transport(this, &axi_timer::b_transport);
  SC_HAS_PROCESS(axi_timer);
  SC_METHOD(apply_trace_changes);
  sensitive << counting_trace_.event();
  dont_initialize();
}

void axi_timer::trace(trace::vcd_sink* vcd) {
  if (vcd == nullptr) return;
  for (unsigned n = 0; n < 2; ++n)
    traced_ |= vcd->add_bit(counting_trace_.value(n), std::string(name()) + ".timer" + std::to_string(n) + ".counting");
}

std::uint64_t axi_timer::tick_at(const sc_time& t) const { return static_cast<std::uint64_t>(t / tick_); }

std::uint64_t axi_timer::count_mask(unsigned timer) const {
  return timer == 0 && cascaded() ? ~std::uint64_t{0} : std::uint64_t{0xffffffffu};
}

std::uint64_t axi_timer::load_value(unsigned timer) const {
  return timer == 0 && cascaded() ? (std::uint64_t{t_[1].tlr} << 32) | t_[0].tlr : t_[timer].tlr;
}

bool axi_timer::carried(unsigned timer, std::uint64_t tick) const {
  const timer_state& s = t_[timer];
  // In cascade mode timer 1 is the upper half of timer 0's counter, which carries for both.
  if (!s.running || (s.tcsr & reg::mdt) != 0 || (timer == 1 && cascaded())) return false;
  const std::uint64_t n = tick - s.start_tick;
  const bool down = (s.tcsr & reg::udt) != 0;
  return n > (down ? s.base : count_mask(timer) - s.base);   // ticks up to the terminal count, then the carry
}

std::uint64_t axi_timer::value(unsigned timer, std::uint64_t tick) const {
  const timer_state& s = t_[timer];
  if (!s.running) return s.base;
  const std::uint64_t mask = count_mask(timer);
  const std::uint64_t n = tick - s.start_tick;
  const bool down = (s.tcsr & reg::udt) != 0;
  if (!carried(timer, tick)) return (down ? s.base - n : s.base + n) & mask;
  if ((s.tcsr & reg::arht) == 0) return down ? 0 : mask;   // PG079 generate mode: holds after the carry
  // Reloaded with TLR at the carry, then counting on: a period of (terminal - TLR + 1) ticks.
  const std::uint64_t reload = load_value(timer) & mask;
  const std::uint64_t after = n - (down ? s.base : mask - s.base) - 1;   // ticks since the carry
  const std::uint64_t span = down ? reload : mask - reload;               // period - 1
  const std::uint64_t k = span == ~std::uint64_t{0} ? after : after % (span + 1);
  return down ? reload - k : reload + k;
}

std::uint64_t axi_timer::counter64(const sc_time& t) const { return value(0, tick_at(t)); }

std::uint32_t axi_timer::counter(unsigned timer, const sc_time& t) const {
  if (cascaded()) {
    const std::uint64_t v = counter64(t);
    return static_cast<std::uint32_t>(timer == 0 ? v : v >> 32);
  }
  return static_cast<std::uint32_t>(value(timer, tick_at(t)));
}

void axi_timer::settle(unsigned timer, std::uint64_t tick) {
  timer_state& s = t_[timer];
  if (carried(timer, tick)) s.tcsr |= reg::tint;
  s.base = value(timer, tick);
  s.start_tick = tick;
}

void axi_timer::start(unsigned timer, std::uint64_t tick) {
  timer_state& s = t_[timer];
  if (s.tcsr & reg::load) {
    // LOAD holds the counter at TLR (TLR1:TLR0 in cascade mode).
    s.base = load_value(timer);
    s.running = false;
    return;
  }
  s.base &= count_mask(timer);   // a 64-bit count left by cascade mode keeps its lower half
  s.start_tick = tick;
  s.running = (s.tcsr & reg::ent) != 0;
}

void axi_timer::write_tcsr(unsigned timer, std::uint32_t v, std::uint64_t tick) {
  write_tcsr_state(timer, v, tick);
  if (traced_)
    for (unsigned n = 0; n < 2; ++n) {
      // In cascade mode timer 1 is the upper half of the one counter timer 0 runs.
      const bool counting = t_[n].running || (n == 1 && cascaded() && t_[0].running);
      counting_trace_.set_at(n, tick_ * static_cast<double>(tick), counting ? 1 : 0, 0);
    }
}

void axi_timer::write_tcsr_state(unsigned timer, std::uint32_t v, std::uint64_t tick) {
  for (unsigned n = 0; n < 2; ++n) settle(n, tick);
  timer_state& s = t_[timer];
  const std::uint32_t old_tint = s.tcsr & reg::tint;
  s.tcsr = (v & ~reg::tint) | (old_tint & ~(v & reg::tint));  // TINT: write 1 to clear
  timer_state& other = t_[1 - timer];
  if (v & reg::enall) {
    // Enables both timers; ENALL itself is one bit seen in both TCSRs.
    s.tcsr |= reg::ent;
    other.tcsr |= reg::ent | reg::enall;
    if (!other.running) start(1 - timer, tick);
  } else {
    other.tcsr &= ~reg::enall;
  }
  start(timer, tick);
}

void axi_timer::b_transport(tlm::tlm_generic_payload& gp, sc_time& delay) {
  if (axi::refuse_unsupported_attributes(gp)) return;   // a register is written whole
  const std::uint64_t addr = gp.get_address();
  if (gp.get_data_length() != 4 || addr % 4 != 0) {  // AXI4-Lite: one 32-bit beat
    gp.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
    return;
  }
  delay += tick_ * p_.access_latency_cycles;
  const std::uint64_t tick = tick_at(sc_core::sc_time_stamp() + delay);
  const unsigned timer = addr >= reg::tcsr1 ? 1 : 0;
  const std::uint64_t r = addr - (timer == 1 ? reg::tcsr1 : reg::tcsr0);
  std::uint32_t v = 0;
  if (gp.is_write()) {
    std::memcpy(&v, gp.get_data_ptr(), 4);
    if (r == 0)
      write_tcsr(timer, v, tick);
    else if (r == 4) {
      settle(timer, tick);
      t_[timer].tlr = v;
      if (t_[timer].tcsr & reg::load) start(timer, tick);   // LOAD goes on loading TLR
      if (timer == 1 && cascaded() && (t_[0].tcsr & reg::load)) start(0, tick);
    } else if (r != 8) {
      gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
      return;
    }
  } else if (gp.is_read()) {
    if (r == 0)
      v = t_[timer].tcsr | (carried(timer, tick) ? reg::tint : 0u);
    else if (r == 4)
      v = t_[timer].tlr;
    else if (r == 8)
      v = counter(timer, sc_core::sc_time_stamp() + delay);
    else {
      gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
      return;
    }
    std::memcpy(gp.get_data_ptr(), &v, 4);
  }
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace plensim::platform
