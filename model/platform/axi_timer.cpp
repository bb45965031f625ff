#include "model/platform/axi_timer.h"

#include <cstring>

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

std::uint64_t axi_timer::value(unsigned timer, std::uint64_t tick) const {
  const timer_state& s = t_[timer];
  if (!s.running) return s.base;
  const std::uint64_t n = tick - s.start_tick;
  const bool down = (s.tcsr & reg::udt) != 0;
  return down ? s.base - n : s.base + n;
}

std::uint64_t axi_timer::counter64(const sc_time& t) const { return value(0, tick_at(t)); }

std::uint32_t axi_timer::counter(unsigned timer, const sc_time& t) const {
  if (cascaded()) {
    const std::uint64_t v = counter64(t);
    return static_cast<std::uint32_t>(timer == 0 ? v : v >> 32);
  }
  return static_cast<std::uint32_t>(value(timer, tick_at(t)));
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
  timer_state& s = t_[timer];
  const std::uint64_t current = value(timer, tick);
  const std::uint32_t old_tint = s.tcsr & reg::tint;
  s.tcsr = (v & ~reg::tint) | (old_tint & ~(v & reg::tint));  // TINT: write 1 to clear
  if (timer == 0 && (v & reg::enall)) {
    t_[1].tcsr |= reg::ent;
    s.tcsr |= reg::ent;
  }
  const bool casc = cascaded();
  if (s.tcsr & reg::load) {
    // LOAD holds the counter at TLR (TLR1:TLR0 in cascade mode).
    s.base = casc ? (std::uint64_t{t_[1].tlr} << 32) | t_[0].tlr : s.tlr;
    s.running = false;
    return;
  }
  const bool run = (s.tcsr & reg::ent) != 0;
  s.base = casc || timer == 1 ? current : static_cast<std::uint32_t>(current);
  s.start_tick = tick;
  s.running = run;
  if (!casc) s.base &= 0xffffffffu;
}

void axi_timer::b_transport(tlm::tlm_generic_payload& gp, sc_time& delay) {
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
    else if (r == 4)
      t_[timer].tlr = v;
    else if (r != 8) {
      gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
      return;
    }
  } else if (gp.is_read()) {
    if (r == 0)
      v = t_[timer].tcsr;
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
