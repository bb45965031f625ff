#include "model/hls/partition.h"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace plensim::hls {

std::int64_t bank_count(const ArrayPartition& partition) {
    switch (partition.type) {
        case PartitionType::none: return 1;
        case PartitionType::block:
        case PartitionType::cyclic:
            if (partition.factor < 1) throw std::invalid_argument("hls: partition factor must be >= 1");
            return partition.factor;
        case PartitionType::complete:
            if (partition.elements < 1) throw std::invalid_argument("hls: complete partition needs elements");
            return partition.elements;
    }
    return 1;
}

std::int64_t bank_of(const ArrayPartition& partition, std::int64_t index) {
    if (index < 0) throw std::invalid_argument("hls: negative array index");
    switch (partition.type) {
        case PartitionType::none: return 0;
        case PartitionType::cyclic: return index % bank_count(partition);
        case PartitionType::block: {
            if (partition.elements < 1) throw std::invalid_argument("hls: block partition needs elements");
            const std::int64_t banks = bank_count(partition);
            const std::int64_t per_bank = (partition.elements + banks - 1) / banks;
            return std::min(index / per_bank, banks - 1);
        }
        case PartitionType::complete: return index;
    }
    return 0;
}

MemoryUse memory_use(const std::string& name, const ArrayPartition& partition,
                     const std::vector<std::int64_t>& indices, int ports_per_bank,
                     IndexKnowledge knowledge) {
    if (ports_per_bank < 1) throw std::invalid_argument("hls: ports_per_bank must be >= 1");
    const int accesses = static_cast<int>(indices.size());
    if (partition.type == PartitionType::complete)
        return {name, accesses, std::max(accesses, 1)};  // registers: never the bound
    if (accesses == 0 || knowledge == IndexKnowledge::data_dependent ||
        partition.type == PartitionType::none)
        return {name, accesses, ports_per_bank};
    std::map<std::int64_t, int> per_bank;
    for (std::int64_t index : indices) ++per_bank[bank_of(partition, index)];
    int busiest = 0;
    for (const auto& [bank, count] : per_bank) busiest = std::max(busiest, count);
    const bool even = busiest * static_cast<int>(per_bank.size()) == accesses;
    if (even) return {name, accesses, ports_per_bank * static_cast<int>(per_bank.size())};
    return {name + " (busiest bank)", busiest, ports_per_bank};
}

}  // namespace plensim::hls
