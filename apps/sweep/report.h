#pragma once
// DIR/report.html (self-contained: inline CSS/JS/SVG, no network), DIR/pareto.svg and
// DIR/axis_<key>.svg from the rows of a sweep.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apps/sweep/results.h"

namespace plensim::sweep {

struct AxisInfo {
    std::string key;
    std::vector<std::string> values;  // in sweep order
};

// Indices of the rows on the Pareto front of (execution_time_ms, bram18k), both minimised,
// among rows with status "ok"; sorted by bram18k.
std::vector<std::size_t> pareto_front(const std::vector<Row>& rows);

// The answer a sweep is usually run for: the fastest row with status "ok" (within every
// constraint), ties to fewer BRAM_18K, then to the earlier point; nullopt when none ran ok.
std::optional<std::size_t> fastest_ok_point(const std::vector<Row>& rows);
// One line naming it with its axis values, time and BRAM_18K, e.g. "fastest within the
// constraints: point 3 (a=16, b=92): 21.409 ms, 1639 BRAM_18K".
std::string fastest_summary(const std::vector<AxisInfo>& axes, const std::vector<Row>& rows);

std::string pareto_svg(const std::vector<Row>& rows);
std::string axis_svg(const AxisInfo& axis, const std::vector<Row>& rows);
std::string report_html(const std::string& title, const std::vector<std::string>& columns,
                        const std::vector<AxisInfo>& axes, const std::vector<Row>& rows);
// The report's files under `dir` with their text: report.html, pareto.svg and axis_<key>.svg.
std::vector<std::pair<std::string, std::string>> report_files(const std::string& dir, const std::string& title,
                                                              const std::vector<std::string>& columns, const std::vector<AxisInfo>& axes,
                                                              const std::vector<Row>& rows);
// Writes report_files into `dir`, each atomically.
void write_report(const std::string& dir, const std::string& title, const std::vector<std::string>& columns,
                  const std::vector<AxisInfo>& axes, const std::vector<Row>& rows);

}  // namespace plensim::sweep
