#pragma once
// Census transform (Eqs. 13-14) of the raw image, or restricted to the reference pixel's micro-image.
#include <cstdint>
#include <vector>

#include "kernels/aligned_allocator.h"
#include "kernels/lattice.h"
#include "kernels/params.h"
#include "kernels/plane.h"

namespace plensim {

using CensusCode = std::uint64_t;   // up to 7x7 - 1 = 48 bits

// What a census is computed with: the window size and which window pixels take part.
struct CensusShape {
    int window = 5;   // 3, 5 or 7
    CensusNeighbourhood neighbourhood = CensusNeighbourhood::image;
    [[nodiscard]] static CensusShape of(const AlgorithmParams& p) { return {p.census_window, p.census_neighbourhood}; }
};

// Bit order: window pixels in raster order (top-left first), centre skipped; the first
// window pixel is the most significant bit. A window pixel contributes 1 iff
// I(centre) < I(neighbour) (Eq. 14) and it takes part: with `image` every pixel inside the image
// does, with `micro_image` only a valid pixel (Eq. 12) of the centre's micro-image. Pixels outside
// the image contribute 0. Invalid centre pixels (never searched) get code 0.
Plane<CensusCode> census_transform(const GreyImage& image, const MlaGeometry& geometry, CensusShape shape);
// The same into `out`, whose storage is reused (every code is written).
void census_transform(const GreyImage& image, const MlaGeometry& geometry, CensusShape shape, Plane<CensusCode>& out);

// Bits of a pixel's local lens label: (a mod 15) * 15 + (b mod 15) of its lens's lattice coordinates,
// 225 values and "invalid" in one byte. Two lenses with one label are at least 15 pitches apart, so
// the label tells "same micro-image" wherever two pixels are fewer than 15 pitches apart (a census
// window; a candidate and its target lens), for any lens count: what the kernels and the modelled
// on-chip buffers store instead of the lens index.
inline constexpr unsigned kLocalLensLabelBits = 8;
// The label a census word carries beside its code for an invalid pixel (Eq. 12): no lens label is >= 225.
inline constexpr std::uint8_t kInvalidPixelLabel = 255;
// The label stored beside pixel (x, y)'s code: its lens's local label if it is valid, else kInvalidPixelLabel.
[[nodiscard]] std::uint8_t pixel_label(const MlaGeometry& geometry, int x, int y);

// The census of whole frames of one camera (GoldenModel): the label of every pixel (which window
// pixels take part, whether the centre is valid) is prepared once from the geometry, then each
// frame's pixels are copied into a padded plane and transformed. Same codes as census_transform
// (which builds one of these per call).
class FrameCensus {
public:
    FrameCensus(const MlaGeometry& geometry, CensusShape shape);
    // `image` must have the geometry's size; `out`'s storage is reused (every code is written).
    void transform(const GreyImage& image, Plane<CensusCode>& out);

private:
    // Index of pixel (0, 0) in the padded planes (a multiple of 64: rows start on a cache line).
    [[nodiscard]] std::size_t origin() const { return static_cast<std::size_t>(window_ / 2) * stride_ + kLeftPad; }
    static constexpr std::size_t kLeftPad = 64;   // >= the largest half window, and one cache line
    int window_, width_, height_;
    std::size_t stride_;   // of the padded planes: the left pad, the row in whole 64-px blocks, a right pad
    AlignedVector<std::uint8_t> label_;    // window pixels with the centre's label take part; 255 = padding
    AlignedVector<std::uint8_t> centre_valid_;   // 0xFF where the pixel is valid (Eq. 12), else 0
    AlignedVector<std::uint8_t> pixels_;   // the frame, padded like label_
    std::vector<std::uint8_t> acc_;      // portable path: one row of the code's byte planes
};

// Census of a single pixel (the reference for tests and for the SystemC census stage).
CensusCode census_at(const GreyImage& image, const MlaGeometry& geometry, CensusShape shape, int x, int y);

// The census of an image that arrives slice by slice (the SystemC census stage): rows, or columns
// for a column-major scan. Same codes as census_transform.
class SliceCensus {
public:
    SliceCensus(const MlaGeometry& geometry, CensusShape shape, SliceAxis axis);
    // Slices before and after slice s whose pixels its codes depend on.
    [[nodiscard]] int reach_slices() const { return half_; }
    // Pixels of slice s in scan order: a row left to right, or a column top to bottom.
    void set_image_slice(int s, const std::uint8_t* pixels);
    // Codes of slice s in scan order; slices s - reach_slices() .. s + reach_slices() (inside the
    // frame) must have been set.
    void transform_slice(int s, CensusCode* codes) const;

private:
    [[nodiscard]] std::size_t at(int s, int i) const {
        return static_cast<std::size_t>(s + half_) * static_cast<std::size_t>(padded_length_) + static_cast<std::size_t>(i + half_);
    }
    int window_, half_;
    bool transposed_;
    int slices_, length_, padded_length_;
    std::vector<std::int32_t> key_;   // window pixels with the centre's key take part; -1 = padding
    std::vector<std::uint8_t> centre_valid_;   // 1 where the pixel is valid (Eq. 12)
    std::vector<std::uint8_t> pix_;
};

[[nodiscard]] constexpr int census_bits(int window) { return window * window - 1; }
// A census word as stored in DDR and the on-chip buffers: the code in its low census_bits(window)
// bits, the pixel's lens label in the 8 bits above.
[[nodiscard]] constexpr std::uint64_t census_word(CensusCode code, std::uint8_t label, int window) {
    return static_cast<std::uint64_t>(code) | static_cast<std::uint64_t>(label) << census_bits(window);
}
// Bytes of a census word: 4 while code and label fit 32 bits, else 8.
[[nodiscard]] constexpr int census_word_bytes(int window) {
    return census_bits(window) + static_cast<int>(kLocalLensLabelBits) <= 32 ? 4 : 8;
}

[[nodiscard]] inline int hamming_distance(CensusCode a, CensusCode b) {
    return __builtin_popcountll(a ^ b);
}

}  // namespace plensim
