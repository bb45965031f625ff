// AXI transaction ordering by ID on one channel (read or write) of a slave port.
//
// AMBA AXI (IHI0022, "Transaction ordering"): responses to transactions with the same ID return in
// the order the transactions were issued; different IDs may complete in any order. A slave may
// also bound how many different IDs it has in flight (the ZynqMP HP ports: at most 8 unique IDs
// per port per channel, facts §4).
//
// The model books transactions loosely timed, so they reach the port in call order, not always in
// issue order (a pipelined stage books several reads ahead). The tracker therefore keeps each
// ID's transactions by issue time: a new transaction waits for every same-ID transaction issued
// before it. One booked earlier in the call order but issued later keeps its booking.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>

#include <systemc>

namespace plensim::axi {

class id_ordering {
 public:
  explicit id_ordering(unsigned max_ids);

  // Earliest time >= `earliest` at which a transaction of `id` may be accepted: at once if `id`
  // is in flight then or fewer than max_ids IDs are, else when enough other IDs have completed.
  sc_core::sc_time accept_time(std::uint32_t id, const sc_core::sc_time& earliest) const;
  // Latest completion of the transactions of `id` issued before `issue` (SC_ZERO_TIME if none):
  // the response of a transaction issued at `issue` cannot come before it.
  sc_core::sc_time completion_floor(std::uint32_t id, const sc_core::sc_time& issue) const;
  // Books a transaction of `id` in flight from `issue` to `done`.
  void book(std::uint32_t id, const sc_core::sc_time& issue, const sc_core::sc_time& done);
  // Forgets the transactions completed before `now`: no later transaction can be issued before
  // `now`, so they bound nothing any more.
  void retire_before(const sc_core::sc_time& now);

  unsigned max_ids() const { return max_ids_; }
  // IDs with a transaction in flight at time t (issued at or before t, completing after t).
  std::size_t ids_in_flight_at(const sc_core::sc_time& t) const;

 private:
  // One ID's transactions by issue time, each with the latest completion among it and those
  // issued before it: the floor of a new response is one binary search.
  struct in_flight {
    sc_core::sc_time issue, done, latest_done;
  };
  using queue = std::deque<in_flight>;
  // The first transaction issued after t (ties: those booked earlier were issued earlier).
  template <typename Queue>
  static auto first_issued_after(Queue& txs, const sc_core::sc_time& t) {
    return std::upper_bound(txs.begin(), txs.end(), t, [](const sc_core::sc_time& v, const in_flight& x) { return v < x.issue; });
  }
  static sc_core::sc_time latest_done_up_to(const queue& txs, const sc_core::sc_time& t);
  static bool in_flight_at(const queue& txs, const sc_core::sc_time& t) { return latest_done_up_to(txs, t) > t; }

  unsigned max_ids_;
  std::map<std::uint32_t, queue> by_id_;
};

}  // namespace plensim::axi
