#include "kernels/params.h"

#include "kernels/errors.h"

namespace plensim {

const char* census_neighbourhood_name(CensusNeighbourhood n) {
    return n == CensusNeighbourhood::image ? "image" : "micro_image";
}

void AlgorithmParams::validate() const {
    auto fail = [](const std::string& m) { throw InputError("algorithm parameters: " + m); };
    if (census_window != 3 && census_window != 5 && census_window != 7)
        fail("census_window must be 3, 5 or 7, got " + std::to_string(census_window));
    if (!(l_max >= 1.0 && l_max <= 8.0)) fail("l_max must lie in [1, 8] lens diameters");
    if (match_threshold_bits < 0 || match_threshold_bits > census_window * census_window - 1)
        fail("match_threshold_bits must lie in [0, " + std::to_string(census_window * census_window - 1) +
             "] (the bits of a " + std::to_string(census_window) + " x " + std::to_string(census_window) +
             " census code), got " + std::to_string(match_threshold_bits));
    if (!(min_virtual_depth >= 0.0)) fail("min_virtual_depth must be >= 0");
    if (arithmetic == DepthArithmetic::fixed_point) {
        if (!fixed_point.valid())
            fail("fixed point needs integer_bits >= 1, fraction_bits >= 0 and at most " + std::to_string(FixedPointFormat::kMaxBits) +
                 " bits in all");
    }
    if (threads < 1 || threads > 256) fail("threads must lie in [1, 256]");
}

}  // namespace plensim
