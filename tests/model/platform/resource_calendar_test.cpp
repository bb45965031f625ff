// Contention primitives (tlm/resource_calendar.h).
#include <catch2/catch.hpp>

#include "tlm/resource_calendar.h"

using plensim::axi::cycle_port_calendar;
using plensim::axi::reservation_calendar;
using plensim::axi::slot_pool;
using sc_core::sc_time;
using sc_core::SC_NS;

TEST_CASE("reservation calendar serves a busy resource after its booking", "[platform][calendar]") {
  reservation_calendar c;
  CHECK(c.reserve(sc_time(0, SC_NS), sc_time(10, SC_NS)) == sc_time(0, SC_NS));
  CHECK(c.reserve(sc_time(5, SC_NS), sc_time(10, SC_NS)) == sc_time(10, SC_NS));  // max(t, free)
  CHECK(c.busy_time() == sc_time(20, SC_NS));
}

TEST_CASE("reservation calendar fills an earlier gap", "[platform][calendar]") {
  reservation_calendar c;
  c.reserve(sc_time(100, SC_NS), sc_time(10, SC_NS));  // booked by a process running ahead
  CHECK(c.reserve(sc_time(0, SC_NS), sc_time(50, SC_NS)) == sc_time(0, SC_NS));    // fits before it
  CHECK(c.reserve(sc_time(60, SC_NS), sc_time(50, SC_NS)) == sc_time(110, SC_NS)); // does not fit
}

TEST_CASE("reservation calendar joins adjacent bookings and finds the gap a duration fits", "[platform][calendar]") {
  reservation_calendar c;
  c.book(sc_time(10, SC_NS), sc_time(10, SC_NS));   // [10, 20)
  c.book(sc_time(0, SC_NS), sc_time(10, SC_NS));    // [0, 10): joins it, [0, 20)
  c.book(sc_time(30, SC_NS), sc_time(10, SC_NS));   // [30, 40)
  CHECK(c.earliest_start(sc_time(0, SC_NS), sc_time(5, SC_NS)) == sc_time(20, SC_NS));
  CHECK(c.earliest_start(sc_time(0, SC_NS), sc_time(10, SC_NS)) == sc_time(20, SC_NS));   // [20, 30) fits 10
  CHECK(c.earliest_start(sc_time(0, SC_NS), sc_time(11, SC_NS)) == sc_time(40, SC_NS));
  CHECK(c.busy_at(sc_time(15, SC_NS)));
  CHECK_FALSE(c.busy_at(sc_time(25, SC_NS)));
  CHECK(c.busy_time() == sc_time(30, SC_NS));
  CHECK(c.free_at() == sc_time(40, SC_NS));
}

namespace {
// Every 10 ns a booking [t + 2, t + 5): the calendar forgets those that ended (and now and then
// compacts its storage) while a process moves on through simulated time.
struct calendar_walker : sc_core::sc_module {
  reservation_calendar calendar;
  int steps = 0, wrong_answers = 0;
  explicit calendar_walker(sc_core::sc_module_name n) : sc_module(n) {
    SC_HAS_PROCESS(calendar_walker);
    SC_THREAD(walk);
  }
  void walk() {
    for (; steps < 200; ++steps) {
      const sc_time t = sc_core::sc_time_stamp();
      calendar.book(t + sc_time(2, SC_NS), sc_time(3, SC_NS));
      // 2 ns fit before the new booking; 3 ns only after it
      if (calendar.earliest_start(t, sc_time(2, SC_NS)) != t) ++wrong_answers;
      if (calendar.earliest_start(t, sc_time(3, SC_NS)) != t + sc_time(5, SC_NS)) ++wrong_answers;
      if (calendar.busy_at(t + sc_time(1, SC_NS)) || !calendar.busy_at(t + sc_time(4, SC_NS))) ++wrong_answers;
      sc_core::wait(10, SC_NS);
    }
  }
};
}  // namespace

TEST_CASE("reservation calendar forgets past bookings as time passes and still answers for the future", "[platform][calendar]") {
  calendar_walker w("walker");
  sc_core::sc_start();
  CHECK(w.steps == 200);
  CHECK(w.wrong_answers == 0);
  CHECK(w.calendar.busy_time() == sc_time(600, SC_NS));   // 200 bookings of 3 ns
  CHECK(w.calendar.bookings() == 200);
}

