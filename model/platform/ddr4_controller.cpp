#include "model/platform/ddr4_controller.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "model/trace/tx_trace.h"
#include "tlm/axi_extension.h"
#include "tlm/base_protocol.h"

namespace plensim::platform {

using sc_core::sc_time;
using sc_core::SC_NS;
using sc_core::SC_ZERO_TIME;

namespace {
// k times t, exactly (sc_time's operator* goes through a double)
sc_time times(const sc_time& t, std::uint64_t k) { return sc_time::from_value(t.value() * k); }
// acts_ is sorted by time: the first ACT after v, and the first at or after v
bool before_act(const sc_time& v, const auto& x) { return v < x.t; }
bool act_before(const auto& x, const sc_time& v) { return x.t < v; }
constexpr std::uint64_t page_bytes = 4096;  // backing-store granule (not a DRAM page)
// The booked reads are pruned (those whose tRTW has passed) once this many have gathered: reads are
// most requests. No list is capped: under temporal decoupling an entry dropped for room could still
// lie ahead of a request booked later, whose spacing rules would then skip it.
constexpr std::size_t kReadPruneBatch = 128;
}

ddr4_controller::ddr4_controller(sc_core::sc_module_name name, ddr4_params params)
    : sc_module(name),
      target_socket("target_socket"),
      p_(params),
      t_{},
      banks_(p_.bank_groups * p_.banks_per_group),
      queue_(p_.queue_depth),
      group_columns_(p_.bank_groups),
      open_row_trace_(banks_.size(), -1) {
  t_.burst = tck(ddr4_burst_cycles(p_));
  t_.ccd_l = tck(ddr4_same_group_column_cycles(p_));
  t_.cl = tck(p_.cl_cycles);
  t_.cwl = tck(p_.cwl_cycles);
  t_.trcd = tck(p_.trcd_cycles);
  t_.trp = tck(p_.trp_cycles);
  t_.tras = tck(ddr4_clocks_of(p_, p_.tras_ns));
  t_.trc = tck(ddr4_clocks_of(p_, p_.trc_ns));
  t_.tfaw = tck(ddr4_clocks_of(p_, p_.tfaw_ns));
  t_.rrd_s = tck(p_.trrd_s_cycles);
  t_.rrd_l = tck(p_.trrd_l_cycles);
  t_.wtr_s = tck(p_.twtr_s_cycles);
  t_.wtr_l = tck(p_.twtr_l_cycles);
  t_.wtr_max = std::max(t_.wtr_s, t_.wtr_l);
  t_.rtw = tck(ddr4_read_to_write_cycles(p_));
  t_.trtp = tck(p_.trtp_cycles);
  t_.twr = tck(ddr4_clocks_of(p_, p_.twr_ns));
  t_.overhead = sc_time(p_.ctrl_phy_overhead_ns, SC_NS);
  t_.trefi = tck(ddr4_refresh_interval_clocks(p_));
  t_.trfc = tck(ddr4_clocks_of(p_, p_.trfc_ns));
  target_socket.register_b_transport(this, &ddr4_controller::b_transport);
  target_socket.register_transport_dbg(this, &ddr4_controller::transport_dbg);
  SC_HAS_PROCESS(ddr4_controller);
  SC_METHOD(apply_trace_changes);
  sensitive << open_row_trace_.event();
  dont_initialize();
}

// The row a bank holds, as the waveform shows it: a new row from its ACT (after the PRE of a
// conflict), and no row from the next all-bank refresh after the access, unless a later ACT has
// opened another by then (each row is tagged with the time of the ACT that opened it).
void ddr4_controller::book_open_row_trace(unsigned bank, row_outcome outcome, std::uint32_t row, const sc_time& pre,
                                          const sc_time& act, const sc_time& end, const sc_time& previous_act) {
  const sc_time opened = outcome == row_outcome::hit ? previous_act : act;
  if (outcome == row_outcome::conflict) open_row_trace_.reset_at(bank, pre, -1, previous_act.value());
  if (outcome != row_outcome::hit) open_row_trace_.set_at(bank, act, static_cast<int>(row), act.value());
  if (p_.refresh_enabled) {
    const sc_time refresh = times(t_.trefi, refresh_epoch(end) + 1);
    open_row_trace_.reset_at(bank, refresh, -1, opened.value());
  }
}

std::uint64_t ddr4_controller::capacity_bytes() const {
  return (std::uint64_t{p_.bus_width_bytes} << (p_.column_bits + p_.row_bits)) * banks_.size();
}

ddr4_address ddr4_controller::decode(std::uint64_t addr) const {
  const unsigned byte_bits = static_cast<unsigned>(std::countr_zero(p_.bus_width_bytes));
  const unsigned bg_bits = static_cast<unsigned>(std::countr_zero(p_.bank_groups));
  const unsigned ba_bits = static_cast<unsigned>(std::countr_zero(p_.banks_per_group));
  std::uint64_t a = addr >> byte_bits;
  ddr4_address d{};
  d.column = static_cast<std::uint32_t>(a & ((1u << p_.column_bits) - 1));
  a >>= p_.column_bits;
  const unsigned bg = static_cast<unsigned>(a & (p_.bank_groups - 1));
  a >>= bg_bits;
  const unsigned ba = static_cast<unsigned>(a & (p_.banks_per_group - 1));
  a >>= ba_bits;
  d.bank = bg * p_.banks_per_group + ba;
  d.row = static_cast<std::uint32_t>(a & ((1u << p_.row_bits) - 1));
  return d;
}

const ddr4_stats& ddr4_controller::stats() const {
  stats_.data_bus_busy = data_bus_.busy_time();
  return stats_;
}

std::uint64_t ddr4_controller::refresh_epoch(const sc_time& t) const {
  if (!p_.refresh_enabled) return 0;
  return t.value() / t_.trefi.value();   // exact, in the time resolution's units
}

// All-bank refresh k (k >= 1) occupies [k tREFI, k tREFI + tRFC).
sc_time ddr4_controller::skip_refresh(const sc_time& t) const {
  const std::uint64_t k = refresh_epoch(t);
  if (k == 0) return t;
  const sc_time end = times(t_.trefi, k) + t_.trfc;
  return t < end ? end : t;
}

// Earliest time >= t at which an ACT of bank group `group` keeps at most 4 ACTs in any tFAW
// window and tRRD_L (same group) / tRRD_S (other groups) to every booked ACT, before or after it.
sc_time ddr4_controller::act_ready(const sc_time& t, unsigned group) const {
  const sc_time& faw = t_.tfaw;
  const sc_time& rrd_s = t_.rrd_s;
  const sc_time& rrd_l = t_.rrd_l;
  const sc_time rrd_max = std::max(rrd_s, rrd_l);
  sc_time a = t;
  for (bool moved = true; moved;) {
    moved = false;
    // ACTs in (a - tFAW, a]: if four or more, move a to the oldest + tFAW.
    const auto upto = std::upper_bound(acts_.begin(), acts_.end(), a, before_act<timed_group>);
    const auto from = std::lower_bound(acts_.begin(), upto, a > faw ? a - faw : SC_ZERO_TIME, act_before<timed_group>);
    std::ptrdiff_t in_window = 0;
    for (auto it = from; it != upto; ++it) in_window += it->t + faw > a;
    if (in_window >= 4) {
      a = (upto - 4)->t + faw;
      moved = true;
      continue;
    }
    // A window that also holds ACTs booked after a (bookings come out of time order): any four
    // consecutive booked ACTs that lie with a inside less than tFAW. a goes to the last of them,
    // where the check above then moves it tFAW after the first.
    const auto after = std::upper_bound(upto, acts_.end(), a + faw, [](const sc_time& v, const timed_group& x) { return v <= x.t; });
    for (auto first = from; std::distance(first, after) >= 4; ++first) {
      if (first + 3 < upto) continue;   // all four at or before a: the check above
      const sc_time lo = std::min(first->t, a), hi = std::max((first + 3)->t, a);
      if (hi - lo < faw) {
        a = (first + 3)->t;
        moved = true;
        break;
      }
    }
    if (moved) continue;
    // tRRD to the ACTs booked within tRRD of a, before or after it
    for (auto it = std::lower_bound(acts_.begin(), acts_.end(), a > rrd_max ? a - rrd_max : SC_ZERO_TIME, act_before<timed_group>);
         it != acts_.end() && it->t < a + rrd_max; ++it) {
      const sc_time rrd = it->group == group ? rrd_l : rrd_s;
      if (a + rrd > it->t && a < it->t + rrd) {   // closer than tRRD to a booked ACT: go after it
        a = it->t + rrd;
        moved = true;
      }
    }
  }
  return a;
}

void ddr4_controller::record_act(const sc_time& t, unsigned group) {
  acts_.insert(std::upper_bound(acts_.begin(), acts_.end(), t, before_act<timed_group>), timed_group{t, group});
  // Forgotten once no window reaches back to it: tFAW, and tRRD (which a file may set longer).
  const sc_time horizon = sc_core::sc_time_stamp();
  const sc_time reach = std::max({t_.tfaw, t_.rrd_s, t_.rrd_l});
  while (acts_.size() > 8 && acts_.front().t + reach < horizon) acts_.erase(acts_.begin());
}

void ddr4_controller::record_write(const sc_time& column, const sc_time& data_end, unsigned group) {
  writes_.push_back({column, data_end, group});
  writes_last_end_ = std::max(writes_last_end_, data_end);
  const sc_time horizon = sc_core::sc_time_stamp();
  std::erase_if(writes_, [&](const booked_write& w) { return w.data_end + t_.wtr_max < horizon; });
}

void ddr4_controller::record_read(const sc_time& first_column, const sc_time& last_column, unsigned group) {
  reads_.push_back({first_column, last_column, group});
  reads_last_column_ = std::max(reads_last_column_, last_column);
  if (reads_.size() < kReadPruneBatch) return;
  const sc_time horizon = sc_core::sc_time_stamp();
  std::erase_if(reads_, [&](const booked_read& r) { return r.last_column + t_.rtw < horizon; });
}

sc_time ddr4_controller::column_ready(sc_time t, unsigned group, std::uint64_t bursts, bool write) const {
  const sc_time& burst_time = t_.burst;
  const sc_time& ccd_l = t_.ccd_l;
  const sc_time& cas = write ? t_.cwl : t_.cl;
  const sc_time group_time = times(ccd_l, bursts);
  const sc_time last_column = times(ccd_l, bursts - 1);   // first to last column command
  for (;;) {
    sc_time c = group_columns_[group].earliest_start(t, group_time);
    // Either side of a read/write pair: the write's first column tRTW after the read's last, or
    // the read's first column tWTR after the write's data; a column that breaks either goes after.
    if (write)
      for (const booked_read& r : reads_) {
        const sc_time& wtr = r.group == group ? t_.wtr_l : t_.wtr_s;
        if (c < r.last_column + t_.rtw && r.first_column < c + cas + last_column + burst_time + wtr)
          c = r.last_column + t_.rtw;
      }
    else
      for (const booked_write& w : writes_) {
        const sc_time& wtr = w.group == group ? t_.wtr_l : t_.wtr_s;
        if (w.column < c + last_column + t_.rtw && c < w.data_end + wtr) c = w.data_end + wtr;
      }
    for (std::uint64_t k = 0; k < bursts; ++k) {
      const sc_time offset = cas + times(ccd_l, k);
      const sc_time slot = data_bus_.earliest_start(c + offset, burst_time);
      if (slot != c + offset) {
        c = slot - offset;
        break;
      }
    }
    if (c == t) return c;
    t = c;
  }
}

void ddr4_controller::b_transport(tlm::tlm_generic_payload& gp, sc_time& delay) {
  if (axi::refuse_unsupported_attributes(gp)) return;   // whole bytes, no WSTRB masks
  const std::uint64_t addr = gp.get_address();
  const std::uint64_t len = gp.get_data_length();
  const bool write = gp.is_write();
  if (!gp.is_read() && !write) {
    gp.set_response_status(tlm::TLM_OK_RESPONSE);  // IGNORE command
    return;
  }
  const std::uint64_t row_bytes = std::uint64_t{p_.bus_width_bytes} << p_.column_bits;
  if (len == 0 || addr + len > capacity_bytes() || addr / row_bytes != (addr + len - 1) / row_bytes) {
    // One request must stay inside one DRAM row; the AXI 4 KB rule guarantees it.
    gp.set_response_status(len == 0 ? tlm::TLM_GENERIC_ERROR_RESPONSE : tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }

  const sc_time now = sc_core::sc_time_stamp();
  const sc_time arrival = now + delay;
  if (!writes_.empty() && writes_last_end_ + t_.wtr_max < now)
    writes_.clear();   // every booked write's tWTR has passed: no later read can be held by one
  if (!reads_.empty() && reads_last_column_ + t_.rtw < now)
    reads_.clear();    // likewise every booked read's tRTW
  const auto slot = queue_.acquire(arrival);
  const sc_time queue_delay = slot.start - arrival;
  stats_.queue_delay_total += queue_delay;
  stats_.queue_delay_max = std::max(stats_.queue_delay_max, queue_delay);

  const ddr4_address d = decode(addr);
  bank_state& b = banks_[d.bank];
  const std::uint64_t burst_bytes = std::uint64_t{p_.bus_width_bytes} * p_.burst_length_beats;
  const std::uint64_t bursts = (addr % burst_bytes + len + burst_bytes - 1) / burst_bytes;
  const unsigned group = d.bank / p_.banks_per_group;
  const sc_time& burst_time = t_.burst;
  const sc_time& ccd_l = t_.ccd_l;
  // A request's BL8s go to one bank, so their column commands are tCCD_L apart.
  const sc_time data_time = times(ccd_l, bursts - 1) + burst_time;
  const sc_time& cas = write ? t_.cwl : t_.cl;
  const sc_time& trcd = t_.trcd;
  const sc_time& trp = t_.trp;
  const sc_time& tras = t_.tras;
  const sc_time& trc = t_.trc;

  sc_time t0 = slot.start + t_.overhead;
  row_outcome outcome{};
  sc_time first_cmd, act, col, data_start, last_col, own_pre_ok;
  bool pushed_by_refresh = false;
  for (;;) {
    const sc_time t = skip_refresh(t0);
    if (t != t0) pushed_by_refresh = true;
    // A refresh since this bank's last use precharged it (all-bank refresh closes rows). A request
    // booked behind the bank's latest (temporal decoupling) finds it as that one left it: it saw no
    // refresh of its own, or an earlier request would get a free, refreshed bank.
    const bool refreshed = refresh_epoch(t) > b.refresh_epoch;
    const std::optional<std::uint32_t> open = refreshed ? std::nullopt : b.open_row;
    bool do_act = true;
    if (open && *open == d.row) {
      outcome = row_outcome::hit;
      do_act = false;
      first_cmd = col = std::max(t, b.next_col);
    } else if (open) {
      outcome = row_outcome::conflict;
      const sc_time pre = std::max({t, b.pre_ok, b.last_act + tras});
      first_cmd = pre;
      act = pre + trp;
    } else {
      outcome = row_outcome::miss;
      first_cmd = act = refreshed ? t : std::max(t, b.pre_ok);
    }
    if (do_act) {
      if (b.ever_activated && !refreshed) act = std::max(act, b.last_act + trc);
      act = act_ready(act, group);
      col = act + trcd;
      // A miss's first command is its ACT, which tRC, tRRD and tFAW may have moved on.
      if (outcome == row_outcome::miss) first_cmd = act;
    }
    col = column_ready(col, group, bursts, write);
    // A hit's first command is its column, which tWTR, tRTW and the bank group's columns may have moved on.
    if (outcome == row_outcome::hit) first_cmd = col;
    data_start = col + cas;
    const sc_time end = data_start + data_time;
    // The whole command sequence must fit before the next refresh starts, and so must the
    // precharge after it: REF needs every bank idle tRP (JESD79-4). The epoch is t's, not the first
    // command's: a conflict's PRE that waits past a refresh start would otherwise run during tRFC.
    // PRE: a read's tRTP after its last column command (its data may still be on the bus), a
    // write's tWR after its last data.
    last_col = col + times(ccd_l, bursts - 1);
    own_pre_ok = write ? end + t_.twr : last_col + t_.trtp;
    const sc_time row_opened = do_act ? act : b.last_act;
    const sc_time precharged = std::max({refreshed ? SC_ZERO_TIME : b.pre_ok, own_pre_ok, row_opened + tras}) + trp;
    const sc_time next_refresh = times(t_.trefi, refresh_epoch(t) + 1);
    if (!p_.refresh_enabled || (end <= next_refresh && precharged <= next_refresh)) break;
    t0 = next_refresh;
    pushed_by_refresh = true;
  }
  for (std::uint64_t k = 0; k < bursts; ++k) data_bus_.book(data_start + times(ccd_l, k), burst_time);
  group_columns_[group].book(col, times(ccd_l, bursts));
  const sc_time end = data_start + data_time;
  if (traced_) book_open_row_trace(d.bank, outcome, d.row, first_cmd, act, end, b.last_act);
  if (outcome != row_outcome::hit) {
    record_act(act, group);
    b.last_act = act;
    b.ever_activated = true;
  }
  b.open_row = d.row;
  b.refresh_epoch = std::max(b.refresh_epoch, refresh_epoch(first_cmd));
  b.next_col = std::max(b.next_col, last_col + ccd_l);
  b.pre_ok = std::max(b.pre_ok, own_pre_ok);
  if (write)
    record_write(col, end, group);
  else
    record_read(col, last_col, group);
  queue_.release(slot.slot, end);

  switch (outcome) {
    case row_outcome::hit: ++stats_.row_hits; break;
    case row_outcome::miss: ++stats_.row_misses; break;
    case row_outcome::conflict: ++stats_.row_conflicts; break;
  }
  last_outcome_ = outcome;
  if (pushed_by_refresh) ++stats_.refresh_stalls;
  if (write) {
    ++stats_.writes;
    stats_.bytes_written += len;
    stats_.burst_bytes_written += bursts * burst_bytes;
  } else {
    ++stats_.reads;
    stats_.bytes_read += len;
    stats_.burst_bytes_read += bursts * burst_bytes;
  }

  if (tx_)
    tx_->slice(tx_bank_tracks_[d.bank], write ? "write" : "read", first_cmd, end,
               {trace::tx_arg::text("outcome", outcome == row_outcome::hit        ? "hit"
                                                : outcome == row_outcome::miss ? "miss"
                                                                               : "conflict"),
                trace::tx_arg::uint("row", d.row), trace::tx_arg::uint("column", d.column),
                trace::tx_arg::uint("bytes", len), trace::tx_arg::hex("address", addr),
                trace::tx_arg::ns("arrival_ns", arrival), trace::tx_arg::ns("queue_wait_ns", queue_delay)});
  transport_dbg(gp);  // move the data
  if (!write)
    if (axi::axi_extension* ext = axi::find_axi(gp)) {
      ext->first_data_time = data_start;   // the first BL8's data; `delay` says when the last is done
      ext->has_first_data = true;
    }
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
  delay = end - now;
}

unsigned ddr4_controller::transport_dbg(tlm::tlm_generic_payload& gp) {
  const std::uint64_t addr = gp.get_address();
  const std::uint64_t len = gp.get_data_length();
  unsigned char* data = gp.get_data_ptr();
  if (addr + len > capacity_bytes()) {
    gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return 0;
  }
  for (std::uint64_t done = 0; done < len;) {
    const std::uint64_t a = addr + done;
    const std::uint64_t page = a / page_bytes, off = a % page_bytes;
    const std::uint64_t n = std::min(len - done, page_bytes - off);
    auto it = pages_.find(page);
    if (gp.is_write()) {
      if (it == pages_.end()) it = pages_.emplace(page, std::vector<std::uint8_t>(page_bytes, 0)).first;
      std::memcpy(it->second.data() + off, data + done, n);
    } else if (gp.is_read()) {
      if (it == pages_.end())
        std::memset(data + done, 0, n);
      else
        std::memcpy(data + done, it->second.data() + off, n);
    }
    done += n;
  }
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
  return static_cast<unsigned>(len);
}

void ddr4_controller::trace(trace::vcd_sink* vcd) {
  if (vcd == nullptr) return;
  for (std::size_t i = 0; i < banks_.size(); ++i)
    traced_ |= vcd->add(open_row_trace_.value(i), std::string(name()) + ".bank" + std::to_string(i) + "_open_row");
}

void ddr4_controller::record_transactions(trace::tx_recorder* recorder) {
  tx_ = recorder;
  tx_bank_tracks_.clear();
  if (recorder == nullptr) return;
  for (std::size_t i = 0; i < banks_.size(); ++i)
    tx_bank_tracks_.push_back(recorder->add_track("DDR4", "bank " + std::to_string(i)));
}

}  // namespace plensim::platform
