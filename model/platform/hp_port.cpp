#include "model/platform/hp_port.h"

#include <algorithm>

#include "tlm/axi_extension.h"
#include "model/trace/tx_trace.h"
#include "tlm/base_protocol.h"
#include "tlm/burst_rules.h"
#include "tlm/clock_edge.h"

namespace plensim::platform {

using sc_core::sc_time;
using sc_core::SC_NS;

namespace {
std::size_t credits(unsigned issuing, unsigned fifo_beats, unsigned slice_beats) {
  // Issuing needs FIFO space for a whole slice (UG1085: "needs FIFO space").
  return std::max<std::size_t>(1, std::min<std::size_t>(issuing, fifo_beats / slice_beats));
}
}  // namespace

hp_port::hp_port(sc_core::sc_module_name name, hp_port_params params)
    : sc_module(name),
      s_axi("s_axi"),
      m_axi_ps("m_axi_ps"),
      p_(params),
      cycle_(1000.0 / params.clock_mhz, SC_NS),
      rd_cmd_queue_(params.read_cmd_queue_depth),
      wr_cmd_queue_(params.write_cmd_queue_depth),
      rd_credits_(credits(params.issuing_capability, params.read_fifo_beats, params.ps_max_burst_beats)),
      wr_credits_(credits(params.issuing_capability, params.write_fifo_beats, params.ps_max_burst_beats)),
      rd_order_(params.max_ids),
      wr_order_(params.max_ids) {
  s_axi.register_b_transport(this, &hp_port::b_transport);
  s_axi.register_transport_dbg(this, &hp_port::transport_dbg);
  SC_HAS_PROCESS(hp_port);
  SC_METHOD(apply_trace_changes);
  sensitive << outstanding_trace_.event();
  dont_initialize();
}

void hp_port::b_transport(tlm::tlm_generic_payload& gp, sc_time& delay) {
  // Its bursts go on to the DDR as whole beats, with no byte enables to carry: refused here, before
  // they take a queue entry.
  if (axi::refuse_unsupported_attributes(gp)) return;
  const bool read = gp.is_read();
  if (!read && !gp.is_write()) {
    gp.set_response_status(tlm::TLM_OK_RESPONSE);
    return;
  }
  const sc_time now = sc_core::sc_time_stamp();
  const sc_time arrival = now + delay;
  const std::uint64_t addr = gp.get_address();
  const std::uint64_t len = gp.get_data_length();

  axi::axi_extension* ext = axi::find_axi(gp);
  const unsigned beat_bytes = ext ? ext->beat_size_bytes : p_.data_width_bytes;
  if (beat_bytes == 0) {   // no AXI beat (the protocol checker names it); nothing to slice
    gp.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
    return;
  }

  const std::uint32_t id = ext ? ext->id : 0;
  axi::id_ordering& order = read ? rd_order_ : wr_order_;
  order.retire_before(now);

  // Accept into the command queue (held until the whole PL command completes) once an entry is
  // free and the command's ID may be in flight. ARREADY / AWREADY are sampled on a PL clock edge:
  // a queue entry freed between edges by a completion from the PS side takes the next command at
  // the next edge. The ID is checked again at the grant when the command waited for an entry:
  // another ID booked earlier in the call order may be in flight by then (facts §4: max_ids).
  axi::slot_pool& queue = read ? rd_cmd_queue_ : wr_cmd_queue_;
  sc_time admitted = order.accept_time(id, arrival);
  sc_time granted = axi::edge_at_or_after(queue.earliest_grant(admitted), cycle_);
  while (granted > admitted) {
    const sc_time again = order.accept_time(id, granted);
    if (again == granted) break;
    admitted = again;
    granted = axi::edge_at_or_after(queue.earliest_grant(admitted), cycle_);
  }
  auto entry = queue.acquire(granted);
  entry.start = granted;   // the edge may lie a tolerance before the entry's release (clock_edge.h)
  // The edge may lie a tolerance before the arrival (clock_edge.h): that is no wait (sc_time is unsigned).
  const sc_time accept_wait = entry.start > arrival ? entry.start - arrival : sc_core::SC_ZERO_TIME;
  stats_.accept_wait_total += accept_wait;
  const std::size_t outstanding = queue.in_use_at(entry.start);
  if (read) stats_.max_outstanding_reads = std::max(stats_.max_outstanding_reads, outstanding);
  else stats_.max_outstanding_writes = std::max(stats_.max_outstanding_writes, outstanding);
  if (ext) {
    ext->issuing_port = name();
    ext->issue_time = entry.start;
  }

  // Narrow PL beats share the PS side's 128-bit beats when the burst may be modified (AxCACHE[1]:
  // upsizing); otherwise each narrow beat takes a PS beat of its own (expansion; UG1085, facts §4).
  const bool upsized = beat_bytes < hp_ps_side_width_bytes && ext && (ext->cache & 0b0010) != 0;
  const unsigned ps_beat_bytes = upsized ? hp_ps_side_width_bytes : beat_bytes;
  const axi::burst whole{addr, axi::beats_touched(addr, len, ps_beat_bytes), ps_beat_bytes, len};
  const std::uint64_t pl_beats = axi::beats_touched(addr, len, beat_bytes);
  axi::slot_pool& credits_pool = read ? rd_credits_ : wr_credits_;
  axi::reservation_calendar& addr_chan = read ? ar_chan_ : aw_chan_;
  axi::reservation_calendar& data_chan = read ? r_chan_ : w_chan_;
  const sc_time req_lat = cycle_ * p_.afi_request_latency_cycles;
  const sc_time resp_lat = cycle_ * p_.afi_response_latency_cycles;

  sc_time next_cmd = entry.start;
  sc_time done = entry.start;
  // No response before those of the same ID issued earlier; the slices of one command share its ID.
  sc_time order_floor = order.completion_floor(id, entry.start);
  auto hold_for_order = [&](sc_time t) {
    if (t >= order_floor) return t;
    ++stats_.responses_held_for_order;
    stats_.order_hold_total += order_floor - t;
    return order_floor;
  };
  tlm::tlm_response_status status = tlm::TLM_OK_RESPONSE;
  for (const axi::burst& s : axi::slice_burst(whole, p_.ps_max_burst_beats)) {
    const std::uint64_t slice_pl_beats = axi::beats_touched(s.addr, s.bytes, beat_bytes);   // on the PL side's channels
    const sc_time beats_time = cycle_ * static_cast<double>(slice_pl_beats);
    const auto credit = credits_pool.acquire(next_cmd);
    sc_time t = axi::edge_at_or_after(credit.start, cycle_);   // a credit freed between edges, too
    if (!read) t = data_chan.reserve(t, beats_time) + beats_time;  // W beats into the write FIFO
    const sc_time issue = addr_chan.reserve(t, cycle_);
    next_cmd = issue + cycle_;

    axi::axi_extension sub_ext = ext ? *ext : axi::make_incr(s);
    sub_ext.burst_len_beats = s.beats;
    sub_ext.beat_size_bytes = ps_beat_bytes;
    sub_ext.issuing_port = name();
    sub_ext.issue_time = issue;
    sub_ext.has_first_data = false;   // the DDR and the XPI set it for this slice
    axi::payload_pool::lease lease = sub_payloads_.acquire(sub_ext);
    tlm::tlm_generic_payload& sub = lease.payload();
    sub.set_command(gp.get_command());
    sub.set_address(s.addr);
    sub.set_data_ptr(gp.get_data_ptr() + (s.addr - addr));
    sub.set_data_length(static_cast<unsigned>(s.bytes));
    sub.set_streaming_width(static_cast<unsigned>(s.bytes));

    // The edge may lie a tolerance before now (clock_edge.h): that is no delay (sc_time is unsigned).
    sc_time d = issue + req_lat > now ? issue + req_lat - now : sc_core::SC_ZERO_TIME;
    m_axi_ps->b_transport(sub, d);
    if (sub.get_response_status() != tlm::TLM_OK_RESPONSE) status = sub.get_response_status();
    sc_time end = now + d + resp_lat;
    if (read) {
      // R beats to the PL as the PS beats arrive (cut-through through the read FIFO): a beat one
      // PL cycle after its PS beat, so the first waits for the first PS beat and the last for the
      // last; PS beats in between are taken as evenly spaced.
      const axi::axi_extension* answered = axi::find_axi(sub);
      const sc_time first = answered && answered->has_first_data ? answered->first_data_time + resp_lat : end;
      const sc_time rest = cycle_ * static_cast<double>(slice_pl_beats - 1);
      const sc_time ready = std::max(first, end > rest ? end - rest : first);
      // The PL side of the read FIFO hands a beat over on a PL clock edge. The slice's R beats wait
      // for the responses of the same ID before them (this command's earlier slices included);
      // held for order only when that, not the R channel, makes them later.
      // (Only a floor after `ready` can hold them: the R channel's own start is looked up then.)
      const bool floor_later = order_floor > ready;
      const sc_time unheld = floor_later ? data_chan.earliest_start(axi::edge_at_or_after(ready, cycle_), beats_time) : sc_time();
      const sc_time start = data_chan.reserve(axi::edge_at_or_after(std::max(ready, order_floor), cycle_), beats_time);
      if (floor_later && start > unheld) {
        ++stats_.responses_held_for_order;
        stats_.order_hold_total += start - unheld;
      }
      end = start + beats_time;
      order_floor = end;
    }
    credits_pool.release(credit.slot, end);
    done = std::max(done, end);
    ++stats_.ps_bursts;
    (read ? stats_.read_busy_cycles : stats_.write_busy_cycles) += slice_pl_beats;
  }
  if (!read) done = axi::edge_at_or_after(hold_for_order(done), cycle_);   // BRESP in order, on a PL edge
  order.book(id, entry.start, done);
  queue.release(entry.slot, done);
  if (traced_) {   // outstanding from the accept to the completion
    outstanding_trace_.add_at(read ? 0 : 1, entry.start, +1);
    outstanding_trace_.add_at(read ? 0 : 1, done, -1);
  }

  if (read) {
    ++stats_.read_transactions;
    stats_.bytes_read += len;
  } else {
    ++stats_.write_transactions;
    stats_.bytes_written += len;
  }
  if (tx_)
    tx_->slice(read ? tx_read_track_ : tx_write_track_, read ? "read" : "write", entry.start, done,
               {trace::tx_arg::hex("address", addr), trace::tx_arg::uint("bytes", len),
                trace::tx_arg::uint("beats", pl_beats), trace::tx_arg::ns("latency_ns", done - arrival),
                trace::tx_arg::ns("issue_ns", arrival), trace::tx_arg::ns("queue_wait_ns", accept_wait)});
  gp.set_response_status(status);
  delay = done > now ? done - now : sc_core::SC_ZERO_TIME;   // a zero-length command's edge may lie just before now
}

unsigned hp_port::transport_dbg(tlm::tlm_generic_payload& gp) { return m_axi_ps->transport_dbg(gp); }

void hp_port::trace(trace::vcd_sink* vcd) {
  if (vcd == nullptr) return;
  traced_ |= vcd->add(outstanding_trace_.value(0), std::string(name()) + ".rd_outstanding");
  traced_ |= vcd->add(outstanding_trace_.value(1), std::string(name()) + ".wr_outstanding");
}

void hp_port::record_transactions(trace::tx_recorder* recorder) {
  tx_ = recorder;
  if (recorder == nullptr) return;
  tx_read_track_ = recorder->add_track(basename(), "read");
  tx_write_track_ = recorder->add_track(basename(), "write");
}

}  // namespace plensim::platform
