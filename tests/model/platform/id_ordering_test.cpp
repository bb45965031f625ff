// AXI per-ID ordering and the ID limit of a slave port (tlm/id_ordering.h). No simulation: the
// tracker is plain bookkeeping over booked times.
#include <catch2/catch.hpp>

#include <stdexcept>

#include "tlm/id_ordering.h"

using namespace plensim;
using sc_core::sc_time;
using sc_core::SC_NS;

TEST_CASE("id ordering: a response waits for the latest same-ID response issued before it", "[tlm][id]") {
  axi::id_ordering order(8);
  order.book(0, sc_time(0, SC_NS), sc_time(100, SC_NS));
  order.book(0, sc_time(5, SC_NS), sc_time(60, SC_NS));
  // issued at 10: both earlier reads of ID 0 precede it, the later of them completes at 100
  CHECK(order.completion_floor(0, sc_time(10, SC_NS)) == sc_time(100, SC_NS));
}

TEST_CASE("id ordering: a response of another ID is not held", "[tlm][id]") {
  axi::id_ordering order(8);
  order.book(0, sc_time(0, SC_NS), sc_time(100, SC_NS));
  CHECK(order.completion_floor(1, sc_time(10, SC_NS)) == sc_core::SC_ZERO_TIME);
}

TEST_CASE("id ordering: a same-ID transaction issued later does not hold an earlier one booked after it", "[tlm][id]") {
  axi::id_ordering order(8);
  order.book(0, sc_time(50, SC_NS), sc_time(200, SC_NS));   // booked first, issued at 50
  // a transaction issued at 20 comes before it in AXI order: nothing issued before 20 holds it
  CHECK(order.completion_floor(0, sc_time(20, SC_NS)) == sc_core::SC_ZERO_TIME);
}

TEST_CASE("id ordering: a new ID waits while max_ids IDs are in flight, until the first of them completes", "[tlm][id]") {
  axi::id_ordering order(2);
  order.book(0, sc_time(0, SC_NS), sc_time(80, SC_NS));
  order.book(1, sc_time(0, SC_NS), sc_time(50, SC_NS));
  CHECK(order.ids_in_flight_at(sc_time(10, SC_NS)) == 2);
  // ID 2 at 10: IDs 0 and 1 in flight, the limit is 2; ID 1 completes at 50
  CHECK(order.accept_time(2, sc_time(10, SC_NS)) == sc_time(50, SC_NS));
}

TEST_CASE("id ordering: an ID already in flight is accepted at the limit", "[tlm][id]") {
  axi::id_ordering order(2);
  order.book(0, sc_time(0, SC_NS), sc_time(80, SC_NS));
  order.book(1, sc_time(0, SC_NS), sc_time(50, SC_NS));
  CHECK(order.accept_time(0, sc_time(10, SC_NS)) == sc_time(10, SC_NS));
}

TEST_CASE("id ordering: transactions completed before now are forgotten", "[tlm][id]") {
  axi::id_ordering order(1);
  order.book(0, sc_time(0, SC_NS), sc_time(30, SC_NS));
  order.book(0, sc_time(10, SC_NS), sc_time(90, SC_NS));
  order.retire_before(sc_time(40, SC_NS));
  // the one completing at 30 is gone; the one completing at 90 still holds ID 0's order
  CHECK(order.completion_floor(0, sc_time(45, SC_NS)) == sc_time(90, SC_NS));
  CHECK(order.ids_in_flight_at(sc_time(45, SC_NS)) == 1);
  order.retire_before(sc_time(100, SC_NS));
  CHECK(order.ids_in_flight_at(sc_time(100, SC_NS)) == 0);
  CHECK(order.accept_time(7, sc_time(100, SC_NS)) == sc_time(100, SC_NS));
}

TEST_CASE("id ordering: an ID limit of zero is refused", "[tlm][id]") {
  CHECK_THROWS_AS(axi::id_ordering(0), std::invalid_argument);
}
