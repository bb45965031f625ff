#pragma once
// A calibration of an R5-like camera for tests that need a lens grid but no image: 23.2 px lenses
// on a hexagonal lattice (base vectors (1, 0) and (1/2, sqrt(3)/2) lens diameters), a border of
// 1 px, lens types 1 and 2 one lens to the right and to the left.
#include <cmath>

#include "kernels/calibration.h"

namespace plensim::test {

inline Calibration hex_calibration() {
    Calibration c;
    c.diameter_px = 23.2;
    c.lens_border_px = 1.0;
    c.lens_base_x = {1.0, 0.0};
    c.lens_base_y = {0.5, std::sqrt(3.0) / 2};
    c.lens_types[1].offset = c.lens_base_x;
    c.lens_types[2].offset = c.lens_base_x * -1.0;
    return c;
}

}  // namespace plensim::test
