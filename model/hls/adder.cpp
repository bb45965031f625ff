#include "model/hls/adder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace plensim::hls {

namespace {
// A result is registered at least once; longer paths are cut into more pipeline stages.
int register_stages(double path_ns, double usable_period_ns) {
    return std::max(1, static_cast<int>(std::ceil(path_ns / usable_period_ns - 1e-9)));
}
}  // namespace

int ceil_log2(std::int64_t n) {
    if (n < 1) throw std::invalid_argument("hls: ceil_log2 of a non-positive number");
    int levels = 0;
    for (std::int64_t reach = 1; reach < n; reach *= 2) ++levels;
    return levels;
}

AdderTree adder_structure(int bits, AdderStructure structure) {
    if (bits < 1) throw std::invalid_argument("hls: Hamming distance needs at least 1 bit");
    AdderTree tree;
    tree.bits = bits;
    tree.adders = bits - 1;  // paper Section 5.4: n - 1 adders
    // Tree: the paper's m with 2^m >= n. Chain: the running sum of n bits needs ceil(log2(n + 1)).
    tree.max_adder_width_bits = structure == AdderStructure::balanced_tree ? std::max(1, ceil_log2(bits))
                                                                           : std::max(1, ceil_log2(bits + 1));
    tree.levels = structure == AdderStructure::balanced_tree ? ceil_log2(bits) : bits - 1;
    return tree;
}

HammingTiming hamming_timing(int bits, AdderStructure structure, const HammingTimingParams& params) {
    if (!(params.clock_mhz > 0.0)) throw std::invalid_argument("hls: clock must be > 0 MHz");
    if (params.adder_level_delay_ns < 0.0 || params.chain_delay_per_bit_ns < 0.0)
        throw std::invalid_argument("hls: adder delays must be >= 0 ns");
    if (params.clock_uncertainty_fraction < 0.0 || params.clock_uncertainty_fraction >= 1.0)
        throw std::invalid_argument("hls: clock uncertainty must be in [0, 1)");
    HammingTiming timing;
    timing.structure = adder_structure(bits, structure);
    const double per_level_ns = structure == AdderStructure::balanced_tree ? params.adder_level_delay_ns
                                                                           : params.chain_delay_per_bit_ns;
    timing.critical_path_ns = timing.structure.levels * per_level_ns;
    timing.usable_period_ns = 1000.0 / params.clock_mhz * (1.0 - params.clock_uncertainty_fraction);
    timing.cycles = register_stages(timing.critical_path_ns, timing.usable_period_ns);
    return timing;
}

int hamming_and_compare_cycles(int bits, AdderStructure structure, int compare_levels, const HammingTimingParams& params) {
    if (params.compare_select_delay_ns < 0.0) throw std::invalid_argument("hls: the compare delay must be >= 0 ns");
    if (compare_levels < 0) throw std::invalid_argument("hls: a negative number of compare levels");
    const HammingTiming hamming = hamming_timing(bits, structure, params);
    return register_stages(hamming.critical_path_ns + compare_levels * params.compare_select_delay_ns,
                           hamming.usable_period_ns);
}

}  // namespace plensim::hls
