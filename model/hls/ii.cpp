#include "model/hls/ii.h"

#include <algorithm>
#include <stdexcept>

namespace plensim::hls {
namespace {

int ceil_div(int a, int b) { return (a + b - 1) / b; }

}  // namespace

const char* to_string(IIBound bound) {
    switch (bound) {
        case IIBound::target: return "target";
        case IIBound::memory_ports: return "memory ports";
        case IIBound::functional_unit: return "functional unit";
        case IIBound::recurrence: return "recurrence";
    }
    return "?";
}

std::string IIResult::describe() const {
    std::string text = "II=" + std::to_string(ii) + " (" + to_string(bound);
    if (!source.empty()) text += ": " + source;
    if (!detail.empty()) text += ", " + detail;
    return text + ")";
}

int memory_bound_ii(const MemoryUse& memory) {
    if (memory.ports_per_cycle <= 0)
        throw std::invalid_argument("hls: memory '" + memory.name + "' has no ports");
    if (memory.accesses_per_iteration < 0)
        throw std::invalid_argument("hls: memory '" + memory.name + "' has negative accesses");
    return ceil_div(memory.accesses_per_iteration, memory.ports_per_cycle);
}

int access_spread_cycles(const IIConstraints& constraints) {
    int spread = 0;
    for (const auto& m : constraints.memories) spread = std::max(spread, memory_bound_ii(m) - 1);
    return spread;
}

int unit_bound_ii(const FunctionalUnitUse& unit) {
    if (unit.units_available <= 0)
        throw std::invalid_argument("hls: functional unit '" + unit.name + "' has no instances");
    if (unit.ops_per_iteration < 0)
        throw std::invalid_argument("hls: functional unit '" + unit.name + "' has negative ops");
    return ceil_div(unit.ops_per_iteration, unit.units_available);
}

int recurrence_bound_ii(const Recurrence& recurrence) {
    if (recurrence.distance <= 0)
        throw std::invalid_argument("hls: recurrence '" + recurrence.name + "' needs distance >= 1");
    if (recurrence.chain_latency_cycles < 0)
        throw std::invalid_argument("hls: recurrence '" + recurrence.name + "' has negative latency");
    return ceil_div(recurrence.chain_latency_cycles, recurrence.distance);
}

IIResult derive_ii(const IIConstraints& constraints) {
    if (constraints.target_ii < 0) throw std::invalid_argument("hls: target II must be >= 0");
    IIResult result;
    // No II given: HLS pipelines with a target of 1 (UG1399 "pragma HLS pipeline").
    result.target_ii = constraints.target_ii == 0 ? 1 : constraints.target_ii;

    // Best bound among recurrences, memories, units (first wins ties, in that order).
    int bound_ii = 0;
    auto consider = [&](int ii, IIBound bound, const std::string& name, std::string detail) {
        if (ii > bound_ii) {
            bound_ii = ii;
            result.bound = bound;
            result.source = name;
            result.detail = std::move(detail);
        }
    };
    for (const auto& r : constraints.recurrences)
        consider(recurrence_bound_ii(r), IIBound::recurrence, r.name,
                 std::to_string(r.chain_latency_cycles) + " cycles" +
                     (r.distance > 1 ? " over distance " + std::to_string(r.distance) : ""));
    for (const auto& m : constraints.memories)
        consider(memory_bound_ii(m), IIBound::memory_ports, m.name,
                 std::to_string(m.accesses_per_iteration) + " accesses/iteration over " +
                     std::to_string(m.ports_per_cycle) + (m.ports_per_cycle == 1 ? " port" : " ports"));
    for (const auto& u : constraints.units)
        consider(unit_bound_ii(u), IIBound::functional_unit, u.name,
                 std::to_string(u.ops_per_iteration) + " ops/iteration on " +
                     std::to_string(u.units_available) + " units");

    if (result.target_ii >= bound_ii) {
        result.ii = result.target_ii;
        if (result.target_ii > bound_ii || bound_ii <= 1) {
            result.bound = IIBound::target;
            result.source.clear();
            result.detail.clear();
        }
    } else {
        result.ii = bound_ii;
    }
    return result;
}

}  // namespace plensim::hls
