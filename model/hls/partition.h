#pragma once
// `pragma HLS array_partition` bank mapping (UG1399 "pragma HLS array_partition", "Array
// Partitioning"; facts §8): which bank an element lands in and how many ports a set of accesses
// can use. BRAM_18K counting is NOT done here (that is model/platform/bram*); this only answers
// "how many accesses hit the busiest bank" so ii.h can compute the resource bound.
#include <cstdint>
#include <string>
#include <vector>

#include "model/hls/ii.h"

namespace plensim::hls {

enum class PartitionType { none, block, cyclic, complete };

struct ArrayPartition {
    PartitionType type = PartitionType::none;
    int factor = 1;              // banks for block/cyclic (UG1399: required for both)
    std::int64_t elements = 0;   // array size (needed for block; complete gives one bank each)
};

// Number of banks (1 for none, factor for block/cyclic, elements for complete).
std::int64_t bank_count(const ArrayPartition& partition);

// Bank of element `index`: cyclic -> index mod factor; block -> index / ceil(elements/factor).
std::int64_t bank_of(const ArrayPartition& partition, std::int64_t index);

// How the indices of one iteration's accesses are known to HLS.
enum class IndexKnowledge {
    static_offsets,  // affine indices, HLS resolves the bank of each access at compile time
    data_dependent,  // bank unknown: every access may hit any bank, so HLS serialises them on one
};

// Turns one iteration's accesses (element indices relative to any base that is a multiple of the
// bank count for cyclic, or representative indices for block) into a MemoryUse for derive_ii():
// the busiest bank's accesses over that bank's ports; when all touched banks get the same number
// of accesses the result is reported as "total accesses over ports x banks touched".
// ports_per_bank: 2 for a true-dual-port BRAM (facts §2), 1 for single-port.
// Complete partitioning maps to registers, which any number of accesses can read each cycle.
MemoryUse memory_use(const std::string& name, const ArrayPartition& partition,
                     const std::vector<std::int64_t>& indices, int ports_per_bank,
                     IndexKnowledge knowledge = IndexKnowledge::static_offsets);

}  // namespace plensim::hls
