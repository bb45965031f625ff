#include "tlm/resource_calendar.h"

#include <algorithm>
#include <stdexcept>

namespace plensim::axi {

using sc_core::sc_time;

sc_time reservation_calendar::earliest_start(const sc_time& earliest, const sc_time& duration) const {
  sc_time start = earliest;
  auto it = busy_.upper_bound(start);
  if (it != busy_.begin()) {
    auto prev = std::prev(it);
    if (prev->second > start) start = prev->second;
  }
  for (; it != busy_.end(); ++it) {
    if (it->first >= start + duration) break;  // the gap before this booking fits
    if (it->second > start) start = it->second;
  }
  return start;
}

void reservation_calendar::book(const sc_time& start, const sc_time& duration) {
  prune();
  if (duration == sc_core::SC_ZERO_TIME) return;
  const sc_time end = start + duration;
  // Merge with an adjacent predecessor / successor to keep the map small.
  auto next = busy_.lower_bound(start);
  sc_time s = start, e = end;
  if (next != busy_.begin()) {
    auto prev = std::prev(next);
    if (prev->second == start) {
      s = prev->first;
      busy_.erase(prev);
    }
  }
  next = busy_.find(end);
  if (next != busy_.end()) {
    e = next->second;
    busy_.erase(next);
  }
  busy_[s] = e;
  busy_total_ += duration;
  last_end_ = std::max(last_end_, end);
  ++bookings_;
}

sc_time reservation_calendar::reserve(const sc_time& earliest, const sc_time& duration) {
  prune();
  const sc_time start = earliest_start(earliest, duration);
  book(start, duration);
  return start;
}

sc_time reservation_calendar::free_at() const { return last_end_; }

bool reservation_calendar::busy_at(const sc_time& t) const {
  auto it = busy_.upper_bound(t);
  if (it == busy_.begin()) return false;
  return std::prev(it)->second > t;
}

void reservation_calendar::prune() {
  const sc_time now = sc_core::sc_time_stamp();
  while (!busy_.empty() && busy_.begin()->second <= now) busy_.erase(busy_.begin());
}

slot_pool::slot_pool(std::size_t slots) : free_at_(slots, 0), start_(slots, 0) {
  if (slots == 0) throw std::invalid_argument("slot_pool: zero slots");
}

slot_pool::grant slot_pool::acquire(const sc_time& earliest) {
  const auto first_free = std::min_element(free_at_.begin(), free_at_.end());   // the first of equal ones
  if (*first_free == kHeld)
    throw std::logic_error("slot_pool: all slots held (acquire without release in one call chain)");
  const auto best = static_cast<std::size_t>(first_free - free_at_.begin());
  start_[best] = std::max(earliest.value(), free_at_[best]);
  free_at_[best] = kHeld;
  return {best, sc_time::from_value(start_[best])};
}

void slot_pool::release(std::size_t slot, const sc_time& end) {
  if (free_at_.at(slot) != kHeld) throw std::logic_error("slot_pool: release of a slot that is not held");
  free_at_[slot] = end.value();
}

std::size_t slot_pool::in_use_at(const sc_time& t) const {
  std::size_t n = 0;
  const sc_core::sc_time::value_type at = t.value();
  for (std::size_t i = 0; i < free_at_.size(); ++i)
    if (free_at_[i] == kHeld || (start_[i] <= at && free_at_[i] > at)) ++n;
  return n;
}

cycle_port_calendar::cycle_port_calendar(unsigned ports, std::uint64_t history_cycles)
    : ports_(ports), history_cycles_(history_cycles) {
  if (ports == 0) throw std::invalid_argument("cycle_port_calendar: zero ports");
}

std::uint64_t cycle_port_calendar::reserve(std::uint64_t cycle) {
  std::uint64_t c = cycle;
  for (auto it = used_.lower_bound(c); it != used_.end() && it->first == c && it->second >= ports_;
       it = used_.lower_bound(c))
    ++c;
  ++used_[c];
  ++accesses_;
  conflict_cycles_ += c - cycle;
  newest_ = std::max(newest_, c);
  if (newest_ > history_cycles_) used_.erase(used_.begin(), used_.lower_bound(newest_ - history_cycles_));
  return c;
}

unsigned cycle_port_calendar::used_in(std::uint64_t cycle) const {
  auto it = used_.find(cycle);
  return it == used_.end() ? 0 : it->second;
}

}  // namespace plensim::axi
