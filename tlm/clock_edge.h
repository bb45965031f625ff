#pragma once
// Clocked agents act on clock edges: a request that becomes possible between two edges (a slot
// freed by a completion in another clock domain) is taken at the next one.
#include <cmath>
#include <cstdint>

#include <systemc>

namespace plensim::axi {

// A time this close after an edge counts as on it: the periods of the other clock domains are
// whole ps only up to rounding (533.33 MHz: 1875.02 ps), so a completion that lands on a PL edge
// can come out a few ps late. A thousandth of a PL cycle is 5 ps at 200 MHz.
inline constexpr double edge_tolerance_cycles = 1e-3;

// Index of the first clock edge at or after t (edges at k * period, k = 0, 1, ...).
inline std::uint64_t edge_index_at_or_after(const sc_core::sc_time& t, const sc_core::sc_time& period) {
  return static_cast<std::uint64_t>(std::ceil(t / period - edge_tolerance_cycles));
}

// The first clock edge at or after t.
inline sc_core::sc_time edge_at_or_after(const sc_core::sc_time& t, const sc_core::sc_time& period) {
  return period * static_cast<double>(edge_index_at_or_after(t, period));
}

}  // namespace plensim::axi