TEST_CASE("slot pool makes the N+1th holder wait for the first release", "[platform][calendar]") {
  slot_pool p(2);
  auto a = p.acquire(sc_time(0, SC_NS));
  p.release(a.slot, sc_time(30, SC_NS));
  auto b = p.acquire(sc_time(0, SC_NS));
  p.release(b.slot, sc_time(40, SC_NS));
  auto c = p.acquire(sc_time(0, SC_NS));
  CHECK(c.start == sc_time(30, SC_NS));
  p.release(c.slot, sc_time(50, SC_NS));
  CHECK(p.in_use_at(sc_time(35, SC_NS)) == 2);
}

TEST_CASE("slot pool counts the bookings in flight when they were made out of time order", "[platform][calendar]") {
  // Loosely timed callers book a later command before an earlier one. A slot is re-granted only as
  // the one that frees first, so its latest booking is all in_use_at needs at a grant's start.
  slot_pool p(2);
  p.release(p.acquire(sc_time(500, SC_NS)).slot, sc_time(700, SC_NS));   // slot 0: 500..700
  p.release(p.acquire(sc_time(0, SC_NS)).slot, sc_time(300, SC_NS));     // slot 1: 0..300
  const auto c = p.acquire(sc_time(0, SC_NS));                            // slot 1 again, from 300
  CHECK(c.start == sc_time(300, SC_NS));
  p.release(c.slot, sc_time(900, SC_NS));
  CHECK(p.in_use_at(sc_time(300, SC_NS)) == 1);   // 0..300 has ended, 500..700 not begun
  CHECK(p.in_use_at(sc_time(600, SC_NS)) == 2);
}

TEST_CASE("slot pool tells the start an acquire would get without taking the slot", "[platform][calendar]") {
  slot_pool p(2);
  p.release(p.acquire(sc_time(0, SC_NS)).slot, sc_time(30, SC_NS));
  p.release(p.acquire(sc_time(0, SC_NS)).slot, sc_time(40, SC_NS));
  CHECK(p.earliest_grant(sc_time(0, SC_NS)) == sc_time(30, SC_NS));    // the slot that frees first
  CHECK(p.earliest_grant(sc_time(35, SC_NS)) == sc_time(35, SC_NS));   // one is free by then
  CHECK(p.earliest_grant(sc_time(0, SC_NS)) == sc_time(30, SC_NS));    // asking took nothing
  CHECK(p.acquire(sc_time(0, SC_NS)).start == sc_time(30, SC_NS));
}

TEST_CASE("slot pool grants the slot that frees first, the lower one of equals", "[platform][calendar]") {
  // The choice decides which DDR queue entry or HP credit a transaction takes; the pinned cycle
  // counts depend on it being deterministic.
  slot_pool p(3);
  for (const int end_ns : {50, 20, 20}) p.release(p.acquire(sc_time(0, SC_NS)).slot, sc_time(end_ns, SC_NS));
  const auto g = p.acquire(sc_time(0, SC_NS));
  CHECK(g.slot == 1);   // slots 1 and 2 free at 20 ns: the lower
  CHECK(g.start == sc_time(20, SC_NS));
  CHECK(p.earliest_grant(sc_time(0, SC_NS)) == sc_time(20, SC_NS));   // slot 2; slot 1 is held
  CHECK(p.in_use_at(sc_time(60, SC_NS)) == 1);   // held slots count at any time
}

TEST_CASE("slot pool refuses an acquire with every slot held and a release of a free slot", "[platform][calendar]") {
  slot_pool p(1);
  const auto a = p.acquire(sc_time(0, SC_NS));
  CHECK_THROWS_AS(p.acquire(sc_time(0, SC_NS)), std::logic_error);
  p.release(a.slot, sc_time(10, SC_NS));
  CHECK_THROWS_AS(p.release(a.slot, sc_time(20, SC_NS)), std::logic_error);
}

TEST_CASE("cycle port calendar allows two accesses per cycle", "[platform][calendar]") {
  cycle_port_calendar c(2);
  CHECK(c.reserve(7) == 7);
  CHECK(c.reserve(7) == 7);
  CHECK(c.reserve(7) == 8);
  CHECK(c.conflict_cycles() == 1);
}
