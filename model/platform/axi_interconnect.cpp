#include "model/platform/axi_interconnect.h"

#include <algorithm>
#include <stdexcept>

#include "tlm/axi_extension.h"
#include "tlm/burst_rules.h"

namespace plensim::platform {

using sc_core::sc_time;
using sc_core::SC_NS;

axi_interconnect::axi_interconnect(sc_core::sc_module_name name, axi_interconnect_params params)
    : sc_module(name),
      s_axi_hp0_fpd("s_axi_hp0_fpd"),
      s_axi_hp1_fpd("s_axi_hp1_fpd"),
      s_axi_hp2_fpd("s_axi_hp2_fpd"),
      s_axi_hp3_fpd("s_axi_hp3_fpd"),
      ddr("ddr"),
      apu_hpm0("apu_hpm0"),
      m_axi_hpm0_fpd("m_axi_hpm0_fpd"),
      p_(params),
      xpi_cycle_(1000.0 / params.xpi_clock_mhz, SC_NS),
      pl_cycle_(1000.0 / params.pl_clock_mhz, SC_NS) {
  for (unsigned x : p_.xpi_of_hp)
    if (x >= xpi_port_count) throw std::invalid_argument("axi_interconnect: XPI index out of range");
  const std::array hp{&s_axi_hp0_fpd, &s_axi_hp1_fpd, &s_axi_hp2_fpd, &s_axi_hp3_fpd};
  for (int i = 0; i < static_cast<int>(hp_port_count); ++i) {
    hp[static_cast<unsigned>(i)]->register_b_transport(this, &axi_interconnect::hp_b_transport, i);
    hp[static_cast<unsigned>(i)]->register_transport_dbg(this, &axi_interconnect::hp_transport_dbg, i);
  }
  apu_hpm0.register_b_transport(this, &axi_interconnect::hpm0_b_transport);
  apu_hpm0.register_transport_dbg(this, &axi_interconnect::hpm0_transport_dbg);
}

const axi_interconnect_stats& axi_interconnect::stats() const {
  for (unsigned x = 0; x < xpi_port_count; ++x) stats_.xpi_busy[x] = xpi_[x].busy_time();
  return stats_;
}

sc_time axi_interconnect::book_xpi(unsigned xpi, bool read, const sc_time& t, const sc_time& d) {
  axi::reservation_calendar& cal = xpi_[xpi];
  sc_time start = cal.earliest_start(t, d);
  auto& reads = xpi_reads_[xpi];
  if (!read && start > t) {
    // Congested: the write goes after every read that was already waiting.
    sc_time after = start;
    for (const auto& r : reads)
      if (r.arrival <= t) after = std::max(after, r.end);
    start = cal.earliest_start(after, d);
  }
  cal.book(start, d);
  if (read) {
    const sc_time now = sc_core::sc_time_stamp();
    std::erase_if(reads, [&](const read_booking& r) { return r.end <= now; });
    reads.push_back({t, start + d});
  }
  stats_.xpi_wait[xpi] += start - t;
  return start;
}

void axi_interconnect::hp_b_transport(int hp, tlm::tlm_generic_payload& gp, sc_time& delay) {
  const unsigned xpi = p_.xpi_of_hp[static_cast<unsigned>(hp)];
  const sc_time now = sc_core::sc_time_stamp();
  const std::uint64_t len = gp.get_data_length();
  // The 128-bit beats the burst takes: those its address range touches, or one per narrow beat
  // that the HP port expanded rather than packed (hp_port.h).
  axi::axi_extension* ext = axi::find_axi(gp);
  const std::uint64_t beats = ext && ext->beat_size_bytes > 0 && ext->beat_size_bytes < p_.xpi_data_width_bytes
                                  ? axi::beats_touched(gp.get_address(), len, ext->beat_size_bytes)
                                  : axi::beats_touched(gp.get_address(), len, p_.xpi_data_width_bytes);
  const sc_time occupancy = xpi_cycle_ * static_cast<double>(beats + p_.xpi_arbitration_cycles);
  const bool read = gp.is_read();
  sc_time t = now + delay;
  if (read) {
    // The command passes; the XPI carries the read data back as the DRAM delivers it
    // (cut-through): busy for `occupancy`, starting no earlier than the DRAM's first data and
    // ending no earlier than its last beat.
    const sc_time arbitration = xpi_cycle_ * p_.xpi_arbitration_cycles;
    sc_time d = t + arbitration - now;
    ddr->b_transport(gp, d);
    const sc_time dram_done = now + d;
    sc_time earliest = dram_done > t + occupancy ? dram_done - occupancy : t;
    // Its first beat cannot leave before the DRAM's first data: a read the XPI carries faster
    // than the DRAM delivers it ends with the DRAM, one it carries slower ends later.
    if (ext && ext->has_first_data && ext->first_data_time > earliest + arbitration)
      earliest = ext->first_data_time - arbitration;
    const sc_time back = book_xpi(xpi, true, earliest, occupancy);
    const sc_time last_beat = std::max(back + occupancy, dram_done);
    if (ext && ext->has_first_data)
      ext->first_data_time = std::min(back + arbitration + xpi_cycle_, last_beat);   // the XPI's first beat
    delay = last_beat - now;
  } else {
    // Write data moves through the XPI before the DDR controller accepts it.
    const sc_time start = book_xpi(xpi, false, t, occupancy);
    sc_time d = start + occupancy - now;
    ddr->b_transport(gp, d);
    delay = d;
  }
  ++stats_.bursts[static_cast<unsigned>(hp)];
  stats_.bytes[static_cast<unsigned>(hp)] += len;
}

unsigned axi_interconnect::hp_transport_dbg(int, tlm::tlm_generic_payload& gp) { return ddr->transport_dbg(gp); }

void axi_interconnect::hpm0_b_transport(tlm::tlm_generic_payload& gp, sc_time& delay) {
  const sc_time now = sc_core::sc_time_stamp();
  if (gp.is_read()) {
    // Reads are serialised with a dead time before the next issue (facts §5). In call order, not
    // in a gap before a read booked earlier: how long a read holds the channel is known only once
    // the slave has answered, so a gap that fits the path latency may not fit the read.
    const sc_time lat(p_.hpm0_read_latency_ns, SC_NS);
    const sc_time gap = pl_cycle_ * p_.hpm0_read_gap_cycles;
    sc_time start = std::max(now + delay, hpm0_read_chan_.free_at());
    // Device memory keeps program order at a slave: the read arrives after the writes before it.
    if (start + lat < hpm0_write_landed_) start = hpm0_write_landed_ - lat;
    sc_time d = start + lat - now;
    m_axi_hpm0_fpd->b_transport(gp, d);
    hpm0_read_chan_.book(start, now + d - start + gap);  // busy until completion + dead time
    delay = d;
    ++stats_.hpm0_reads;
  } else {
    // Posted (facts §5: writes go back to back, and the CPU stalls far less than the 310 ns a write
    // takes to its slave): the interface takes one write a PL cycle, and the CPU goes on then.
    const sc_time handed = std::max(now + delay, hpm0_write_handed_until_);
    hpm0_write_handed_until_ = handed + pl_cycle_;
    sc_time d = handed + sc_time(p_.hpm0_write_latency_ns, SC_NS) - now;
    m_axi_hpm0_fpd->b_transport(gp, d);
    hpm0_write_landed_ = std::max(hpm0_write_landed_, now + d);
    delay = hpm0_write_handed_until_ - now;
    ++stats_.hpm0_writes;
  }
}

unsigned axi_interconnect::hpm0_transport_dbg(tlm::tlm_generic_payload& gp) {
  return m_axi_hpm0_fpd->transport_dbg(gp);
}

}  // namespace plensim::platform
