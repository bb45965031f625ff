#include "tlm/resource_calendar.h"

#include <algorithm>
#include <stdexcept>

namespace plensim::axi {

using sc_core::sc_time;

reservation_calendar::const_iterator reservation_calendar::first_starting_after(const sc_time& t) const {
  return std::upper_bound(busy_.cbegin() + static_cast<std::ptrdiff_t>(head_), busy_.cend(), t,
                          [](const sc_time& v, const interval& x) { return v < x.start; });
}

reservation_calendar::iterator reservation_calendar::first_starting_at_or_after(const sc_time& t) {
  return std::lower_bound(busy_.begin() + static_cast<std::ptrdiff_t>(head_), busy_.end(), t,
                          [](const interval& x, const sc_time& v) { return x.start < v; });
}

sc_time reservation_calendar::earliest_start(const sc_time& earliest, const sc_time& duration) const {
  sc_time start = earliest;
  auto it = first_starting_after(start);
  if (it != busy_.cbegin() + static_cast<std::ptrdiff_t>(head_)) {
    const auto prev = std::prev(it);
    if (prev->end > start) start = prev->end;
  }
  for (; it != busy_.cend(); ++it) {
    if (it->start >= start + duration) break;  // the gap before this booking fits
    if (it->end > start) start = it->end;
  }
  return start;
}

void reservation_calendar::book(const sc_time& start, const sc_time& duration) {
  prune();
  if (duration == sc_core::SC_ZERO_TIME) return;
  const sc_time end = start + duration;
  busy_total_ += duration;
  last_end_ = std::max(last_end_, end);
  ++bookings_;
  // The usual case: at or after the last booking (the calendar fills in time order).
  if (busy_.size() == head_ || busy_.back().end <= start) {
    if (busy_.size() > head_ && busy_.back().end == start)
      busy_.back().end = end;   // join the adjacent predecessor
    else
      busy_.push_back({start, end});
    return;
  }
  // Merge with an adjacent predecessor / successor to keep the calendar short.
  sc_time s = start, e = end;
  auto next = first_starting_at_or_after(start);
  if (next != busy_.begin() + static_cast<std::ptrdiff_t>(head_)) {
    const auto prev = std::prev(next);
    if (prev->end == start) {
      s = prev->start;
      next = busy_.erase(prev);
    }
  }
  auto after = first_starting_at_or_after(end);
  if (after != busy_.end() && after->start == end) {
    e = after->end;
    busy_.erase(after);
  }
  auto at = first_starting_at_or_after(s);
  if (at != busy_.end() && at->start == s)
    at->end = e;
  else
    busy_.insert(at, {s, e});
}

sc_time reservation_calendar::reserve(const sc_time& earliest, const sc_time& duration) {
  prune();
  const sc_time start = earliest_start(earliest, duration);
  book(start, duration);
  return start;
}

sc_time reservation_calendar::free_at() const { return last_end_; }

bool reservation_calendar::busy_at(const sc_time& t) const {
  const auto it = first_starting_after(t);
  if (it == busy_.cbegin() + static_cast<std::ptrdiff_t>(head_)) return false;
  return std::prev(it)->end > t;
}

void reservation_calendar::prune() {
  const sc_time now = sc_core::sc_time_stamp();
  while (head_ < busy_.size() && busy_[head_].end <= now) ++head_;
  if (head_ > 32 && 2 * head_ > busy_.size()) {   // compact now and then, not on every step
    busy_.erase(busy_.begin(), busy_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
}

slot_pool::slot_pool(std::size_t slots) : free_at_(slots, 0), start_(slots, 0) {
  if (slots == 0) throw std::invalid_argument("slot_pool: zero slots");
}

namespace {
template <typename Times>
auto first_free_slot(Times& free_at, sc_core::sc_time::value_type held) {
  const auto first_free = std::min_element(free_at.begin(), free_at.end());   // the first of equal ones
  if (*first_free == held)
    throw std::logic_error("slot_pool: all slots held (acquire without release in one call chain)");
  return first_free;
}
}  // namespace

slot_pool::grant slot_pool::acquire(const sc_time& earliest) {
  const auto first_free = first_free_slot(free_at_, kHeld);
  const auto best = static_cast<std::size_t>(first_free - free_at_.begin());
  start_[best] = std::max(earliest.value(), free_at_[best]);
  free_at_[best] = kHeld;
  return {best, sc_time::from_value(start_[best])};
}

sc_time slot_pool::earliest_grant(const sc_time& earliest) const {
  return sc_time::from_value(std::max(earliest.value(), *first_free_slot(free_at_, kHeld)));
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
