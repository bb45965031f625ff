#include "kernels/metrics.h"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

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

std::size_t flat_window_estimates(const GreyImage& image, const DepthMap& estimate, int census_window) {
    if (image.data.empty()) return 0;
    // The window's darkest and brightest samples (erosion and dilation by the window); a replicated
    // border adds no new level, so a window cut by the border is judged on the pixels it holds.
    const cv::Mat grey(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.data.data()));
    const cv::Mat window = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(census_window, census_window));
    cv::Mat darkest, brightest;
    cv::erode(grey, darkest, window, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
    cv::dilate(grey, brightest, window, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
    std::size_t flat = 0;
    for (int y = 0; y < image.height; ++y) {
        const std::uint8_t* lo = darkest.ptr<std::uint8_t>(y);
        const std::uint8_t* hi = brightest.ptr<std::uint8_t>(y);
        for (int x = 0; x < image.width; ++x)
            if (estimate.at(x, y) > 0.0f && lo[x] == hi[x]) ++flat;
    }
    return flat;
}

std::string flat_window_warning(const std::string& image_name, std::size_t flat, std::size_t estimates, int census_window) {
    // 1 %: a textured frame has next to none (the embedded scenes: 0), so more is an area
    // without texture, not the odd pixel.
    if (flat == 0 || 100 * flat <= estimates) return {};
    char text[512];
    std::snprintf(text, sizeof text,
                  "%s: %zu of the %zu depth estimates (%.1f %%) come from pixels whose %dx%d census window holds one grey "
                  "level (a black border, an unlit area, a clipped highlight): their code matches any flat candidate, so these "
                  "depths are chance",
                  image_name.c_str(), flat, estimates, 100.0 * static_cast<double>(flat) / static_cast<double>(estimates),
                  census_window, census_window);
    return text;
}

}  // namespace plensim
