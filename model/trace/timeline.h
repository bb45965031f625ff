#pragma once
// Values for a VCD whose changes a loosely-timed model books ahead of simulated time: an access's
// whole timeline (accept, DRAM commands, completion) is computed when it arrives. Each change is
// kept until its own time and applied then, so a waveform shows an outstanding counter rising at
// accept and falling at completion, and a DRAM row opening at its ACT, not at the booking.
//
// The owning module runs apply() from an SC_METHOD sensitive to event() (dont_initialize); the
// traced ints are value(channel), fixed in number at construction so that sc_trace may hold them.
#include <cstdint>
#include <queue>
#include <vector>

#include <systemc>

namespace plensim::trace {

class timeline {
 public:
  timeline(std::size_t channels, int initial) : values_(channels, initial), tags_(channels, 0) {}

  int& value(std::size_t channel) { return values_[channel]; }
  int current(std::size_t channel) const { return values_[channel]; }

  // At time t (not before now): add `delta` to the channel.
  void add_at(std::size_t channel, const sc_core::sc_time& t, int delta) { push({t, 0, channel, kind::add, delta, 0}); }
  // At time t: set the channel to `to`, under the tag `tag` (e.g. the ACT that opened a row).
  void set_at(std::size_t channel, const sc_core::sc_time& t, int to, std::uint64_t tag) {
    push({t, 0, channel, kind::set, to, tag});
  }
  // At time t: set the channel to `to` only if it still holds the value set under `tag` (a close
  // booked for a row that a later ACT has replaced by then is dropped).
  void reset_at(std::size_t channel, const sc_core::sc_time& t, int to, std::uint64_t tag) {
    push({t, 0, channel, kind::reset, to, tag});
  }

  // Applies every change due by now and arms the event for the next one.
  void apply();
  sc_core::sc_event& event() { return due_; }

 private:
  enum class kind { add, set, reset };
  struct change {
    sc_core::sc_time t;
    std::uint64_t order;  // booking order among changes of one time
    std::size_t channel;
    kind what;
    int value;
    std::uint64_t tag;
  };
  struct later {
    bool operator()(const change& a, const change& b) const { return a.t != b.t ? a.t > b.t : a.order > b.order; }
  };
  void push(change c);

  std::vector<int> values_;
  std::vector<std::uint64_t> tags_;
  std::priority_queue<change, std::vector<change>, later> pending_;
  std::uint64_t next_order_ = 0;
  sc_core::sc_event due_;
};

}  // namespace plensim::trace
