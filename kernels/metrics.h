#pragma once
// Accuracy metrics of Tables 2-3 against a ground-truth virtual-depth map (no truth where a value
// is 0 or negative, NaN or infinite).
#include <cstddef>
#include <string>

#include "kernels/plane.h"

namespace plensim {

struct DepthMetrics {
    std::size_t valid_pixels = 0;        // pixels with an estimate
    std::size_t area_pixels = 0;         // pixels of the evaluated area (valid micro-image pixels)
    double density = 0.0;                // valid_pixels / area_pixels
    std::size_t compared_pixels = 0;     // estimate and ground truth both present
    double std_deviation = 0.0;          // of the error v_est - v_true, virtual-depth units
    double bad_pixel_rate_percent = 0.0; // BPR: % of compared pixels with |error| >= 1 virtual-depth unit
    double abs_rel_error = 0.0;          // mean |v_est - v_true| / v_true
    double rmse = 0.0;
};

// area: mask of the evaluated area (e.g. the Eq. 12 valid mask); truth may be empty.
DepthMetrics compute_metrics(const DepthMap& estimate, const Plane<std::uint8_t>& area, const DepthMap* truth);

// The accuracy for a summary line: "BPR 36.80 %, AbsRel 0.123", or, when no estimated pixel has a
// truth value (a truth of zeros reads as none), that there was nothing to compare: 0 % would read
// as a perfect result.
std::string accuracy_text(const DepthMetrics& metrics);

// Estimates whose reference pixel sees one grey level over its census window (window x window,
// cut at the image border): a black border, an unlit corner, a clipped highlight. Its code (Eq. 14)
// is 0, as is every flat candidate's, so the search matches at cost 0 wherever the area reaches:
// dense estimates that the image does not support.
std::size_t flat_window_estimates(const GreyImage& image, const DepthMap& estimate, int census_window);

// The one-line warning (without "plensim: warning: ") when more than 1 % of the estimates are
// flat-window estimates, else "". `image_name` names the frame ("r.png", "the embedded scene").
std::string flat_window_warning(const std::string& image_name, std::size_t flat, std::size_t estimates, int census_window);

}  // namespace plensim
