#pragma once
// Algorithm parameters: *what* is computed (the schedule lives in configs/ and model/).
#include <string>

namespace plensim {

enum class DepthArithmetic { floating_point, fixed_point };

// Which window pixels the census compares with the centre (Eqs. 13-14).
enum class CensusNeighbourhood {
    image,        // every window pixel inside the image: the raw-image transform of Section 5.4
    micro_image,  // only valid pixels (Eq. 12) of the centre's micro-image; the others give bit 0
};

// "image" or "micro_image": the spelling of the config key and of report.json.
[[nodiscard]] const char* census_neighbourhood_name(CensusNeighbourhood n);

struct FixedPointFormat {
    // Bits in all: kernels/depth.cpp shifts the Q(I.F) operands by F twice in 64-bit integers.
    static constexpr int kMaxBits = 30;
    int integer_bits = 8;    // unsigned integer part of the virtual depth
    int fraction_bits = 8;
    // integer_bits >= 1, fraction_bits >= 0, both within kMaxBits in all (each bounded before
    // the sum: 2147483647 + 1 wraps negative).
    [[nodiscard]] bool valid() const {
        return integer_bits >= 1 && fraction_bits >= 0 && integer_bits <= kMaxBits && fraction_bits <= kMaxBits &&
               integer_bits + fraction_bits <= kMaxBits;
    }
};

struct AlgorithmParams {
    int census_window = 5;                  // 3, 5 or 7
    CensusNeighbourhood census_neighbourhood = CensusNeighbourhood::image;
    double l_max = 4.0;                     // Section 5.2, maximum baseline in lens diameters
    double always_searched_max_distance = 1.75;  // l_n <= sqrt(3): always searched (Section 5.2)
    int match_threshold_bits = 4;           // a target "matches" if its best Hamming cost <= this
    bool use_lens_type_depth_range = false; // reject estimates outside the reference lens type's range
    double min_virtual_depth = 1.0;         // estimates below are rejected (v < 1 is not physical, Eq. 3)
    DepthArithmetic arithmetic = DepthArithmetic::floating_point;
    FixedPointFormat fixed_point{};
    int threads = 1;

    // Throws InputError naming the field when out of range.
    void validate() const;
};

}  // namespace plensim
