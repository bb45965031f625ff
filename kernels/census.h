#pragma once
// Census transform (Eqs. 13-14) restricted to the reference pixel's micro-image.
#include <cstdint>

#include "kernels/lattice.h"
#include "kernels/plane.h"

namespace plensim {

using CensusCode = std::uint64_t;   // up to 7x7 - 1 = 48 bits

// Bit order: window pixels in raster order (top-left first), centre skipped; the first
// window pixel is the most significant bit. A window pixel contributes 1 iff
// I(centre) < I(neighbour) (Eq. 14) and it is a valid pixel (Eq. 12) of the same
// micro-image; pixels outside the image or the micro-image contribute 0.
// Invalid centre pixels get code 0.
Plane<CensusCode> census_transform(const GreyImage& image, const MlaGeometry& geometry, int window);

// Census of a single pixel (the reference for tests and for the SystemC census stage).
CensusCode census_at(const GreyImage& image, const MlaGeometry& geometry, int window, int x, int y);

[[nodiscard]] constexpr int census_bits(int window) { return window * window - 1; }

[[nodiscard]] inline int hamming_distance(CensusCode a, CensusCode b) {
    return __builtin_popcountll(a ^ b);
}

}  // namespace plensim
