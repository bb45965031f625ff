#include "apps/sweep/identity.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "kernels/errors.h"

namespace plensim::sweep {

nlohmann::ordered_json sweep_identity(const SweepSpec& spec, std::vector<std::string> base_config_hashes,
                                      const nlohmann::ordered_json& input) {
    nlohmann::ordered_json id;
    id["mode"] = spec.mode == CombineMode::zip ? "zip" : "cartesian";
    id["axes"] = nlohmann::ordered_json::array();
    for (const Axis& a : spec.axes) id["axes"].push_back({{"key", a.key}, {"values", a.values}});
    id["set"] = nlohmann::ordered_json::array();
    for (const auto& [k, v] : spec.fixed) id["set"].push_back(k + "=" + v);
    std::sort(base_config_hashes.begin(), base_config_hashes.end());
    id["base_designs"] = base_config_hashes;
    id["metrics"] = spec.metrics;
    id["constraints"] = nlohmann::ordered_json::array();
    for (const Constraint& c : spec.constraints) id["constraints"].push_back(c.text);
    id["input"] = input;
    return id;
}

nlohmann::ordered_json input_identity(const std::string& image, const std::string& calib, const std::string& truth,
                                      const std::string& bayer, int sample_bits, const std::string& embedded_scene) {
    auto content = [](const std::string& path) -> nlohmann::ordered_json {
        if (path.empty()) return nullptr;
        std::ifstream in(path, std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        return hex16(fnv1a64(text.str()));
    };
    if (image.empty()) return {{"embedded_scene", embedded_scene}, {"truth", content(truth)}};
    nlohmann::ordered_json id = {{"image", content(image)}, {"calib", content(calib)}, {"truth", content(truth)}, {"bayer", bayer}};
    if (sample_bits) id["sample_bits"] = sample_bits;   // absent for 16: identities recorded before it stay equal
    return id;
}

std::string identity_difference(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b) {
    static const std::pair<const char*, const char*> parts[] = {
        {"mode", "combine mode"},
        {"axes", "axes"},
        {"set", "set keys"},
        {"base_designs", "base designs (a design, a file it includes, or the platform)"},
        {"metrics", "metrics"},
        {"constraints", "constraints"},
        {"input", "input frame (image, calibration, truth or Bayer pattern)"},
    };
    if (a.is_null() && b.is_null()) return "";   // both written before identities were recorded
    if (!a.is_object() || !b.is_object()) return "recorded description (one has none)";
    std::vector<const char*> differing;
    for (const auto& [key, words] : parts)
        if (a.value(key, nlohmann::ordered_json()) != b.value(key, nlohmann::ordered_json())) differing.push_back(words);
    return joined(differing);
}

}  // namespace plensim::sweep
