// Census transform (Eqs. 13-14) and Hamming distance.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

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
constexpr CensusNeighbourhood kImage = CensusNeighbourhood::image;
constexpr CensusNeighbourhood kMicroImage = CensusNeighbourhood::micro_image;
// Every window size with both neighbourhoods: the shapes the fast paths must reproduce.
std::vector<CensusShape> all_shapes() {
    std::vector<CensusShape> shapes;
    for (CensusNeighbourhood n : {kImage, kMicroImage})
        for (int window : {3, 5, 7}) shapes.push_back({window, n});
    return shapes;
}
}  // namespace

TEST_CASE("3x3 census of a hand-made window", "[census]") {
    const MlaGeometry g = single_lens_geometry();
    GreyImage img(41, 41, 0);
    const int rows[3][3] = {{10, 50, 30}, {60, 40, 20}, {40, 41, 39}};
    for (int dy = 0; dy < 3; ++dy)
        for (int dx = 0; dx < 3; ++dx) img.at(19 + dx, 19 + dy) = std::uint8_t(rows[dy][dx]);
    // raster order, MSB first, bit = centre(40) < neighbour: 0 1 0 1 0 0 1 0 = 0x52
    for (CensusNeighbourhood n : {kImage, kMicroImage}) {
        CHECK(census_at(img, g, {3, n}, 20, 20) == 0x52u);
        CHECK(census_transform(img, g, {3, n}).at(20, 20) == 0x52u);
    }
}

TEST_CASE("A micro_image census gives bit 0 for window pixels outside the valid micro-image", "[census]") {
    const MlaGeometry g = single_lens_geometry();
    GreyImage img(41, 41, 255);
    img.at(39, 20) = 0;   // valid (19 px from the centre); (40,*), (39,19), (39,21) lie beyond 19 px
    // only (38,19), (38,20), (38,21) are valid neighbours: bits 7, 4 and 2 -> 128 + 16 + 4
    CHECK(census_at(img, g, {3, kMicroImage}, 39, 20) == 148u);
}

TEST_CASE("An image census compares every window pixel inside the image, valid or not", "[census]") {
    const MlaGeometry g = single_lens_geometry();
    GreyImage img(41, 41, 255);
    img.at(39, 20) = 0;
    // the same window: all 8 neighbours (5 of them beyond the valid radius) are brighter -> 0xFF
    CHECK(census_at(img, g, {3, kImage}, 39, 20) == 0xFFu);
}

TEST_CASE("An image census gives bit 0 for window pixels outside the image", "[census]") {
    // One lens centred on (19.5, 20) of a 40x41 image, valid radius 20 - 0.4: (39, 20), 19.5 px from
    // the centre, is valid and sits in the last column, so the window's column x = 40 is outside.
    const Calibration c = test::make_calibration(40.0, 0.0, 0.4);
    const LensLattice lattice(c, 40, 41);
    const MlaGeometry g = compute_mla_geometry(lattice, c, 40, 41);
    GreyImage img(40, 41, 255);
    img.at(39, 20) = 0;
    REQUIRE(g.valid.at(39, 20));
    // raster order (38,19) (39,19) (40,19) (38,20) (40,20) (38,21) (39,21) (40,21): 1 1 0 1 0 1 1 0
    CHECK(census_at(img, g, {3, kImage}, 39, 20) == 0b11010110u);
}

TEST_CASE("Census of an invalid centre pixel is 0", "[census]") {
    const MlaGeometry g = single_lens_geometry();
    GreyImage img(41, 41, 7);
    for (CensusNeighbourhood n : {kImage, kMicroImage}) CHECK(census_at(img, g, {5, n}, 0, 0) == 0u);
}

TEST_CASE("Census code widths are window^2 - 1 bits", "[census]") {
    CHECK(census_bits(3) == 8);
    CHECK(census_bits(5) == 24);
    CHECK(census_bits(7) == 48);
}

TEST_CASE("Row-wise census equals the per-pixel definition for 3x3, 5x5 and 7x7, both neighbourhoods", "[census]") {
    const RandomFrame f(7);
    const MlaGeometry& g = f.g;
    const GreyImage& img = f.img;
    for (const CensusShape shape : all_shapes()) {
        const Plane<CensusCode> ct = census_transform(img, g, shape);
        for (int y = 0; y < 83; ++y)
            for (int x = 0; x < 97; ++x) REQUIRE(ct.at(x, y) == census_at(img, g, shape, x, y));
    }
}

