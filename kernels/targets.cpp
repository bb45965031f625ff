#include "kernels/targets.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace plensim {

std::vector<Target> make_targets(double l_max) {
    // Lattice vector a e1 + b e2 with e2 at +60 deg: length^2 = a^2 + ab + b^2 (lens units).
    constexpr double eps = 1e-9;
    std::vector<Target> out;
    const int range = static_cast<int>(std::ceil(l_max)) * 2 + 1;
    for (int a = -range; a <= range; ++a)
        for (int b = -range; b <= range; ++b) {
            if (a == 0 && b == 0) continue;
            const double x = a + 0.5 * b;
            const double y = b * std::sqrt(3.0) / 2.0;
            const double len = std::hypot(x, y);
            const double angle = std::atan2(y, x) * 180.0 / std::numbers::pi;
            if (len > l_max + eps) continue;
            if (angle > eps || angle < -90.0 - eps) continue;   // 0 >= theta >= -90, both ends closed
            out.push_back(Target{{a, b}, len, std::abs(angle) < eps ? 0.0 : angle, 0});
        }
    std::sort(out.begin(), out.end(), [](const Target& l, const Target& r) {
        if (std::abs(l.distance_lenses - r.distance_lenses) > 1e-9) return l.distance_lenses < r.distance_lenses;
        return l.angle_deg > r.angle_deg;
    });
    int group = -1;
    double last = -1.0;
    for (Target& t : out) {
        if (std::abs(t.distance_lenses - last) > 1e-9) {
            ++group;
            last = t.distance_lenses;
        }
        t.distance_group = group;
    }
    return out;
}

}  // namespace plensim
