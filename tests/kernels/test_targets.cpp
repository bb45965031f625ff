// Target micro-images of Section 5.2.
#include <catch2/catch.hpp>

#include <cmath>

#include "kernels/targets.h"

using namespace plensim;

TEST_CASE("Default l_max = 4 gives the paper's n_T = 18 targets", "[targets]") {
    CHECK(make_targets(4.0).size() == 18);
}

TEST_CASE("Target distances are 1, sqrt3, 2, sqrt7, 3, sqrt12, sqrt13, 4 with their multiplicities", "[targets]") {
    const auto t = make_targets(4.0);
    // per distance: on the 0 and -60 deg axes two targets each; on -30/-90 two; off-axis ones three
    const double expected[18] = {1, 1, std::sqrt(3.0), std::sqrt(3.0), 2, 2, std::sqrt(7.0), std::sqrt(7.0),
                                 std::sqrt(7.0), 3, 3, std::sqrt(12.0), std::sqrt(12.0), std::sqrt(13.0),
                                 std::sqrt(13.0), std::sqrt(13.0), 4, 4};
    for (std::size_t i = 0; i < 18; ++i) CHECK(t[i].distance_lenses == Approx(expected[i]));
    CHECK(t.back().distance_group == 7);
}

TEST_CASE("Target angles lie in 0..-90 deg, both ends included", "[targets]") {
    const auto t = make_targets(4.0);
    // atan2 of the lattice vectors, e.g. sqrt7: (2.5,-0.866) -> -19.11, (2,-1.732) -> -40.89, (0.5,-2.598) -> -79.11
    const double expected[18] = {0, -60, -30, -90, 0, -60, -19.1066, -40.8934, -79.1066,
                                 0, -60, -30, -90, -13.8979, -46.1021, -73.8979, 0, -60};
    for (std::size_t i = 0; i < 18; ++i) CHECK(t[i].angle_deg == Approx(expected[i]).margin(1e-3));
}

TEST_CASE("First targets are the lattice neighbours (1,0) and (1,-1)", "[targets]") {
    const auto t = make_targets(4.0);
    CHECK(t[0].offset == LatticeCoord{1, 0});
    CHECK(t[1].offset == LatticeCoord{1, -1});
    CHECK(t[3].offset == LatticeCoord{1, -2});   // sqrt3 at -90 deg: e1 - 2 e2 = (0, -1.732)
}

TEST_CASE("l_max = 1 keeps only the two adjacent targets", "[targets]") {
    CHECK(make_targets(1.0).size() == 2);
}
