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

}  // namespace

Plane<CensusCode> census_transform(const GreyImage& image, const MlaGeometry& g, int window) {
    const int half = window / 2;
    const int w = image.width, h = image.height;
    const int pw = w + 2 * half;
    // Padded key and pixel planes: per-thread scratch reused across frames (fresh pages are costly).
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
    Plane<CensusCode> out(w, h, 0);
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
