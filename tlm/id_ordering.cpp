#include "tlm/id_ordering.h"

#include <algorithm>
#include <stdexcept>

namespace plensim::axi {

using sc_core::sc_time;

id_ordering::id_ordering(unsigned max_ids) : max_ids_(max_ids) {
  if (max_ids == 0) throw std::invalid_argument("id_ordering: max_ids must be at least 1");
}

bool id_ordering::in_flight_at(const std::vector<in_flight>& txs, const sc_time& t) const {
  return std::any_of(txs.begin(), txs.end(), [&](const in_flight& x) { return x.issue <= t && t < x.done; });
}

std::size_t id_ordering::ids_in_flight_at(const sc_time& t) const {
  return static_cast<std::size_t>(
      std::count_if(by_id_.begin(), by_id_.end(), [&](const auto& entry) { return in_flight_at(entry.second, t); }));
}

sc_time id_ordering::accept_time(std::uint32_t id, const sc_time& earliest) const {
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
  sc_time floor = sc_core::SC_ZERO_TIME;
  const auto own = by_id_.find(id);
  if (own == by_id_.end()) return floor;
  for (const in_flight& x : own->second)
    if (x.issue <= issue) floor = std::max(floor, x.done);   // a tie: the one booked first was issued first
  return floor;
}

void id_ordering::book(std::uint32_t id, const sc_time& issue, const sc_time& done) {
  by_id_[id].push_back({issue, done});
}

void id_ordering::retire_before(const sc_time& now) {
  for (auto it = by_id_.begin(); it != by_id_.end();) {
    std::vector<in_flight>& txs = it->second;
    txs.erase(std::remove_if(txs.begin(), txs.end(), [&](const in_flight& x) { return x.done < now; }), txs.end());
    it = txs.empty() ? by_id_.erase(it) : std::next(it);
  }
}

}  // namespace plensim::axi
