#include "kernels/census.h"

#include <vector>

namespace plensim {
namespace {

// Key of a pixel for "same valid micro-image": its lens index if valid (Eq. 12), else -1.
inline int valid_key(const MlaGeometry& g, int x, int y) {
    if (!g.valid.contains(x, y) || !g.valid.at(x, y)) return -1;
    return g.lens_of_pixel.at(x, y);
}

}  // namespace

CensusCode census_at(const GreyImage& image, const MlaGeometry& g, int window, int x, int y) {
    const int centre_key = valid_key(g, x, y);
    if (centre_key < 0) return 0;
    const int half = window / 2;
    const int centre = image.at(x, y);
    CensusCode code = 0;
    for (int dy = -half; dy <= half; ++dy)
        for (int dx = -half; dx <= half; ++dx) {
            if (dx == 0 && dy == 0) continue;   // P_r is not in N(P_r) (Eq. 13)
            const int nx = x + dx, ny = y + dy;
            const bool same_image = valid_key(g, nx, ny) == centre_key;
            const bool brighter = same_image && centre < image.at(nx, ny);   // Eq. 14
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
void census_slices(const std::int32_t* key, const std::uint8_t* pix, int pw, int length, int half, bool transposed,
                   int s0, int s1, CensusCode* out) {
    std::vector<Code> acc(static_cast<std::size_t>(length));
    for (int s = s0; s < s1; ++s) {
        Code* __restrict row = acc.data();
        for (int x = 0; x < length; ++x) row[x] = 0;
        const std::size_t base = static_cast<std::size_t>(s + half) * pw + half;
        const std::int32_t* kc = &key[base];
        const std::uint8_t* ic = &pix[base];
        for (int dy = -half; dy <= half; ++dy)   // raster order of the window: the bit order of census_at
            for (int dx = -half; dx <= half; ++dx) {
                if (dx == 0 && dy == 0) continue;
                const std::ptrdiff_t off = transposed ? static_cast<std::ptrdiff_t>(dx) * pw + dy
                                                      : static_cast<std::ptrdiff_t>(dy) * pw + dx;
                const std::int32_t* kn = kc + off;
                const std::uint8_t* in = ic + off;
                for (int x = 0; x < length; ++x) {
                    const Code bit = (kc[x] >= 0) & (kn[x] == kc[x]) & (ic[x] < in[x]);
                    row[x] = static_cast<Code>((row[x] << 1) | bit);
                }
            }
        CensusCode* dst = out + static_cast<std::size_t>(s - s0) * static_cast<std::size_t>(length);
        for (int x = 0; x < length; ++x) dst[x] = row[x];
    }
}

void census_slices_any(const std::int32_t* key, const std::uint8_t* pix, int pw, int length, int window, bool transposed,
                       int s0, int s1, CensusCode* out) {
    if (census_bits(window) <= 32) census_slices<std::uint32_t>(key, pix, pw, length, window / 2, transposed, s0, s1, out);
    else census_slices<CensusCode>(key, pix, pw, length, window / 2, transposed, s0, s1, out);
}

// One window offset over a row in byte lanes: bit = same lens (both key bytes equal) and centre darker
// than the neighbour, shifted into the code plane.
void census_byte_pass(const std::uint8_t* __restrict lc, const std::uint8_t* __restrict hc, const std::uint8_t* __restrict ic,
                      const std::uint8_t* __restrict ln, const std::uint8_t* __restrict hn, const std::uint8_t* __restrict in,
                      std::uint8_t* __restrict acc, int n) {
    for (int x = 0; x < n; ++x) {
        const std::uint8_t bit = (ln[x] == lc[x]) & (hn[x] == hc[x]) & (ic[x] < in[x]);
        acc[x] = static_cast<std::uint8_t>((acc[x] << 1) | bit);
    }
}

// One row of the padded key and pixel planes; returns nonzero if a valid pixel's lens index does not
// fit in [0, 0xFFFF).
std::uint32_t fill_key_row(const std::uint8_t* __restrict valid, const std::int32_t* __restrict lens, const std::uint8_t* __restrict in,
                           std::uint8_t* __restrict lo, std::uint8_t* __restrict hi, std::uint8_t* __restrict px, int n) {
    std::uint32_t too_wide = 0;
    for (int x = 0; x < n; ++x) {
        const std::uint32_t l = static_cast<std::uint32_t>(lens[x]);
        const std::uint32_t v = valid[x] != 0;
        const std::uint32_t k = v ? l : 0xFFFFu;
        too_wide |= v & static_cast<std::uint32_t>(l >= 0xFFFFu);
        lo[x] = static_cast<std::uint8_t>(k);
        hi[x] = static_cast<std::uint8_t>(k >> 8);
        px[x] = in[x];
    }
    return too_wide;
}

// The byte planes (plane p holds bits 8p..8p+7) joined into codes; invalid centres get 0.
void finish_codes(std::uint8_t* __restrict acc, int planes, int n, const std::uint8_t* __restrict valid, CensusCode* __restrict out) {
    for (int x = 0; x < n; ++x) out[x] = 0;
    for (int p = 0; p < planes; ++p) {
        std::uint8_t* __restrict a = acc + static_cast<std::size_t>(p) * static_cast<std::size_t>(n);
        for (int x = 0; x < n; ++x) {
            out[x] |= static_cast<CensusCode>(valid[x] ? a[x] : 0) << (8 * p);
            a[x] = 0;
        }
    }
}

// The whole frame in 8-bit lanes: the lens index of each pixel split into two byte planes (same lens
// iff both bytes are equal; 0xFFFF marks invalid pixels and the padding), and the code built in byte
// planes of 8 bits each (window^2 - 1 = 8, 24 or 48 bits: 1, 3 or 6 planes), most significant first.
// Returns false (and leaves out alone) when a valid pixel's lens index does not fit 16 bits.
bool census_bytes(const GreyImage& image, const MlaGeometry& g, int window, Plane<CensusCode>& out) {
    constexpr std::uint8_t kNone = 0xFF;   // both key bytes of invalid pixels and the padding
    const int half = window / 2;
    const int w = image.width, h = image.height;
    const std::size_t pw = static_cast<std::size_t>(w + 2 * half);
    // Padded planes: per-thread scratch reused across frames (fresh pages are costly).
    thread_local std::vector<std::uint8_t> key_lo, key_hi, pix;
    const std::size_t n = pw * static_cast<std::size_t>(h + 2 * half);
    key_lo.assign(n, kNone);
    key_hi.assign(n, kNone);
    pix.assign(n, 0);
    std::uint32_t too_wide = 0;   // a valid pixel's lens index outside [0, 0xFFFF)
    for (int y = 0; y < h; ++y) {
        const std::size_t src = static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
        const std::size_t dst = static_cast<std::size_t>(y + half) * pw + static_cast<std::size_t>(half);
        too_wide |= fill_key_row(&g.valid.data[src], &g.lens_of_pixel.data[src], &image.data[src], &key_lo[dst], &key_hi[dst],
                                 &pix[dst], w);
    }
    if (too_wide) return false;
    const int bits = census_bits(window);
    const int planes = bits / 8;   // 8, 24, 48 bits: whole bytes
    thread_local std::vector<std::uint8_t> acc;
    acc.assign(static_cast<std::size_t>(planes) * static_cast<std::size_t>(w), 0);
    for (int y = 0; y < h; ++y) {
        const std::size_t base = static_cast<std::size_t>(y + half) * pw + static_cast<std::size_t>(half);
        const std::uint8_t* lc = &key_lo[base];
        const std::uint8_t* hc = &key_hi[base];
        const std::uint8_t* ic = &pix[base];
        int bit = bits;   // raster order of the window: the bit order of census_at
        for (int dy = -half; dy <= half; ++dy)
            for (int dx = -half; dx <= half; ++dx) {
                if (dx == 0 && dy == 0) continue;
                --bit;
                const std::ptrdiff_t off = static_cast<std::ptrdiff_t>(dy) * static_cast<std::ptrdiff_t>(pw) + dx;
                census_byte_pass(lc, hc, ic, lc + off, hc + off, ic + off,
                                 &acc[static_cast<std::size_t>(bit / 8) * static_cast<std::size_t>(w)], w);
            }
        CensusCode* dst = &out.data[static_cast<std::size_t>(y) * static_cast<std::size_t>(w)];
        finish_codes(acc.data(), planes, w, &g.valid.data[static_cast<std::size_t>(y) * static_cast<std::size_t>(w)], dst);
    }
    return true;
}

}  // namespace

Plane<CensusCode> census_transform(const GreyImage& image, const MlaGeometry& g, int window) {
    Plane<CensusCode> out(image.width, image.height, 0);
    if (census_bytes(image, g, window, out)) return out;
    // A valid pixel's lens index outside 16 bits: 32-bit keys in padded planes (per-thread scratch).
    const int half = window / 2;
    const int w = image.width, h = image.height;
    const int pw = w + 2 * half;
    thread_local std::vector<std::int32_t> key;
    thread_local std::vector<std::uint8_t> pix;
    key.assign(static_cast<std::size_t>(pw) * (h + 2 * half), -1);
    pix.assign(key.size(), 0);
    for (int y = 0; y < h; ++y) {
        const std::size_t src = static_cast<std::size_t>(y) * w;
        const std::size_t dst = static_cast<std::size_t>(y + half) * pw + half;
        for (int x = 0; x < w; ++x) {
            key[dst + x] = g.valid.data[src + x] ? g.lens_of_pixel.data[src + x] : -1;
            pix[dst + x] = image.data[src + x];
        }
    }
    census_slices_any(key.data(), pix.data(), pw, w, window, false, 0, h, out.data.data());
    return out;
}

SliceCensus::SliceCensus(const MlaGeometry& g, int window, SliceAxis axis)
    : window_(window), half_(window / 2), transposed_(axis == SliceAxis::columns),
      slices_(transposed_ ? g.width : g.height), length_(transposed_ ? g.height : g.width), padded_length_(length_ + 2 * half_),
      key_(static_cast<std::size_t>(padded_length_) * static_cast<std::size_t>(slices_ + 2 * half_), -1),
      pix_(key_.size(), 0) {
    for (int s = 0; s < slices_; ++s)
        for (int i = 0; i < length_; ++i) {
            const std::size_t p = transposed_ ? g.valid.index(s, i) : g.valid.index(i, s);
            key_[at(s, i)] = g.valid.data[p] ? g.lens_of_pixel.data[p] : -1;
        }
}

void SliceCensus::set_image_slice(int s, const std::uint8_t* pixels) {
    for (int i = 0; i < length_; ++i) pix_[at(s, i)] = pixels[i];
}

void SliceCensus::transform_slice(int s, CensusCode* codes) const {
    census_slices_any(key_.data(), pix_.data(), padded_length_, length_, window_, transposed_, s, s + 1, codes);
}

}  // namespace plensim
