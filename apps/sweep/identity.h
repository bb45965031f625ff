#pragma once
// What makes two sweep directories the same sweep (docs/sweeps.md "resume", docs/cluster.md):
// resume and merge accept rows only of a sweep with the same identity.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/sweep/spec.h"

namespace plensim::sweep {

// What decides a sweep's rows besides the code (plensim_sources): its points (mode, axes, the
// `set` keys, the base designs by their configuration hashes, includes and platform included),
// the metrics kept, the constraints that judge them, and the frame (`input`, input_identity).
// No paths: shards may run on machines that mount the files elsewhere.
nlohmann::ordered_json sweep_identity(const SweepSpec& spec, std::vector<std::string> base_config_hashes,
                                      const nlohmann::ordered_json& input);

// The frame's part: each file by content (FNV-1a 64 as 16 hex digits; null when not given), the
// Bayer pattern and the sample bits (how the image is read); without an image, the embedded scene's name.
nlohmann::ordered_json input_identity(const std::string& image, const std::string& calib, const std::string& truth,
                                      const std::string& bayer, int sample_bits, const std::string& embedded_scene);

// The parts of two identities that differ, in words ("constraints, input frame (...)"); "" when
// they are the same sweep (or neither records one: directories of builds before identities).
std::string identity_difference(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b);

}  // namespace plensim::sweep
