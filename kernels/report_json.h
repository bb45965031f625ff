#pragma once
// JSON views of the golden model's results, shared by every command's report.
#include <string>

#include <nlohmann/json.hpp>

#include "kernels/best_match.h"
#include "kernels/calibration.h"
#include "kernels/lattice.h"
#include "kernels/metrics.h"
#include "kernels/params.h"

namespace plensim {

nlohmann::json params_to_json(const AlgorithmParams& params);
nlohmann::json geometry_to_json(const MlaGeometry& geometry, const SearchPlan& plan);
// Work counters: totals, means and histograms (targets visited, stop reasons).
nlohmann::json work_to_json(const Plane<PixelWork>& work);
nlohmann::json metrics_to_json(const DepthMetrics& metrics, bool have_truth);
// Eq. 9's object distances of the depth map's estimates: count, min, median, max (mm), and how
// many estimates have no real object (image_within_focal_length).
nlohmann::json object_distance_to_json(const DepthMap& depth, const CameraConstants& camera);
// The one-line warning (without "plensim: warning: ") when some estimates had no real object, else "";
// it begins with `camera_source`, the file the constants came from.
std::string object_distance_warning(const nlohmann::json& distances, const CameraConstants& camera,
                                   const std::string& camera_source);

}  // namespace plensim
