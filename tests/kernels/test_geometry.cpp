// MLA geometry on rotated, non-integer lattices (pre-processing BS1pp/BS2pp, Eq. 12).
#include <catch2/catch.hpp>

#include <cmath>

#include "kernels/lattice.h"
#include "test_support.h"

using namespace plensim;

namespace {
MlaGeometry geometry_of(const Calibration& c, int w, int h) {
    const LensLattice lattice(c, w, h);
    return compute_mla_geometry(lattice, c, w, h);
}
}  // namespace

TEST_CASE("Every pixel belongs to its nearest lens centre on a rotated non-integer lattice", "[geometry]") {
    const Calibration c = test::make_calibration(34.86, 0.13, 1.5);
    const MlaGeometry g = geometry_of(c, 301, 233);
    for (int y = 0; y < g.height; y += 3)
        for (int x = 0; x < g.width; x += 3) {
            const Vec2 p{double(x), double(y)};
            const double own = (p - g.lenses[std::size_t(g.lens_of_pixel.at(x, y))].centre_px).norm();
            for (const MicroLens& l : g.lenses) REQUIRE(own <= (p - l.centre_px).norm() + 1e-9);
            // the Voronoi cell of a hexagonal lattice has circumradius d / sqrt(3)
            REQUIRE(own <= 34.86 / std::sqrt(3.0) + 1e-9);
        }
}

TEST_CASE("Valid mask is the disc of radius |r_L - b_mu| around each centre (Eq. 12)", "[geometry]") {
    const Calibration c = test::make_calibration(23.2, 0.3, 1.0);
    const MlaGeometry g = geometry_of(c, 200, 160);
    CHECK(g.valid_radius_px == Approx(10.6));   // 23.2 / 2 - 1
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x) {
            const double r = (Vec2{double(x), double(y)} - g.lenses[std::size_t(g.lens_of_pixel.at(x, y))].centre_px).norm();
            REQUIRE(bool(g.valid.at(x, y)) == (r <= 10.6));
        }
}

TEST_CASE("Valid pixel count matches the disc area per full lens", "[geometry]") {
    // A lens far from the border: pixels within 10.6 px of a non-integer centre, about pi * 10.6^2 = 353.
    const Calibration c = test::make_calibration(23.2, 0.3, 1.0);
    const MlaGeometry g = geometry_of(c, 200, 160);
    const LensLattice lattice(c, 200, 160);
    const int centre_lens = g.lens_index(lattice.nearest_lens({100.0, 80.0}));
    int count = 0;
    for (std::size_t p = 0; p < g.valid.size(); ++p)
        if (g.valid.data[p] && g.lens_of_pixel.data[p] == centre_lens) ++count;
    CHECK(count == Approx(M_PI * 10.6 * 10.6).epsilon(0.03));
}

TEST_CASE("Lens table covers the image and its lattice lookup is consistent", "[geometry]") {
    const Calibration c = test::make_calibration(17.3, -0.4, 1.0);
    const MlaGeometry g = geometry_of(c, 160, 128);
    for (std::size_t i = 0; i < g.lenses.size(); ++i) CHECK(g.lens_index(g.lenses[i].lattice) == int(i));
    // 160 x 128 px over hexagonal cells of area (sqrt(3)/2) d^2 = 259.2 px^2: about 79 cells plus border lenses
    CHECK(g.lenses.size() >= 79);
    CHECK(g.lenses.size() <= 79 + 60);
}

TEST_CASE("Lens centres fall on pixels of their own lens and are valid", "[geometry]") {
    const Calibration c = test::make_calibration(34.86, 0.13, 1.5);
    const MlaGeometry g = geometry_of(c, 301, 233);
    for (std::size_t i = 0; i < g.lenses.size(); ++i) {
        const int x = int(std::lround(g.lenses[i].centre_px.x)), y = int(std::lround(g.lenses[i].centre_px.y));
        if (!g.valid.contains(x, y)) continue;
        CHECK(g.lens_of_pixel.at(x, y) == int(i));
        CHECK(g.valid.at(x, y) == 1);
    }
}

TEST_CASE("A lens base vector far from length 1 is an error giving its length in a few digits", "[geometry]") {
    Calibration c = test::make_calibration(23.2, 0.0, 1.0);
    c.source.file = "cal.xml";
    c.source.lens_base_x_line = 7;
    c.lens_base_x = {1e300, 0.0};   // std::to_string printed 301 digits and six decimals
    CHECK_THROWS_WITH(LensLattice(c, 160, 128), "cal.xml:7: lens_base_x must have length 1 lens, got 1e+300");
    c.lens_base_x = {1.5, 0.0};
    CHECK_THROWS_WITH(LensLattice(c, 160, 128), "cal.xml:7: lens_base_x must have length 1 lens, got 1.5");
}

TEST_CASE("A frame cropped with lens (0,0) off it keeps the full frame's lenses, centres and lens types", "[geometry]") {
    // 17.3 px lenses, rotated, lens (0,0) at (80.7, 65.9), near the centre of a 160 x 128 frame. The
    // crop keeps columns 0..59: its centre lies 50 px left of the frame's, so its offset.x is 50 px
    // larger (docs/calibration.md), and lens (0,0) lies 21.7 px right of the crop.
    Calibration full = test::make_calibration(17.3, 0.05, 1.0);
    full.offset_px = {1.2, -2.4};
    Calibration crop = full;
    crop.offset_px.x += 50.0;
    REQUIRE(calibration_misfit(crop, 60, 128).what.empty());
    const MlaGeometry g_full = geometry_of(full, 160, 128), g_crop = geometry_of(crop, 60, 128);
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 60; ++x) {
            const MicroLens& a = g_full.lenses[std::size_t(g_full.lens_of_pixel.at(x, y))];
            const MicroLens& b = g_crop.lenses[std::size_t(g_crop.lens_of_pixel.at(x, y))];
            REQUIRE(b.centre_px.x == Approx(a.centre_px.x).margin(1e-9));
            REQUIRE(b.centre_px.y == Approx(a.centre_px.y).margin(1e-9));
            REQUIRE(b.type == a.type);
            REQUIRE(g_crop.valid.at(x, y) == g_full.valid.at(x, y));
        }
}
