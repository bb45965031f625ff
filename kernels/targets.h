#pragma once
// Target micro-images of Section 5.2: hex neighbours within l_max diameters in the
// sector 0 >= theta >= -90 deg (measured from the lattice's first axis, y up), both ends closed.
#include <vector>

#include "kernels/lattice.h"

namespace plensim {

struct Target {
    LatticeCoord offset;       // lattice vector from the reference lens
    double distance_lenses;    // l_n of Eq. 10 (baseline / d_L)
    double angle_deg;          // in [-90, 0]
    int distance_group;        // index of l_n among the distinct distances, ascending
};

// Sorted by distance, then by angle from 0 down to -90.
std::vector<Target> make_targets(double l_max);

}  // namespace plensim
