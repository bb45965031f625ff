#include "model/platform/gic.h"

#include <stdexcept>

namespace plensim::platform {

gic::gic(sc_core::sc_module_name name, gic_params params)
    : sc_module(name), irq_f2p("irq_f2p", gic_f2p_lines), p_(params) {
  SC_HAS_PROCESS(gic);
  SC_METHOD(on_lines);
  for (auto& line : irq_f2p) sensitive << line;
  dont_initialize();
}

unsigned gic::id_of_f2p(unsigned line) {
  if (line >= gic_f2p_lines) throw std::out_of_range("gic: IRQ_F2P line > 15");
  return line < 8 ? 121 + line : 136 + (line - 8);
}

bool gic::line_of(unsigned id, unsigned& line) const {
  if (id >= 121 && id <= 128) {
    line = id - 121;
    return true;
  }
  if (id >= 136 && id <= 143) {
    line = id - 136 + 8;
    return true;
  }
  return false;
}

bool gic::level(unsigned id) const {
  unsigned line = 0;
  return line_of(id, line) && irq_f2p[line].read();
}

void gic::enable(unsigned id) {
  enabled_.set(id);
  signal_if_pending();
}
void gic::disable(unsigned id) { enabled_.reset(id); }
bool gic::enabled(unsigned id) const { return enabled_.test(id); }
bool gic::pending(unsigned id) const { return level(id) && !active_.test(id); }
bool gic::active(unsigned id) const { return active_.test(id); }

bool gic::irq_asserted() const {
  for (unsigned line = 0; line < gic_f2p_lines; ++line) {
    const unsigned id = id_of_f2p(line);
    if (enabled_.test(id) && pending(id)) return true;
  }
  return false;
}

unsigned gic::acknowledge() {
  // Every line has the one priority, so an active interrupt masks the others until its EOI (the
  // running priority admits only a higher one): spurious meanwhile.
  if (active_.any()) return gic_spurious_id;
  // Equal priorities: the lowest ID wins (GICv2 arbitration tie-break).
  for (unsigned line = 0; line < gic_f2p_lines; ++line) {
    const unsigned id = id_of_f2p(line);
    if (enabled_.test(id) && pending(id)) {
      active_.set(id);
      return id;
    }
  }
  return gic_spurious_id;
}

void gic::end_of_interrupt(unsigned id) {
  if (id >= active_.size()) return;   // GICv2: an EOI of a spurious or unknown ID is ignored
  active_.reset(id);
  signal_if_pending();  // level still high: pending again
}

void gic::signal_if_pending() {
  if (irq_asserted()) {
    ++raised_;
    irq_event_.notify(sc_core::sc_time(p_.irq_latency_ns, sc_core::SC_NS));
  }
}

void gic::on_lines() {
  bool rose = false;
  for (unsigned line = 0; line < gic_f2p_lines; ++line) {
    const bool v = irq_f2p[line].read();
    if (v && !last_level_.test(line) && enabled_.test(id_of_f2p(line))) rose = true;
    last_level_.set(line, v);
  }
  if (rose) signal_if_pending();
}

}  // namespace plensim::platform
