#pragma once
// Sweep files (docs/sweeps.md): a base design, axes over config keys, constraints on the metrics,
// the metrics to keep. Parsing, expansion into points and constraint checks are pure functions
// (no SystemC, no processes) so tests can call them directly.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kernels/fnv1a.h"

namespace plensim::sweep {

enum class CombineMode { cartesian, zip };
// Why two points of a sweep are one: an axis lists a value twice, or zipped axes a combination.
const char* same_point_cause(CombineMode mode);

// One axis: a config key and its values, each a YAML text as given to `--set key=value`.
struct Axis {
    std::string key;
    std::vector<std::string> values;
    int line = 0;  // line of the key in the sweep file
};

enum class CompareOp { lt, le, gt, ge, eq, ne };

// "metric OP number", e.g. "bram18k <= 1824"; metric is a dotted path into report.json.
struct Constraint {
    std::string metric;
    CompareOp op = CompareOp::le;
    double bound = 0.0;
    std::string text;  // as written
    int line = 0;      // its line in the sweep file
    bool holds(double value) const;
};

struct SweepSpec {
    std::string file;       // the sweep file (for messages)
    std::string name;
    std::string base;       // base design, absolute or relative to the sweep file's directory;
                            // empty when the axis `base` gives one design per value
    int base_line = 0;      // line of the key `base` in the sweep file
    CombineMode mode = CombineMode::cartesian;
    std::vector<Axis> axes;
    std::vector<std::pair<std::string, std::string>> fixed;  // `set:` applied to every point
    std::map<std::string, int> key_lines;  // line of each axis key and `set` key in the sweep file
    std::vector<Constraint> constraints;
    std::vector<std::string> metrics;  // always contains execution_time_ms and bram18k
    std::string image, calib, truth;   // optional frame input, relative to the sweep file
    std::map<std::string, int> input_lines;  // line of each `input` key ("image", "calib", ...) in the sweep file
    std::string bayer;                 // input.bayer: the image's Bayer pattern ("" = none)
    int sample_bits = 0;               // input.sample_bits: a 16-bit image's significant bits (0 = 16)
    std::optional<double> timeout_s;
};

struct Point {
    std::size_t index = 0;                                      // position in expansion order
    std::string id;                                             // point_id(assignments)
    std::vector<std::pair<std::string, std::string>> assignments;  // axis key -> value, axis order
};

// The axis whose values are design files (relative to the sweep file like `base:`): each point runs
// its own design, the other axes' keys set on top of it.
inline constexpr const char* kBaseAxis = "base";
// The design a point runs, as the sweep file gives it: its value of the axis `base`, or `base:`.
std::string point_base(const SweepSpec& spec, const Point& p);

// InputError "file:line: message" for malformed files (unknown keys, wrong types, zip of
// unequal lengths, bad ranges or constraints).
SweepSpec parse_sweep_text(const std::string& yaml_text, const std::string& file_name);
SweepSpec parse_sweep_file(const std::string& path);

// A point's error about a key the sweep file sets (the child's "<command line>: key 'K': ..."
// for an axis or `set` key K): located at that key's line of the sweep file instead, since that is
// where the value was written. Any other error is returned unchanged.
std::string locate_key_error(const SweepSpec& spec, const std::string& error);

// Values of a range {from, to, step} (inclusive of `to` within rounding); integers stay integers
// when from, to and step are all integers.
// A step of 0 (from == to) gives the one value.
std::vector<std::string> linear_range(double from, double to, double step, bool integers);
// The same in whole numbers, exactly (a double holds integers only up to 2^53): from `from`
// towards `to` in steps of `step_size`; one value when they are equal.
std::vector<std::string> integer_range(long long from, long long to, unsigned long long step_size);
// `points` geometrically spaced values from `from` to `to` (both > 0); rounded and deduplicated
// when `integers`.
std::vector<std::string> log_range(double from, double to, int points, bool integers);

// Cartesian product (first axis slowest) or zip of the axes, listed whole; ids from point_id().
// The sweep command computes its points by index instead (apps/sweep/points.h, the same points);
// this list is the plain definition the tests hold that against.
std::vector<Point> expand(const SweepSpec& spec);
// Stable id of a point: 16 hex digits of FNV-1a 64 over the assignments sorted by key ("k=v\n").
std::string point_id(const std::vector<std::pair<std::string, std::string>>& assignments);
using plensim::fnv1a64;   // kernels/fnv1a.h

// Shortest text of a double that reads back the same ("0.5", "16", "1e-05").
std::string format_number(double v);

Constraint parse_constraint(const std::string& text, const std::string& file, int line);
// Metric at a dotted path of a report; nullptr when absent.
const nlohmann::json* find_metric(const nlohmann::json& report, const std::string& dotted);
// The dotted paths of `report`'s values that share a word with `metric` (its parts between '.'
// and '_', two letters or more), those sharing the most words first, then the shortest, at most
// `most`: what a misspelt metric was likely meant to be ("bram" -> bram18k, bram18k_available, ...).
std::vector<std::string> metrics_like(const nlohmann::json& report, const std::string& metric, std::size_t most = 4);
// The first constraint a report violates, as an error text; empty when all hold.
std::string violated_constraint(const std::vector<Constraint>& constraints, const nlohmann::json& report);

bool in_shard(std::size_t index, std::pair<int, int> shard);

}  // namespace plensim::sweep
