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

Plane<CensusCode> census_transform(const GreyImage& image, const MlaGeometry& g, int window) {
    // Row-wise form of census_at: for each window offset, one vectorisable pass over a padded row.
    const int half = window / 2;
    const int w = image.width, h = image.height;
    const int pw = w + 2 * half;
    std::vector<std::int32_t> key(static_cast<std::size_t>(pw) * (h + 2 * half), -1);
    std::vector<std::uint8_t> pix(key.size(), 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t p = static_cast<std::size_t>(y + half) * pw + (x + half);
            key[p] = g.valid.at(x, y) ? g.lens_of_pixel.at(x, y) : -1;
            pix[p] = image.at(x, y);
        }
    Plane<CensusCode> out(w, h, 0);
    for (int y = 0; y < h; ++y) {
        CensusCode* row = &out.data[out.index(0, y)];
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
                    const CensusCode bit = (kc[x] >= 0) & (kn[x] == kc[x]) & (ic[x] < in[x]);
                    row[x] = (row[x] << 1) | bit;
                }
            }
    }
    return out;
}

}  // namespace plensim
