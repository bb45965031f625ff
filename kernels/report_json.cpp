#include "kernels/report_json.h"

#include <cstdio>

#include <algorithm>

#include "kernels/depth.h"

namespace plensim {

nlohmann::json params_to_json(const AlgorithmParams& p) {
    nlohmann::json j = {{"census_window", p.census_window},
                        {"census_neighbourhood", census_neighbourhood_name(p.census_neighbourhood)},
                        {"l_max", p.l_max},
                        {"always_searched_max_distance", p.always_searched_max_distance},
                        {"match_threshold_bits", p.match_threshold_bits},
                        {"use_lens_type_depth_range", p.use_lens_type_depth_range},
                        {"min_virtual_depth", p.min_virtual_depth},
                        {"threads", p.threads}};
    if (p.arithmetic == DepthArithmetic::fixed_point)
        j["arithmetic"] = {{"kind", "fixed_point"},
                           {"integer_bits", p.fixed_point.integer_bits},
                           {"fraction_bits", p.fixed_point.fraction_bits}};
    else
        j["arithmetic"] = {{"kind", "float32"}};
    return j;
}

nlohmann::json geometry_to_json(const MlaGeometry& g, const SearchPlan& plan) {
    return {{"width", g.width},
            {"height", g.height},
            {"lens_diameter_px", g.diameter_px},
            {"lens_border_px", g.lens_border_px},
            {"valid_radius_px", g.valid_radius_px},
            {"lenses", g.lenses.size()},
            {"valid_pixels", g.valid_pixel_count()},
            {"targets", plan.targets.size()},
            {"candidates_per_target", plan.candidates_per_target}};
}

nlohmann::json work_to_json(const Plane<PixelWork>& work) {
    std::size_t searched = 0, targets = 0, present = 0, candidates = 0;
    std::size_t stops[3] = {0, 0, 0};
    std::vector<std::size_t> histogram;
    for (const PixelWork& w : work.data) {
        ++stops[static_cast<int>(w.stop)];
        if (w.stop == StopReason::invalid_pixel) continue;
        ++searched;
        targets += w.targets_visited;
        present += w.targets_present;
        candidates += w.candidates_compared;
        if (histogram.size() <= w.targets_visited) histogram.resize(w.targets_visited + 1u, 0);
        ++histogram[w.targets_visited];
    }
    const double n = std::max<std::size_t>(searched, 1);
    return {{"pixels_searched", searched},
            {"targets_visited_total", targets},
            {"targets_present_total", present},
            {"candidates_compared_total", candidates},
            {"targets_visited_mean", static_cast<double>(targets) / n},
            {"candidates_compared_mean", static_cast<double>(candidates) / n},
            {"targets_visited_histogram", histogram},
            {"stop_reasons",
             {{"invalid_pixel", stops[0]}, {"no_match_at_shorter", stops[1]}, {"all_targets_searched", stops[2]}}}};
}

nlohmann::json metrics_to_json(const DepthMetrics& m, bool have_truth) {
    nlohmann::json j = {{"valid_pixels", m.valid_pixels}, {"area_pixels", m.area_pixels}, {"density", m.density}};
    if (have_truth) {
        j["compared_pixels"] = m.compared_pixels;
        // With no pixel to compare the errors are undefined (null), not a perfect 0 that a sweep
        // would rank first.
        const bool compared = m.compared_pixels > 0;
        auto error = [&](double v) { return compared ? nlohmann::json(v) : nlohmann::json(); };
        j["std_deviation"] = error(m.std_deviation);
        j["bad_pixel_rate_percent"] = error(m.bad_pixel_rate_percent);
        j["bpr_threshold_virtual_depth"] = 1.0;
        j["abs_rel_error"] = error(m.abs_rel_error);
        j["rmse"] = error(m.rmse);
    }
    return j;
}

nlohmann::json object_distance_to_json(const DepthMap& depth, const CameraConstants& camera) {
    std::vector<double> d;
    std::size_t beyond = 0;
    for (float v : depth.data) {
        if (v <= 0.0f) continue;
        // Eq. 9 has a real object only for an image beyond the main lens's focal length (b_m > f_m);
        // otherwise a_m is infinite or negative, which no distance statistic should take in.
        if (main_lens_image_distance_mm(v, camera) <= camera.focal_length_mm) ++beyond;
        else d.push_back(object_distance_mm(v, camera));
    }
    nlohmann::json j = {{"estimates", d.size()}, {"image_within_focal_length", beyond}};
    if (d.empty()) return j;
    std::sort(d.begin(), d.end());
    j["min_mm"] = d.front();
    j["median_mm"] = d[d.size() / 2];
    j["max_mm"] = d.back();
    return j;
}

std::string object_distance_warning(const nlohmann::json& distances, const CameraConstants& camera,
                                   const std::string& camera_source) {
    const auto beyond = distances.value("image_within_focal_length", std::size_t{0});
    if (beyond == 0) return {};
    char text[400];
    std::snprintf(text, sizeof text,
                  "%zu depth estimates put the main lens's image within its focal length (b_Lm + v b_Ls <= f_m = %g mm), "
                  "where Eq. 9 gives no real object distance; they are left out of object_distance (are the camera constants "
                  "this camera's?)",
                  beyond, camera.focal_length_mm);
    return camera_source + ": " + text;
}

}  // namespace plensim
