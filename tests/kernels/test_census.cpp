// Census transform (Eqs. 13-14) and Hamming distance.
#include <catch2/catch.hpp>

#include <random>

#include "kernels/census.h"
#include "test_support.h"

using namespace plensim;

namespace {
// One large lens centred on (20,20) of a 41x41 image: diameter 40, border 1 -> valid radius 19.
MlaGeometry single_lens_geometry() {
    const Calibration c = test::make_calibration(40.0, 0.0, 1.0);
    const LensLattice lattice(c, 41, 41);
    return compute_mla_geometry(lattice, c, 41, 41);
}
// A 97x83 frame of 17.3 px lenses, rotated, with random pixels.
struct RandomFrame {
    Calibration calibration = test::make_calibration(17.3, 0.21, 1.0);
    LensLattice lattice{calibration, 97, 83};
    MlaGeometry g = compute_mla_geometry(lattice, calibration, 97, 83);
    GreyImage img{97, 83};
    explicit RandomFrame(std::uint32_t seed) {
        std::mt19937 rng(seed);
        for (auto& v : img.data) v = std::uint8_t(rng() & 0xff);
    }
};
}  // namespace

TEST_CASE("3x3 census of a hand-made window", "[census]") {
    const MlaGeometry g = single_lens_geometry();
    GreyImage img(41, 41, 0);
    const int rows[3][3] = {{10, 50, 30}, {60, 40, 20}, {40, 41, 39}};
    for (int dy = 0; dy < 3; ++dy)
        for (int dx = 0; dx < 3; ++dx) img.at(19 + dx, 19 + dy) = std::uint8_t(rows[dy][dx]);
    // raster order, MSB first, bit = centre(40) < neighbour: 0 1 0 1 0 0 1 0 = 0x52
    CHECK(census_at(img, g, 3, 20, 20) == 0x52u);
    CHECK(census_transform(img, g, 3).at(20, 20) == 0x52u);
}

TEST_CASE("Window pixels outside the valid micro-image contribute 0", "[census]") {
    const MlaGeometry g = single_lens_geometry();
    GreyImage img(41, 41, 255);
    img.at(39, 20) = 0;   // valid (19 px from the centre); (40,*), (39,19), (39,21) lie beyond 19 px
    // only (38,19), (38,20), (38,21) are valid neighbours: bits 7, 4 and 2 -> 128 + 16 + 4
    CHECK(census_at(img, g, 3, 39, 20) == 148u);
}

TEST_CASE("Census of an invalid centre pixel is 0", "[census]") {
    const MlaGeometry g = single_lens_geometry();
    GreyImage img(41, 41, 7);
    CHECK(census_at(img, g, 5, 0, 0) == 0u);
}

TEST_CASE("Census code widths are window^2 - 1 bits", "[census]") {
    CHECK(census_bits(3) == 8);
    CHECK(census_bits(5) == 24);
    CHECK(census_bits(7) == 48);
}

TEST_CASE("Row-wise census equals the per-pixel definition for 3x3, 5x5 and 7x7", "[census]") {
    const RandomFrame f(7);
    const MlaGeometry& g = f.g;
    const GreyImage& img = f.img;
    for (int window : {3, 5, 7}) {
        const Plane<CensusCode> ct = census_transform(img, g, window);
        for (int y = 0; y < 83; ++y)
            for (int x = 0; x < 97; ++x) REQUIRE(ct.at(x, y) == census_at(img, g, window, x, y));
    }
}

