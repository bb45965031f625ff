#include "apps/sweep/paper_row.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "apps/sweep/runner.h"

namespace plensim::sweep {
namespace {

double percent_error(double model, double paper) { return paper != 0 ? 100.0 * (model - paper) / paper : 0.0; }

double number_or_nan(const nlohmann::json& v) { return v.is_number() ? v.get<double>() : std::nan(""); }

}  // namespace

nlohmann::json paper_row(const YAML::Node& paper, const std::string& file, const nlohmann::json& measured,
                         const nlohmann::json& worst_case, const std::string& measured_stderr_path,
                         const std::string& worst_case_stderr_path) {
    const YAML::Node& p = paper;
    const nlohmann::json &rep = measured, &worst = worst_case;
    nlohmann::json j = {{"name", p["name"].as<std::string>()},
                        {"file", file},
                        {"paper_ms", p["paper_ms"].as<double>()},
                        {"paper_max_latency_clocks", p["paper_max_latency_clocks"].as<double>()},
                        {"paper_bram18k", p["paper_bram18k"].as<int>()},
                        {"paper_dsp", p["paper_dsp"].as<int>()},
                        {"paper_bpr_percent", p["paper_bpr_percent"].as<double>()},
                        {"paper_abs_rel", p["paper_abs_rel"].as<double>()},
                        {"fitted", p["fitted"].as<bool>()}};
    // A row is its two runs: its worst-case bound belongs to its figures.
    if (rep.is_null() || worst.is_null()) {
        j["status"] = "failed";
        j["error"] = rep.is_null() ? last_line(measured_stderr_path) : "(worst case) " + last_line(worst_case_stderr_path);
        return j;
    }
    // A run that exited 4 has its figures, but its depth map (or a census word read back) differs
    // from the golden model's: the row says so.
    const bool golden_equal = rep["depth"].value("golden_equal", false) && worst["depth"].value("golden_equal", false);
    j["status"] = golden_equal ? "ok" : "golden_mismatch";
    j["golden_equal"] = golden_equal;
    j["model_ms"] = rep["execution_time_ms"];
    j["error_percent"] = percent_error(rep["execution_time_ms"].get<double>(), j["paper_ms"].get<double>());
    j["model_hls_estimate_clocks"] = rep["hls_estimate_cycles"];
    j["hls_error_percent"] = percent_error(rep["hls_estimate_cycles"].get<double>(), j["paper_max_latency_clocks"].get<double>());
    j["model_worst_case_clocks"] = worst["execution_cycles"];
    j["model_bram18k"] = rep["bram18k"];
    j["model_dsp"] = rep["dsp48e2"];
    // null where the run compared no pixel with the truth (printed as nan)
    j["model_bpr_percent"] = rep["depth"]["metrics"].value("bad_pixel_rate_percent", nlohmann::json());
    j["model_abs_rel"] = rep["depth"]["metrics"].value("abs_rel_error", nlohmann::json());
    j["model_power_w"] = rep["power"]["total_w"];
    j["model_fps"] = rep["fps"];
    // The measured time split as the HLS-vs-measured gap needs it: the best-match stage's
    // scheduled cycles, and its stalls on m_axi data later than scheduled (back-pressure is apart).
    const nlohmann::json& bm = rep["stages"]["best_match"];
    j["model_best_match_busy_cycles"] = bm["busy_cycles"];
    j["model_best_match_stall_cycles"] = bm["stall_cycles"];
    j["model_best_match_stall_percent"] = 100.0 * bm["stall_cycles"].get<double>() / std::max(1.0, rep["execution_cycles"].get<double>());
    return j;
}

std::string paper_row_line(const nlohmann::json& j) {
    if (!j.contains("model_ms"))
        return formatted("%-20s FAILED: %s\n", j["name"].get<std::string>().c_str(), j["error"].get<std::string>().c_str());
    std::string line = formatted(
        "%-20s %10.2f %10.2f %8.1f %14.3g %14.3g %6.1f %15s %6d / %-6lld %8d / %-6d %8.2f / %-6.2f %10.3f / %.3f%s\n",
        j["name"].get<std::string>().c_str(), j["paper_ms"].get<double>(), j["model_ms"].get<double>(),
        j["error_percent"].get<double>(), j["paper_max_latency_clocks"].get<double>(),
        j["model_hls_estimate_clocks"].get<double>(), j["hls_error_percent"].get<double>(),
        std::to_string(j["model_worst_case_clocks"].get<long long>()).c_str(), j["paper_bram18k"].get<int>(),
        static_cast<long long>(j["model_bram18k"].get<std::int64_t>()), j["paper_dsp"].get<int>(), j["model_dsp"].get<int>(),
        j["paper_bpr_percent"].get<double>(), number_or_nan(j["model_bpr_percent"]), j["paper_abs_rel"].get<double>(),
        number_or_nan(j["model_abs_rel"]), j["fitted"].get<bool>() ? "  (calibration row)" : "");
    if (!j["golden_equal"].get<bool>()) line.insert(line.size() - 1, "  DEPTH MAP DIFFERS FROM THE GOLDEN MODEL");
    return line;
}

int paper_table_exit_status(const nlohmann::json& rows) {
    const auto any = [&](const char* status) {
        return std::any_of(rows.begin(), rows.end(), [&](const nlohmann::json& row) { return row["status"] == status; });
    };
    if (any("failed")) return 1;
    return any("golden_mismatch") ? 4 : 0;
}

}  // namespace plensim::sweep
