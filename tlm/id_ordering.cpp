#include "tlm/id_ordering.h"

#include <algorithm>
#include <stdexcept>

namespace plensim::axi {

using sc_core::sc_time;

id_ordering::id_ordering(unsigned max_ids) : max_ids_(max_ids) {
  if (max_ids == 0) throw std::invalid_argument("id_ordering: max_ids must be at least 1");
}

sc_time id_ordering::latest_done_up_to(const queue& txs, const sc_time& t) {
  if (txs.empty()) return sc_core::SC_ZERO_TIME;
  if (txs.back().issue <= t) return txs.back().latest_done;   // the usual case: issued after all booked
  const auto after = first_issued_after(txs, t);
  return after == txs.begin() ? sc_core::SC_ZERO_TIME : std::prev(after)->latest_done;
}

std::size_t id_ordering::ids_in_flight_at(const sc_time& t) const {
  return static_cast<std::size_t>(
      std::count_if(by_id_.begin(), by_id_.end(), [&](const auto& entry) { return in_flight_at(entry.second, t); }));
}

sc_time id_ordering::accept_time(std::uint32_t id, const sc_time& earliest) const {
  if (by_id_.size() < max_ids_) return earliest;   // fewer IDs booked at all than the limit
  const auto own = by_id_.find(id);
  auto admissible = [&](const sc_time& t) {
    if (own != by_id_.end() && in_flight_at(own->second, t)) return true;   // joins its ID's queue
    return ids_in_flight_at(t) < max_ids_;
  };
  if (admissible(earliest)) return earliest;
  // The number of IDs in flight only falls when a transaction completes: try those times in order.
  std::vector<sc_time> completions;
  for (const auto& [other, txs] : by_id_)
    for (const in_flight& x : txs)
      if (x.done > earliest) completions.push_back(x.done);
  std::sort(completions.begin(), completions.end());
  for (const sc_time& t : completions)
    if (admissible(t)) return t;
  return completions.empty() ? earliest : completions.back();
}

sc_time id_ordering::completion_floor(std::uint32_t id, const sc_time& issue) const {
  const auto own = by_id_.find(id);
  // a tie in issue time: the one booked first was issued first
  return own == by_id_.end() ? sc_core::SC_ZERO_TIME : latest_done_up_to(own->second, issue);
}

void id_ordering::book(std::uint32_t id, const sc_time& issue, const sc_time& done) {
  queue& txs = by_id_[id];
  if (txs.empty() || txs.back().issue <= issue) {   // the usual case: bookings come nearly in issue order
    txs.push_back({issue, done, std::max(txs.empty() ? sc_core::SC_ZERO_TIME : txs.back().latest_done, done)});
    return;
  }
  // After those issued at or before it.
  auto at = first_issued_after(txs, issue);
  const sc_time before = at == txs.begin() ? sc_core::SC_ZERO_TIME : std::prev(at)->latest_done;
  at = txs.insert(at, {issue, done, std::max(before, done)});
  for (auto it = std::next(at); it != txs.end(); ++it) it->latest_done = std::max(it->latest_done, done);
}

void id_ordering::retire_before(const sc_time& now) {
  // From the oldest issue on: a transaction completed before now bounds no later one, and the
  // running maxima of those after it stay valid (a floor below now never holds a response back).
  for (auto it = by_id_.begin(); it != by_id_.end();) {
    queue& txs = it->second;
    while (!txs.empty() && txs.front().done < now) txs.pop_front();
    it = txs.empty() ? by_id_.erase(it) : std::next(it);
  }
}

}  // namespace plensim::axi
