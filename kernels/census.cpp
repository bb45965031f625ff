#include "kernels/census.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "kernels/errors.h"

#if defined(__AVX512F__) && defined(__AVX512BW__)
#include <immintrin.h>
#define PLENSIM_CENSUS_AVX512 1   // a block's code bytes in registers across the window offsets
#else
#define PLENSIM_CENSUS_AVX512 0
#endif

namespace plensim {
namespace {

// Key of a pixel for "takes part in the centre's census": with `image` every pixel inside the image
// shares one key; with `micro_image` a valid pixel (Eq. 12) has its lens index and the others none.
constexpr int kNoKey = -1;
inline int census_key(const MlaGeometry& g, CensusNeighbourhood n, int x, int y) {
    if (!g.valid.contains(x, y)) return kNoKey;
    if (n == CensusNeighbourhood::image) return 0;
    return g.valid.at(x, y) ? g.lens_of_pixel.at(x, y) : kNoKey;
}

}  // namespace

CensusCode census_at(const GreyImage& image, const MlaGeometry& g, CensusShape shape, int x, int y) {
    if (!g.valid.contains(x, y) || !g.valid.at(x, y)) return 0;
    const int centre_key = census_key(g, shape.neighbourhood, x, y);
    const int half = shape.window / 2;
    const int centre = image.at(x, y);
    CensusCode code = 0;
    for (int dy = -half; dy <= half; ++dy)
        for (int dx = -half; dx <= half; ++dx) {
            if (dx == 0 && dy == 0) continue;   // P_r is not in N(P_r) (Eq. 13)
            const int nx = x + dx, ny = y + dy;
            const bool takes_part = census_key(g, shape.neighbourhood, nx, ny) == centre_key;
            const bool brighter = takes_part && centre < image.at(nx, ny);   // Eq. 14
            code = (code << 1) | (brighter ? 1u : 0u);
        }
    return code;
}

namespace {

// Row-wise form of census_at: for each window offset, one vectorisable pass over a padded row.
// Code is uint32_t for windows up to 5x5 (24 bits) so that the lanes are 32 bits wide. The padded
// planes hold slices as rows (stride pw); `transposed`: the slices are image columns, so the window
// offset (dx, dy) is dx slices and dy positions away. Slices [s0, s1) go to out (length per slice).
template <typename Code>
void census_slices(const std::int32_t* key, const std::uint8_t* valid, const std::uint8_t* pix, int pw, int length, int half,
                   bool transposed, int s0, int s1, CensusCode* out) {
    std::vector<Code> acc(static_cast<std::size_t>(length));
    for (int s = s0; s < s1; ++s) {
        Code* __restrict row = acc.data();
        for (int x = 0; x < length; ++x) row[x] = 0;
        const std::size_t base = static_cast<std::size_t>(s + half) * pw + half;
        const std::int32_t* kc = &key[base];
        const std::uint8_t* vc = &valid[base];
        const std::uint8_t* ic = &pix[base];
        for (int dy = -half; dy <= half; ++dy)   // raster order of the window: the bit order of census_at
            for (int dx = -half; dx <= half; ++dx) {
                if (dx == 0 && dy == 0) continue;
                const std::ptrdiff_t off = transposed ? static_cast<std::ptrdiff_t>(dx) * pw + dy
                                                      : static_cast<std::ptrdiff_t>(dy) * pw + dx;
                const std::int32_t* kn = kc + off;
                const std::uint8_t* in = ic + off;
                for (int x = 0; x < length; ++x) {
                    const Code bit = (vc[x] != 0) & (kn[x] == kc[x]) & (ic[x] < in[x]);
                    row[x] = static_cast<Code>((row[x] << 1) | bit);
                }
            }
        CensusCode* dst = out + static_cast<std::size_t>(s - s0) * static_cast<std::size_t>(length);
        for (int x = 0; x < length; ++x) dst[x] = row[x];
    }
}

void census_slices_any(const std::int32_t* key, const std::uint8_t* valid, const std::uint8_t* pix, int pw, int length,
                       int window, bool transposed, int s0, int s1, CensusCode* out) {
    if (census_bits(window) <= 32)
        census_slices<std::uint32_t>(key, valid, pix, pw, length, window / 2, transposed, s0, s1, out);
    else
        census_slices<CensusCode>(key, valid, pix, pw, length, window / 2, transposed, s0, s1, out);
}

constexpr std::uint8_t kNoLabel = kInvalidPixelLabel;   // the padding, and invalid pixels of a micro_image census
constexpr std::size_t kBlock = 64;        // pixels per block: one 512-bit vector of bytes

// Label of a lens: (a mod 15) * 15 + (b mod 15) of its lattice coordinates. Two lenses with the same
// label are at least 15 pitches (>= 30 px) apart, so two pixels of one census window (at most 3 px
// apart in x and y) carry the same label only if they belong to the same lens: the label is as good
// as the lens index for "same micro-image", in one byte.
std::uint8_t lens_label(const MicroLens& lens) {
    constexpr int kPeriod = 15;
    const auto mod = [](int v) { return ((v % kPeriod) + kPeriod) % kPeriod; };
    return static_cast<std::uint8_t>(mod(lens.lattice.a) * kPeriod + mod(lens.lattice.b));
}

// One row of a micro_image census's label plane: the label of a valid pixel's lens, kNoLabel elsewhere.
void label_row(const std::uint8_t* __restrict valid, const std::int32_t* __restrict lens, const std::uint32_t* __restrict label_of_lens,
               std::uint8_t* __restrict out, std::size_t n) {
    for (std::size_t x = 0; x < n; ++x)
        out[x] = static_cast<std::uint8_t>(valid[x] ? label_of_lens[static_cast<std::uint32_t>(lens[x])] : kNoLabel);
}

// One window offset over a row in byte lanes: bit = the neighbour takes part (same label) and the
// centre is darker (Eq. 14), shifted into the code's byte plane.
void census_byte_pass(const std::uint8_t* __restrict lc, const std::uint8_t* __restrict ic, const std::uint8_t* __restrict ln,
                      const std::uint8_t* __restrict in, std::uint8_t* __restrict acc, std::size_t n) {
    for (std::size_t x = 0; x < n; ++x) {
        const std::uint8_t bit = (ln[x] == lc[x]) & (ic[x] < in[x]);
        acc[x] = static_cast<std::uint8_t>((acc[x] << 1) | bit);
    }
}

// The byte planes (plane p holds bits 8p..8p+7) joined into codes; invalid centres get 0.
void finish_codes(std::uint8_t* __restrict acc, int planes, std::size_t n, const std::uint8_t* __restrict centre_valid,
                  CensusCode* __restrict out) {
    for (std::size_t x = 0; x < n; ++x) out[x] = 0;
    for (int p = 0; p < planes; ++p) {
        std::uint8_t* __restrict a = acc + static_cast<std::size_t>(p) * n;
        for (std::size_t x = 0; x < n; ++x) {
            out[x] |= static_cast<CensusCode>(a[x] & centre_valid[x]) << (8 * p);
            a[x] = 0;
        }
    }
}

// Rows of the padded planes (row r of the image at lab/pix + r * stride), portable: per window offset
// one vectorisable pass over the row.
void census_rows_portable(const std::uint8_t* lab, const std::uint8_t* valid, const std::uint8_t* pix, std::size_t stride,
                          int window, int w, int h, std::vector<std::uint8_t>& acc, CensusCode* out) {
    const int half = window / 2;
    const int bits = census_bits(window);
    const int planes = bits / 8;   // 8, 24, 48 bits: whole bytes
    const std::size_t n = static_cast<std::size_t>(w);
    acc.assign(static_cast<std::size_t>(planes) * n, 0);
    for (int y = 0; y < h; ++y) {
        const std::uint8_t* lc = lab + static_cast<std::size_t>(y) * stride;
        const std::uint8_t* ic = pix + static_cast<std::size_t>(y) * stride;
        int bit = bits;   // raster order of the window: the bit order of census_at
        for (int dy = -half; dy <= half; ++dy)
            for (int dx = -half; dx <= half; ++dx) {
                if (dx == 0 && dy == 0) continue;
                --bit;
                const std::ptrdiff_t off = static_cast<std::ptrdiff_t>(dy) * static_cast<std::ptrdiff_t>(stride) + dx;
                census_byte_pass(lc, ic, lc + off, ic + off, &acc[static_cast<std::size_t>(bit / 8) * n], n);
            }
        finish_codes(acc.data(), planes, n, valid + static_cast<std::size_t>(y) * stride, out + static_cast<std::size_t>(y) * n);
    }
}

#if PLENSIM_CENSUS_AVX512
// The same with each 64-pixel block's code bytes kept in registers across the window offsets: per
// offset two loads, a label compare, a masked brightness compare and the shift-in.
template <int Window>
void census_rows_avx512(const std::uint8_t* lab, const std::uint8_t* centre_valid, const std::uint8_t* pix, std::size_t stride, int w,
                        int h, CensusCode* out) {
    constexpr int kHalf = Window / 2;
    constexpr int kBits = census_bits(Window);
    constexpr int kPlanes = kBits / 8;
    const __m512i one = _mm512_set1_epi8(1);
    const std::ptrdiff_t st = static_cast<std::ptrdiff_t>(stride);
    const std::size_t wu = static_cast<std::size_t>(w);
    for (int y = 0; y < h; ++y) {
        const std::uint8_t* lrow = lab + static_cast<std::size_t>(y) * stride;
        const std::uint8_t* vrow = centre_valid + static_cast<std::size_t>(y) * stride;
        const std::uint8_t* prow = pix + static_cast<std::size_t>(y) * stride;
        CensusCode* orow = out + static_cast<std::size_t>(y) * wu;
        for (std::size_t x0 = 0; x0 < wu; x0 += kBlock) {
            const std::uint8_t* lc = lrow + x0;
            const std::uint8_t* ic = prow + x0;
            const __m512i lcv = _mm512_load_si512(lc);
            const __m512i icv = _mm512_load_si512(ic);
            __m512i acc[kPlanes];
            for (__m512i& a : acc) a = _mm512_setzero_si512();
            // Window offset I (raster order, the centre skipped) sets bit kBits - 1 - I, the bit order of
            // census_at; unrolled at compile time so that the accumulators stay in registers.
            const auto offset_step = [&]<int I>() {
                constexpr int kCell = I < kBits / 2 ? I : I + 1;
                constexpr int kDy = kCell / Window - kHalf;
                constexpr int kDx = kCell % Window - kHalf;
                constexpr int kPlane = (kBits - 1 - I) / 8;
                const std::ptrdiff_t off = kDy * st + kDx;
                const __mmask64 same = _mm512_cmpeq_epi8_mask(_mm512_loadu_si512(lc + off), lcv);
                const __mmask64 set = _mm512_mask_cmplt_epu8_mask(same, icv, _mm512_loadu_si512(ic + off));
                const __m512i doubled = _mm512_add_epi8(acc[kPlane], acc[kPlane]);
                acc[kPlane] = _mm512_mask_add_epi8(doubled, set, doubled, one);
            };
            [&]<int... I>(std::integer_sequence<int, I...>) { (offset_step.template operator()<I>(), ...); }(
                std::make_integer_sequence<int, kBits>{});
            // Invalid centres get 0; the block's codes (up to 64, fewer at the row end) as 64-bit words.
            const __mmask64 valid = _mm512_test_epi8_mask(_mm512_load_si512(vrow + x0), _mm512_load_si512(vrow + x0));
            alignas(64) std::uint8_t bytes[kPlanes][kBlock];
            for (int p = 0; p < kPlanes; ++p) _mm512_store_si512(bytes[p], _mm512_maskz_mov_epi8(valid, acc[p]));
            const std::size_t n = std::min(kBlock, wu - x0);
            for (std::size_t c = 0; c < n; c += 8) {
                __m512i q = _mm512_setzero_si512();
                for (int p = 0; p < kPlanes; ++p) {
                    // The maskz forms (all lanes): GCC 12 warns about the undefined source of the plain ones.
                    const __m512i b =
                        _mm512_maskz_cvtepu8_epi64(0xFF, _mm_loadl_epi64(reinterpret_cast<const __m128i*>(&bytes[p][c])));
                    q = _mm512_or_si512(q, _mm512_maskz_slli_epi64(0xFF, b, 8 * p));
                }
                const __mmask8 lanes = static_cast<__mmask8>(n - c >= 8 ? 0xFF : (1u << (n - c)) - 1);
                _mm512_mask_storeu_epi64(orow + x0 + c, lanes, q);
            }
        }
    }
}
#endif

}  // namespace

Plane<CensusCode> census_transform(const GreyImage& image, const MlaGeometry& g, CensusShape shape) {
    Plane<CensusCode> out;
    census_transform(image, g, shape, out);
    return out;
}

void census_transform(const GreyImage& image, const MlaGeometry& g, CensusShape shape, Plane<CensusCode>& out) {
    FrameCensus(g, shape).transform(image, out);
}

FrameCensus::FrameCensus(const MlaGeometry& g, CensusShape shape)
    : window_(shape.window), width_(g.width), height_(g.height),
      stride_(kLeftPad + (static_cast<std::size_t>(g.width) + kBlock - 1) / kBlock * kBlock + kBlock),
      label_(stride_ * static_cast<std::size_t>(g.height + 2 * (shape.window / 2)) + kBlock, kNoLabel),
      centre_valid_(label_.size(), 0), pixels_(label_.size(), 0) {
    std::vector<std::uint32_t> label_of_lens(g.lenses.size());   // 32-bit entries: the row loop gathers them
    for (std::size_t l = 0; l < g.lenses.size(); ++l) label_of_lens[l] = lens_label(g.lenses[l]);
    const std::size_t n = static_cast<std::size_t>(width_);
    for (int y = 0; y < height_; ++y) {
        const std::size_t row = origin() + static_cast<std::size_t>(y) * stride_;
        const std::uint8_t* valid = &g.valid.data[g.valid.index(0, y)];
        if (shape.neighbourhood == CensusNeighbourhood::image)
            std::memset(&label_[row], 0, n);   // every pixel of the image takes part
        else
            label_row(valid, &g.lens_of_pixel.data[g.lens_of_pixel.index(0, y)], label_of_lens.data(), &label_[row], n);
        for (std::size_t x = 0; x < n; ++x) centre_valid_[row + x] = valid[x] ? 0xFF : 0;
    }
}

void FrameCensus::transform(const GreyImage& image, Plane<CensusCode>& out) {
    if (image.width != width_ || image.height != height_)
        throw InputError("census: image of " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                         " px for a geometry of " + std::to_string(width_) + "x" + std::to_string(height_));
    out.reshape(width_, height_);
    for (int y = 0; y < height_; ++y)
        std::memcpy(&pixels_[origin() + static_cast<std::size_t>(y) * stride_], &image.data[image.index(0, y)],
                    static_cast<std::size_t>(width_));
    const std::uint8_t* lab = &label_[origin()];
    const std::uint8_t* valid = &centre_valid_[origin()];
    const std::uint8_t* pix = &pixels_[origin()];
#if PLENSIM_CENSUS_AVX512
    {
        switch (window_) {
            case 3: census_rows_avx512<3>(lab, valid, pix, stride_, width_, height_, out.data.data()); return;
            case 5: census_rows_avx512<5>(lab, valid, pix, stride_, width_, height_, out.data.data()); return;
            case 7: census_rows_avx512<7>(lab, valid, pix, stride_, width_, height_, out.data.data()); return;
            default: break;
        }
    }
#endif
    census_rows_portable(lab, valid, pix, stride_, window_, width_, height_, acc_, out.data.data());
}

SliceCensus::SliceCensus(const MlaGeometry& g, CensusShape shape, SliceAxis axis)
    : window_(shape.window), half_(shape.window / 2), transposed_(axis == SliceAxis::columns),
      slices_(transposed_ ? g.width : g.height), length_(transposed_ ? g.height : g.width), padded_length_(length_ + 2 * half_),
      key_(static_cast<std::size_t>(padded_length_) * static_cast<std::size_t>(slices_ + 2 * half_), kNoKey),
      centre_valid_(key_.size(), 0), pix_(key_.size(), 0) {
    for (int s = 0; s < slices_; ++s)
        for (int i = 0; i < length_; ++i) {
            const int x = transposed_ ? s : i, y = transposed_ ? i : s;
            key_[at(s, i)] = census_key(g, shape.neighbourhood, x, y);
            centre_valid_[at(s, i)] = g.valid.at(x, y);
        }
}

void SliceCensus::set_image_slice(int s, const std::uint8_t* pixels) {
    for (int i = 0; i < length_; ++i) pix_[at(s, i)] = pixels[i];
}

void SliceCensus::transform_slice(int s, CensusCode* codes) const {
    census_slices_any(key_.data(), centre_valid_.data(), pix_.data(), padded_length_, length_, window_, transposed_, s, s + 1, codes);
}

std::uint8_t pixel_label(const MlaGeometry& geometry, int x, int y) {
    if (!geometry.valid.at(x, y)) return kInvalidPixelLabel;
    return lens_label(geometry.lenses[static_cast<std::size_t>(geometry.lens_of_pixel.at(x, y))]);
}

}  // namespace plensim
