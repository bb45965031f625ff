#pragma once
// Small builders shared by the kernel tests.
#include <cmath>
#include <numbers>
#include <string>

#include "kernels/calibration.h"

namespace plensim::test {

inline std::string data_path(const std::string& name) { return std::string(PLENSIM_SOURCE_DIR) + "/tests/data/" + name; }

// A calibration whose bases are the canonical lattice axes of `rotation_rad`; lens types 0, 1, 2
// at lattice points (0,0), (1,0), (-1,0).
inline Calibration make_calibration(double diameter_px, double rotation_rad, double border_px = 1.0) {
    Calibration c;
    c.diameter_px = diameter_px;
    c.rotation_rad = rotation_rad;
    c.lens_border_px = border_px;
    const double sixty = std::numbers::pi / 3.0;
    c.lens_base_x = {std::cos(rotation_rad), std::sin(rotation_rad)};
    c.lens_base_y = {std::cos(rotation_rad + sixty), std::sin(rotation_rad + sixty)};
    c.lens_types[0] = {{0.0, 0.0}, 1.0, 3.0};
    c.lens_types[1] = {c.lens_base_x, 2.5, 4.5};
    c.lens_types[2] = {c.lens_base_x * -1.0, 4.0, 100.0};
    return c;
}

}  // namespace plensim::test
