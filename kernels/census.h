#pragma once
// Census transform (Eqs. 13-14) restricted to the reference pixel's micro-image.
#include <cstdint>
#include <vector>

#include "kernels/aligned_allocator.h"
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
// The same into `out`, whose storage is reused (every code is written).
void census_transform(const GreyImage& image, const MlaGeometry& geometry, int window, Plane<CensusCode>& out);

// The census of whole frames of one camera (GoldenModel): the micro-image label of every pixel is
// prepared once from the geometry, then each frame's pixels are copied into a padded plane and
// transformed. Same codes as census_transform (which builds one of these per call).
class FrameCensus {
public:
    FrameCensus(const MlaGeometry& geometry, int window);
    // `image` must have the geometry's size; `out`'s storage is reused (every code is written).
    void transform(const GreyImage& image, Plane<CensusCode>& out);

private:
    // Index of pixel (0, 0) in the padded planes (a multiple of 64: rows start on a cache line).
    [[nodiscard]] std::size_t origin() const { return static_cast<std::size_t>(window_ / 2) * stride_ + kLeftPad; }
    static constexpr std::size_t kLeftPad = 64;   // >= the largest half window, and one cache line
    int window_, width_, height_;
    std::size_t stride_;   // of the padded planes: the left pad, the row in whole 64-px blocks, a right pad
    AlignedVector<std::uint8_t> label_;    // micro-image label of a valid pixel; 255 = invalid pixel or padding
    AlignedVector<std::uint8_t> pixels_;   // the frame, padded like label_
    std::vector<std::uint8_t> acc_;      // portable path: one row of the code's byte planes
};

// Census of a single pixel (the reference for tests and for the SystemC census stage).
CensusCode census_at(const GreyImage& image, const MlaGeometry& geometry, int window, int x, int y);

// The census of an image that arrives slice by slice (the SystemC census stage): rows, or columns
// for a column-major scan. Same codes as census_transform.
class SliceCensus {
public:
    SliceCensus(const MlaGeometry& geometry, int window, SliceAxis axis);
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
    std::vector<std::int32_t> key_;   // lens of a valid pixel, -1 otherwise and in the padding
    std::vector<std::uint8_t> pix_;
};

[[nodiscard]] constexpr int census_bits(int window) { return window * window - 1; }

[[nodiscard]] inline int hamming_distance(CensusCode a, CensusCode b) {
    return __builtin_popcountll(a ^ b);
}

}  // namespace plensim
