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
// Code is uint32_t for windows up to 5x5 (24 bits) so that the lanes are 32 bits wide.
template <typename Code>
void census_rows(const std::vector<std::int32_t>& key, const std::vector<std::uint8_t>& pix, int pw, int w, int h,
                 int half, Plane<CensusCode>& out) {
    std::vector<Code> acc(static_cast<std::size_t>(w));
    for (int y = 0; y < h; ++y) {
        Code* __restrict row = acc.data();
        for (int x = 0; x < w; ++x) row[x] = 0;
        const std::size_t base = static_cast<std::size_t>(y + half) * pw + half;
        const std::int32_t* kc = &key[base];
        const std::uint8_t* ic = &pix[base];
        for (int dy = -half; dy <= half; ++dy)
            for (int dx = -half; dx <= half; ++dx) {
                if (dx == 0 && dy == 0) continue;
                const std::ptrdiff_t off = static_cast<std::ptrdiff_t>(dy) * pw + dx;
                const std::int32_t* kn = kc + off;
                const std::uint8_t* in = ic + off;
                for (int x = 0; x < w; ++x) {
                    const Code bit = (kc[x] >= 0) & (kn[x] == kc[x]) & (ic[x] < in[x]);
                    row[x] = static_cast<Code>((row[x] << 1) | bit);
                }
            }
        CensusCode* dst = &out.data[out.index(0, y)];
        for (int x = 0; x < w; ++x) dst[x] = row[x];
    }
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
    if (census_bits(window) <= 32) census_rows<std::uint32_t>(key, pix, pw, w, h, half, out);
    else census_rows<CensusCode>(key, pix, pw, w, h, half, out);
    return out;
}

}  // namespace plensim
