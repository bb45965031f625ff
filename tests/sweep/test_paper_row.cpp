// apps/sweep/paper_row.h: one Table 3 row of `plensim paper` from its two runs' report.json,
// including the outcomes a correct model never gives (a depth map unlike the golden model's).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <string>

#include "apps/sweep/paper_row.h"
#include "tests/support/temp_dir.h"

using namespace plensim;

namespace {

// The final design's entry in configs/paper/table3.yaml.
YAML::Node memory_opt_entry() {
    return YAML::Load("{name: Memory_Opt., paper_ms: 27.18, paper_max_latency_clocks: 6.72e6, paper_bram18k: 1797,"
                      " paper_dsp: 272, paper_bpr_percent: 18.45, paper_abs_rel: 0.147, fitted: true}");
}

// The fields of report.json a row takes, with the final design's figures (27.032 ms).
nlohmann::json report(bool golden_equal, std::uint64_t cycles = 5406478) {
    return {{"execution_time_ms", static_cast<double>(cycles) / 200000.0},
            {"execution_cycles", cycles},
            {"hls_estimate_cycles", 6817428},
            {"bram18k", 1647},
            {"dsp48e2", 32},
            {"fps", 36.99},
            {"power", {{"total_w", 7.10}}},
            {"stages", {{"best_match", {{"busy_cycles", 5361903}, {"stall_cycles", 0}}}}},
            {"depth", {{"golden_equal", golden_equal}, {"metrics", {{"bad_pixel_rate_percent", 36.78}, {"abs_rel_error", 1.697}}}}}};
}

nlohmann::json row_of(const nlohmann::json& measured, const nlohmann::json& worst_case) {
    return sweep::paper_row(memory_opt_entry(), "08_memory_opt.yaml", measured, worst_case, "/nonexistent/stderr.txt",
                            "/nonexistent/worst/stderr.txt");
}

}  // namespace

TEST_CASE("paper row: two runs equal to the golden model give the row's figures beside the paper's", "[paper_row]") {
    const nlohmann::json row = row_of(report(true), report(true, 6861343));
    CHECK(row["status"] == "ok");
    CHECK(row["golden_equal"] == true);
    CHECK(row["model_ms"].get<double>() == Approx(27.03239));
    CHECK(row["error_percent"].get<double>() == Approx(-0.54308).epsilon(1e-4));   // (27.03239 - 27.18) / 27.18
    CHECK(row["hls_error_percent"].get<double>() == Approx(1.44982).epsilon(1e-4));   // (6817428 - 6.72e6) / 6.72e6
    CHECK(row["model_worst_case_clocks"] == 6861343);   // the worst-case run's cycles
    CHECK(row["fitted"] == true);
    const std::string line = sweep::paper_row_line(row);
    CHECK(line.find("(calibration row)") != std::string::npos);
    CHECK(line.find("DIFFERS") == std::string::npos);
    CHECK(line.back() == '\n');
    CHECK(sweep::paper_table_exit_status(nlohmann::json::array({row})) == 0);
}

TEST_CASE("paper row: a measured run whose depth map differs from the golden model's keeps its figures, marked golden_mismatch", "[paper_row]") {
    // `plensim run` exits 4 with its report written: the row keeps the figures and says so.
    const nlohmann::json row = row_of(report(false), report(true, 6861343));
    CHECK(row["status"] == "golden_mismatch");
    CHECK(row["golden_equal"] == false);
    CHECK(row["model_ms"].get<double>() == Approx(27.03239));
    const std::string line = sweep::paper_row_line(row);
    CHECK(line.find("DEPTH MAP DIFFERS FROM THE GOLDEN MODEL\n") != std::string::npos);
    CHECK(line.rfind("Memory_Opt.", 0) == 0);
}

TEST_CASE("paper row: a worst-case run whose depth map differs marks the row golden_mismatch too", "[paper_row]") {
    CHECK(row_of(report(true), report(false, 6861343))["status"] == "golden_mismatch");
}

TEST_CASE("paper row: a table with a row unlike the golden model exits 4, one with a failed row 1", "[paper_row]") {
    const nlohmann::json ok = row_of(report(true), report(true)), mismatch = row_of(report(false), report(true)),
                         failed = row_of(nullptr, report(true));
    CHECK(sweep::paper_table_exit_status(nlohmann::json::array({ok, mismatch, ok})) == 4);
    CHECK(sweep::paper_table_exit_status(nlohmann::json::array({mismatch, failed})) == 1);   // a failure outranks a mismatch
    CHECK(sweep::paper_table_exit_status(nlohmann::json::array()) == 0);
}

TEST_CASE("paper row: a run that wrote no report fails the row with the last line of that run's stderr", "[paper_row]") {
    const test::TempDir dir("paper_row_failed", "plensim_paper_row_");
    const std::string measured_err = dir / "stderr.txt", worst_err = dir / "worst_stderr.txt";
    std::ofstream(measured_err) << "plensim: note\nplensim: error: the measured run's error\n";
    std::ofstream(worst_err) << "plensim: error: the worst-case run's error\n";
    const nlohmann::json measured_failed =
        sweep::paper_row(memory_opt_entry(), "08_memory_opt.yaml", nullptr, report(true), measured_err, worst_err);
    CHECK(measured_failed["status"] == "failed");
    CHECK(measured_failed["error"] == "plensim: error: the measured run's error");
    CHECK_FALSE(measured_failed.contains("model_ms"));
    CHECK(sweep::paper_row_line(measured_failed) == "Memory_Opt.          FAILED: plensim: error: the measured run's error\n");
    const nlohmann::json worst_failed =
        sweep::paper_row(memory_opt_entry(), "08_memory_opt.yaml", report(true), nullptr, measured_err, worst_err);
    CHECK(worst_failed["error"] == "(worst case) plensim: error: the worst-case run's error");
}

TEST_CASE("paper row: accuracy a run could not measure (no truth compared) prints as nan", "[paper_row]") {
    nlohmann::json measured = report(true);
    measured["depth"]["metrics"] = nlohmann::json::object();
    const nlohmann::json row = row_of(measured, report(true));
    CHECK(row["model_bpr_percent"].is_null());
    CHECK(sweep::paper_row_line(row).find("18.45 / nan") != std::string::npos);
}