TEST_CASE("Census equals the per-pixel definition with lens indices beyond 8 and beyond 16 bits", "[census]") {
    // census_transform tells micro-images apart by a one-byte label of the lattice coordinates
    // (a mod 15, b mod 15); with hundreds and with more than 65535 lenses it must still be exact.
    struct Case {
        double diameter_px, border_px;
        int width, height;
        std::size_t min_lenses;
    };
    for (const Case& k : {Case{6.0, 0.5, 200, 160, 256}, Case{2.5, 0.25, 640, 640, 65536}}) {
        const Calibration c = test::make_calibration(k.diameter_px, 0.13, k.border_px);
        const LensLattice lattice(c, k.width, k.height);
        const MlaGeometry g = compute_mla_geometry(lattice, c, k.width, k.height);
        REQUIRE(g.lenses.size() > k.min_lenses);
        GreyImage img(k.width, k.height);
        std::mt19937 rng(5);
        for (auto& v : img.data) v = std::uint8_t(rng() & 0xff);
        for (int window : {3, 5, 7}) {
            const Plane<CensusCode> ct = census_transform(img, g, window);
            std::size_t diff = 0, nonzero = 0;
            for (int y = 0; y < k.height; ++y)
                for (int x = 0; x < k.width; ++x) {
                    diff += ct.at(x, y) != census_at(img, g, window, x, y);
                    nonzero += ct.at(x, y) != 0;
                }
            CHECK(nonzero > 0);
            CHECK(diff == 0);
        }
    }
}

TEST_CASE("Slice-by-slice census (rows and columns) equals the per-pixel definition", "[census]") {
    // As the SystemC census stage drives it: slice s is transformed once slices up to
    // s + reach_slices() are set; later slices do not exist yet.
    const RandomFrame f(11);
    const MlaGeometry& g = f.g;
    const GreyImage& img = f.img;
    for (SliceAxis axis : {SliceAxis::rows, SliceAxis::columns})
        for (int window : {3, 5, 7}) {
            SliceCensus census(g, window, axis);
            const bool rows = axis == SliceAxis::rows;
            const int slices = rows ? 83 : 97, length = rows ? 97 : 83;
            std::vector<std::uint8_t> pixels(static_cast<std::size_t>(length));
            std::vector<CensusCode> codes(static_cast<std::size_t>(length));
            int set = 0;
            for (int s = 0; s < slices; ++s) {
                for (; set < std::min(slices, s + census.reach_slices() + 1); ++set) {
                    for (int i = 0; i < length; ++i) pixels[static_cast<std::size_t>(i)] = rows ? img.at(i, set) : img.at(set, i);
                    census.set_image_slice(set, pixels.data());
                }
                census.transform_slice(s, codes.data());
                for (int i = 0; i < length; ++i)
                    REQUIRE(codes[static_cast<std::size_t>(i)] == (rows ? census_at(img, g, window, i, s) : census_at(img, g, window, s, i)));
            }
        }
}

TEST_CASE("A camera's FrameCensus gives the per-pixel codes frame after frame into one reused plane", "[census]") {
    // The plane of the first frame (other codes) is reused for the second: every code must be rewritten.
    const RandomFrame first(3), second(4);
    FrameCensus census(first.g, 5);
    Plane<CensusCode> out;
    census.transform(first.img, out);
    census.transform(second.img, out);
    REQUIRE(out.width == 97);
    REQUIRE(out.height == 83);
    std::size_t diff = 0;
    for (int y = 0; y < 83; ++y)
        for (int x = 0; x < 97; ++x) diff += out.at(x, y) != census_at(second.img, first.g, 5, x, y);
    CHECK(diff == 0);
}

TEST_CASE("FrameCensus refuses an image of another size than its geometry", "[census]") {
    const RandomFrame f(1);
    FrameCensus census(f.g, 5);
    Plane<CensusCode> out;
    CHECK_THROWS_WITH(census.transform(GreyImage(96, 83), out), Catch::Matchers::Contains("96x83") && Catch::Matchers::Contains("97x83"));
}

TEST_CASE("Hamming distance counts differing bits", "[census]") {
    CHECK(hamming_distance(0, 0) == 0);
    CHECK(hamming_distance(0xFFFFFFu, 0) == 24);
    CHECK(hamming_distance(0b1011, 0b0110) == 3);
    CHECK(hamming_distance(CensusCode{1} << 47, 0) == 1);
}
