// Contention primitives for loosely-timed b_transport models (see docs/timing-model.md).
// A request arriving at local time t (sc_time_stamp() + annotated delay) is served at the
// first time >= t the resource is free; the caller returns the completion in the delay.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <vector>

#include <systemc>

namespace plensim::axi {

// Calendar of non-overlapping busy intervals of one resource (a bus, a channel).
// Gap filling: a request that arrives "earlier" than one already booked (temporal
// decoupling lets initiators run ahead) can still use an earlier free gap.
class reservation_calendar {
 public:
  // Earliest start >= earliest at which [start, start + duration) is free.
  sc_core::sc_time earliest_start(const sc_core::sc_time& earliest,
                                  const sc_core::sc_time& duration) const;
  // Book the earliest gap; returns its start.
  sc_core::sc_time reserve(const sc_core::sc_time& earliest, const sc_core::sc_time& duration);
  // Book a specific interval (caller found it with earliest_start).
  void book(const sc_core::sc_time& start, const sc_core::sc_time& duration);
  // End of the last booking (SC_ZERO_TIME if none).
  sc_core::sc_time free_at() const;
  bool busy_at(const sc_core::sc_time& t) const;
  // Total booked time since construction.
  const sc_core::sc_time& busy_time() const { return busy_total_; }
  std::size_t bookings() const { return bookings_; }

 private:
  void prune();  // forget intervals that ended before the current simulation time
  struct interval {
    sc_core::sc_time start, end;
  };
  using iterator = std::vector<interval>::iterator;
  using const_iterator = std::vector<interval>::const_iterator;
  const_iterator first_starting_after(const sc_core::sc_time& t) const;   // start > t
  iterator first_starting_at_or_after(const sc_core::sc_time& t);          // start >= t
  // Sorted by start, disjoint; those before head_ are pruned. A flat vector rather than a map:
  // the DDR-census rows book ~10^8 intervals a frame into calendars a few dozen long.
  std::vector<interval> busy_;
  std::size_t head_ = 0;
  sc_core::sc_time busy_total_ = sc_core::SC_ZERO_TIME;
  sc_core::sc_time last_end_ = sc_core::SC_ZERO_TIME;
  std::size_t bookings_ = 0;
};

// N identical slots (command-queue entries, outstanding-transaction credits). A slot is
// held from acquire() until the end time given to release().
class slot_pool {
 public:
  explicit slot_pool(std::size_t slots);
  struct grant {
    std::size_t slot;
    sc_core::sc_time start;  // max(earliest, time the slot became free)
  };
  grant acquire(const sc_core::sc_time& earliest);
  // The start acquire(earliest) would grant, without taking the slot.
  sc_core::sc_time earliest_grant(const sc_core::sc_time& earliest) const;
  void release(std::size_t slot, const sc_core::sc_time& end);
  // Slots held or booked past time t (t inclusive), i.e. transactions in flight at t, for t at or
  // after the earliest free slot (a grant's start). Only each slot's latest booking is kept, and
  // that is enough: a slot is re-granted only as the one that frees first, and the first free time
  // never falls, so a slot's earlier bookings ended before any later grant's start.
  std::size_t in_use_at(const sc_core::sc_time& t) const;
  std::size_t size() const { return free_at_.size(); }

 private:
  // Times as sc_time values (ps at the default resolution): the scan in acquire() runs once per
  // command-queue entry, credit and controller slot of every transaction. A held slot's free
  // time is kHeld, so the first minimum is the slot that frees first.
  static constexpr sc_core::sc_time::value_type kHeld = std::numeric_limits<sc_core::sc_time::value_type>::max();
  std::vector<sc_core::sc_time::value_type> free_at_;
  std::vector<sc_core::sc_time::value_type> start_;
};

// Per-cycle port reservation (BRAM ports): at most `ports` accesses per cycle.
class cycle_port_calendar {
 public:
  explicit cycle_port_calendar(unsigned ports, std::uint64_t history_cycles = 1u << 16);
  // First cycle >= cycle with a free port; books it.
  std::uint64_t reserve(std::uint64_t cycle);
  unsigned used_in(std::uint64_t cycle) const;
  std::uint64_t accesses() const { return accesses_; }
  std::uint64_t conflict_cycles() const { return conflict_cycles_; }

 private:
  unsigned ports_;
  std::uint64_t history_cycles_;  // bookings older than newest - history are forgotten
  std::uint64_t newest_ = 0;
  std::map<std::uint64_t, unsigned> used_;
  std::uint64_t accesses_ = 0;
  std::uint64_t conflict_cycles_ = 0;  // sum of cycles accesses were pushed back
};

}  // namespace plensim::axi
