#pragma once
// One Table 3 row of `plensim paper` (apps/paper_command.cpp): its object in paper.json, built from
// the row's entry in table3.yaml and the report.json of its two runs, and its line in paper.txt.
// Pure functions, so that outcomes a correct model never gives (a depth map that differs from the
// golden model's) are tested too (tests/sweep/test_paper_row.cpp).
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace plensim::sweep {

// printf into a string of whatever length the figures take (a 1e300 ms figure prints 300 digits,
// a failed row's error a long path): a fixed buffer would cut the line and its line end.
template <typename... Args>
std::string formatted(const char* format, Args... args) {
    const int length = std::snprintf(nullptr, 0, format, args...);
    if (length <= 0) return {};
    std::string text(static_cast<std::size_t>(length), '\0');
    std::snprintf(text.data(), text.size() + 1, format, args...);
    return text;
}

// The row's object: the paper's figures from `paper` (its table3.yaml entry, checked before any
// row ran), the model's from `measured` and `worst_case` (the two runs' report.json; null for a run
// that wrote none). `status` is "ok"; "golden_mismatch" (`golden_equal` false, the figures kept)
// when either run's depth map or census read-back differed from the golden model's, as `run`'s
// exit 4 says; "failed" with `error`, the last line of the failed run's stderr file, when a
// report is missing (the measured run's first).
nlohmann::json paper_row(const YAML::Node& paper, const std::string& file, const nlohmann::json& measured,
                         const nlohmann::json& worst_case, const std::string& measured_stderr_path,
                         const std::string& worst_case_stderr_path);

// The row's line of paper.txt, with its line end.
std::string paper_row_line(const nlohmann::json& row);

// The table's exit status from its rows: 1 if a row failed, else 4 if a row's depth map differed
// from the golden model's (as `run` exits 4), else 0.
int paper_table_exit_status(const nlohmann::json& rows);

}  // namespace plensim::sweep
