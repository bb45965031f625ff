#pragma once
// Initiation-interval derivation as Vitis/Vivado HLS does it (facts §8, UG1399 "Pipelining Loops",
// "pragma HLS array_partition", "pragma HLS allocation"):
//   II = max(target II (1 if none), resource-bound II, recurrence-bound II)
// The result names the bound that set it, so reports can say why an II is what it is.
#include <cstdint>
#include <string>
#include <vector>

namespace plensim::hls {

// One memory (array) used by the loop body. accesses_per_iteration counts reads + writes of one
// (already unrolled) iteration; ports_per_cycle is what the accesses can spread over
// (2 per true-dual-port BRAM bank x banks reachable, see partition.h). ports_per_cycle <= 0 is
// rejected: a memory nobody can access is a description error.
struct MemoryUse {
    std::string name;
    int accesses_per_iteration = 0;
    int ports_per_cycle = 2;
};

// A functional unit limited by `pragma HLS allocation` (or a single shared core):
// ops_per_iteration operations compete for units_available instances.
struct FunctionalUnitUse {
    std::string name;
    int ops_per_iteration = 0;
    int units_available = 1;
};

// A loop-carried dependency: the value produced in iteration i is needed by iteration i+distance,
// and producing it takes chain_latency_cycles. Bound = ceil(latency / distance) (UG1399 "loop-carried
// dependencies"; the HLS "II violation ... due to carried dependence" message).
struct Recurrence {
    std::string name;
    int chain_latency_cycles = 1;
    int distance = 1;
};

struct IIConstraints {
    int target_ii = 0;  // pragma HLS pipeline II=...; 0 = none given (HLS then targets II=1)
    std::vector<MemoryUse> memories;
    std::vector<FunctionalUnitUse> units;
    std::vector<Recurrence> recurrences;
};

enum class IIBound { target, memory_ports, functional_unit, recurrence };

struct IIResult {
    int ii = 1;
    IIBound bound = IIBound::target;
    std::string source;  // name of the memory / unit / recurrence that set the II ("" for target)
    std::string detail;  // e.g. "4 accesses/iteration over 2 ports", "3 cycles"
    int target_ii = 1;   // effective target (1 when none was given)

    // "II=3 (recurrence: early-termination flag, 3 cycles)" or "II=1 (target)".
    std::string describe() const;
};

// ceil(accesses / ports) for one memory (UG1399 "Array Partitioning": each bank has 2 ports).
int memory_bound_ii(const MemoryUse& memory);
// The cycles one iteration needs to issue the accesses of its busiest memory beyond the first
// (memory_bound_ii - 1, the largest over the memories): HLS gives each access its own port slot,
// so the last one, and what depends on its data, comes that much later and the iteration's depth
// grows by as much (UG1399 "Array Partitioning"; a port-bound II spreads the accesses over it).
int access_spread_cycles(const IIConstraints& constraints);
// ceil(ops / units).
int unit_bound_ii(const FunctionalUnitUse& unit);
// ceil(chain latency / distance).
int recurrence_bound_ii(const Recurrence& recurrence);

// The achieved II. When several bounds give the same II, the first in the order recurrence,
// memory, functional unit is named; the target is named only when it is strictly the largest.
// Throws std::invalid_argument for non-positive ports/units/distances or a negative target.
IIResult derive_ii(const IIConstraints& constraints);

const char* to_string(IIBound bound);

}  // namespace plensim::hls
