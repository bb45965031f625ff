#include "kernels/metrics.h"

#include <cmath>
#include <cstdio>

namespace plensim {

DepthMetrics compute_metrics(const DepthMap& estimate, const Plane<std::uint8_t>& area, const DepthMap* truth) {
    DepthMetrics m;
    double sum_e = 0.0, sum_e2 = 0.0, sum_rel = 0.0;
    std::size_t bad = 0;
    for (std::size_t p = 0; p < estimate.size(); ++p) {
        if (!area.data[p]) continue;
        ++m.area_pixels;
        const float v = estimate.data[p];
        if (v <= 0.0f) continue;
        ++m.valid_pixels;
        if (!truth) continue;
        const float t = truth->data[p];
        // No truth here: 0 or negative, or NaN / infinity as depth maps often mark missing depth.
        if (!(t > 0.0f) || !std::isfinite(t)) continue;
        ++m.compared_pixels;
        const double e = static_cast<double>(v) - t;
        sum_e += e;
        sum_e2 += e * e;
        sum_rel += std::abs(e) / t;
        if (std::abs(e) >= 1.0) ++bad;   // BPR: error >= 1 virtual-depth unit
    }
    m.density = m.area_pixels ? static_cast<double>(m.valid_pixels) / static_cast<double>(m.area_pixels) : 0.0;
    if (m.compared_pixels) {
        const double n = static_cast<double>(m.compared_pixels);
        const double mean = sum_e / n;
        m.std_deviation = std::sqrt(std::max(0.0, sum_e2 / n - mean * mean));
        m.bad_pixel_rate_percent = 100.0 * static_cast<double>(bad) / n;
        m.abs_rel_error = sum_rel / n;
        m.rmse = std::sqrt(sum_e2 / n);
    }
    return m;
}

std::string accuracy_text(const DepthMetrics& m) {
    if (m.valid_pixels == 0) return "no pixel has an estimate, so none to compare with the truth";
    if (m.compared_pixels == 0) return "no estimate has a truth value to compare with (truth 0, negative, NaN or infinite there)";
    char text[96];
    std::snprintf(text, sizeof text, "BPR %.2f %%, AbsRel %.3f", m.bad_pixel_rate_percent, m.abs_rel_error);
    return text;
}

}  // namespace plensim