TEST_CASE("The two neighbourhoods differ only where a window leaves the valid micro-image", "[census]") {
    // One lens of valid radius 19 centred on (20,20): a centre within 19 - 1 px (3x3 window) sees
    // only valid pixels of its own micro-image, so both censuses agree there.
    const MlaGeometry g = single_lens_geometry();
    GreyImage img(41, 41);
    std::mt19937 rng(9);
    for (auto& v : img.data) v = std::uint8_t(rng() & 0xff);
    std::size_t inner_diff = 0, rim_diff = 0;
    for (int y = 0; y < 41; ++y)
        for (int x = 0; x < 41; ++x) {
            const bool differ = census_at(img, g, {3, kImage}, x, y) != census_at(img, g, {3, kMicroImage}, x, y);
            const double r = std::hypot(x - 20.0, y - 20.0);
            (r <= 19.0 - std::sqrt(2.0) ? inner_diff : rim_diff) += differ;
        }
    CHECK(inner_diff == 0);
    CHECK(rim_diff > 0);
}

TEST_CASE("A micro_image census equals the per-pixel definition with lens indices beyond 8 and beyond 16 bits", "[census]") {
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
            const CensusShape shape{window, kMicroImage};
            const Plane<CensusCode> ct = census_transform(img, g, shape);
            std::size_t diff = 0, nonzero = 0;
            for (int y = 0; y < k.height; ++y)
                for (int x = 0; x < k.width; ++x) {
                    diff += ct.at(x, y) != census_at(img, g, shape, x, y);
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
        for (const CensusShape shape : all_shapes()) {
            SliceCensus census(g, shape, axis);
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
                    REQUIRE(codes[static_cast<std::size_t>(i)] == (rows ? census_at(img, g, shape, i, s) : census_at(img, g, shape, s, i)));
            }
        }
}

TEST_CASE("A camera's FrameCensus gives the per-pixel codes frame after frame into one reused plane", "[census]") {
    // The plane of the first frame (other codes) is reused for the second: every code must be rewritten.
    const RandomFrame first(3), second(4);
    for (CensusNeighbourhood n : {kImage, kMicroImage}) {
        FrameCensus census(first.g, {5, n});
        Plane<CensusCode> out;
        census.transform(first.img, out);
        census.transform(second.img, out);
        REQUIRE(out.width == 97);
        REQUIRE(out.height == 83);
        std::size_t diff = 0;
        for (int y = 0; y < 83; ++y)
            for (int x = 0; x < 97; ++x) diff += out.at(x, y) != census_at(second.img, first.g, {5, n}, x, y);
        CHECK(diff == 0);
    }
}

TEST_CASE("FrameCensus refuses an image of another size than its geometry", "[census]") {
    const RandomFrame f(1);
    FrameCensus census(f.g, {5, kImage});
    Plane<CensusCode> out;
    CHECK_THROWS_WITH(census.transform(GreyImage(96, 83), out), Catch::Matchers::Contains("96x83") && Catch::Matchers::Contains("97x83"));
}

TEST_CASE("Hamming distance counts differing bits", "[census]") {
    CHECK(hamming_distance(0, 0) == 0);
    CHECK(hamming_distance(0xFFFFFFu, 0) == 24);
    CHECK(hamming_distance(0b1011, 0b0110) == 3);
    CHECK(hamming_distance(CensusCode{1} << 47, 0) == 1);
}

TEST_CASE("A census word holds the code in its low bits and the lens label in the 8 bits above", "[census]") {
    // 5 x 5 window: 24-bit code, label in bits 24-31, 4 bytes; 7 x 7: 48-bit code, label in bits
    // 48-55, 8 bytes; 3 x 3: 8-bit code, label in bits 8-15, 4 bytes.
    CHECK(census_word(0xABCDEF, 0x12, 5) == 0x12ABCDEFu);
    CHECK(census_word_bytes(5) == 4);
    CHECK(census_word(0x0000BEEF0001ull, 0x7F, 7) == 0x007F0000BEEF0001ull);
    CHECK(census_word_bytes(7) == 8);
    CHECK(census_word(0x5A, kInvalidPixelLabel, 3) == 0xFF5Au);
    CHECK(census_word_bytes(3) == 4);
}

TEST_CASE("A pixel's label is its lens's local label where it is valid, the invalid label elsewhere", "[census]") {
    // The lens centred on (20, 20) owns the centre pixel, valid (within the 19 px radius): its label
    // is (a mod 15) * 15 + (b mod 15) of its lattice coordinates. (20, 0) lies 20 px from that
    // centre, in the gap between the lenses' valid discs (Eq. 12).
    const MlaGeometry g = single_lens_geometry();
    const LatticeCoord c = g.lenses[static_cast<std::size_t>(g.lens_of_pixel.at(20, 20))].lattice;
    const auto mod15 = [](int v) { return ((v % 15) + 15) % 15; };
    CHECK(pixel_label(g, 20, 20) == mod15(c.a) * 15 + mod15(c.b));
    REQUIRE(g.valid.at(20, 0) == 0);
    CHECK(pixel_label(g, 20, 0) == kInvalidPixelLabel);
}
