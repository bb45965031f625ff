#include "apps/sweep/spec.h"

#include <cctype>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "kernels/errors.h"
#include "kernels/image_io.h"
#include "kernels/yaml_file.h"
#include "model/config/config.h"

namespace plensim::sweep {

namespace {

int line_of(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

[[noreturn]] void fail(const std::string& file, const YAML::Node& n, const std::string& msg) {
    throw InputError(located(file, line_of(n), msg));
}

std::string kind_name(const YAML::Node& n) {
    switch (n.Type()) {
        case YAML::NodeType::Map: return "a mapping";
        case YAML::NodeType::Sequence: return "a list";
        case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
        case YAML::NodeType::Null: return "nothing";
        default: return "an undefined value";
    }
}

std::string expect_string(const std::string& file, const YAML::Node& n, const std::string& what) {
    if (!n.IsScalar()) fail(file, n, what + ": expected a string, got " + kind_name(n));
    return n.Scalar();
}

double expect_number(const std::string& file, const YAML::Node& n, const std::string& what) {
    if (n.IsScalar()) {
        const std::string& s = n.Scalar();
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (!s.empty() && end && *end == '\0' && std::isfinite(v)) return v;
    }
    fail(file, n, what + ": expected a number, got " + kind_name(n));
}

bool is_integer_text(const YAML::Node& n) {
    if (!n.IsScalar()) return false;
    const std::string& s = n.Scalar();
    static const std::regex integer("^[-+]?[0-9]+$");
    return std::regex_match(s, integer);
}

bool expect_bool(const std::string& file, const YAML::Node& n, const std::string& what) {
    bool b = false;
    if (n.IsScalar() && YAML::convert<bool>::decode(n, b)) return b;
    fail(file, n, what + ": expected true or false, got " + kind_name(n));
}

// Value text for `--set key=value`: scalars as written, lists and maps as flow YAML.
std::string value_text(const YAML::Node& n) {
    if (n.IsScalar()) return n.Scalar();
    YAML::Emitter e;
    e << YAML::Flow << n;
    return e.c_str();
}

void check_keys(const std::string& file, const YAML::Node& map, const std::string& where,
                std::initializer_list<const char*> allowed) {
    for (auto it = map.begin(); it != map.end(); ++it) {
        const std::string k = it->first.Scalar();
        if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; })) {
            fail(file, it->first, "unknown key '" + (where.empty() ? k : where + "." + k) + "' (expected one of " +
                                      joined(allowed) + ")");
        }
    }
}

// When one key is a section holding the other (plen_module.memory and
// plen_module.memory.max_outstanding), both set one value: points would repeat one design, or one
// would silently override the other. Says so in a phrase naming `key` first.
std::optional<std::string> keys_overlap(const std::string& key, const std::string& other) {
    const auto within = [](const std::string& inner, const std::string& section) {
        return inner.size() > section.size() && inner.compare(0, section.size(), section) == 0 && inner[section.size()] == '.';
    };
    if (within(key, other)) return "'" + key + "' lies inside axis '" + other + "', which sets its whole section";
    if (within(other, key)) return "'" + key + "' is the section of axis '" + other + "', which sets a key inside it";
    return std::nullopt;
}

// |to - from|, exactly: it always fits 64 unsigned bits.
unsigned long long integer_distance(long long from, long long to) {
    const auto u = [](long long x) { return static_cast<unsigned long long>(x); };
    return to >= from ? u(to) - u(from) : u(from) - u(to);
}

// `cartesian`: every value of the axis meets the same values of the others, so two spellings of one
// value are two points of one design; zipped, a repeated value meets another partner and may be meant.
std::vector<std::string> axis_values(const std::string& file, const std::string& key, const YAML::Node& v, bool cartesian) {
    const std::string what = "axis '" + key + "'";
    if (v.IsSequence()) {
        std::vector<std::string> out;
        // Two spellings of one number (16 and 0x10, 1000 and 1e3) would be two points of one design:
        // their ids differ, so the check for a value listed twice cannot see them.
        // Two whole numbers are compared as such: a double would make 2^53 and 2^53 + 1 one number.
        struct Number {
            std::optional<long long> integer;
            double value;
            std::string text;
        };
        std::vector<Number> numbers;
        // YAML's spellings of one boolean (true, True, yes, on) are one value of a boolean key.
        std::optional<std::string> seen_bool[2];
        for (const YAML::Node& e : v) {
            out.push_back(value_text(e));
            // A quoted scalar counts too: its text reaches `run --set` without the quotes.
            if (!e.IsScalar() || !cartesian) continue;
            if (bool b = false; YAML::convert<bool>::decode(e, b)) {
                std::optional<std::string>& seen = seen_bool[b ? 1 : 0];
                if (seen && *seen != e.Scalar())
                    fail(file, e, what + ": '" + *seen + "' and '" + e.Scalar() + "' are one boolean to YAML (the same point twice)");
                seen = e.Scalar();
                continue;
            }
            long long integer = 0;
            double number = 0;
            const bool is_integer = YAML::convert<long long>::decode(e, integer);
            const bool is_number = is_integer ? (number = static_cast<double>(integer), true) : YAML::convert<double>::decode(e, number);
            if (!is_number || !std::isfinite(number)) continue;
            for (const Number& seen : numbers) {
                const bool same = seen.integer && is_integer ? *seen.integer == integer : seen.value == number;
                if (same && seen.text != e.Scalar())
                    fail(file, e, what + ": '" + seen.text + "' and '" + e.Scalar() + "' are one number (the same point twice)");
            }
            numbers.push_back({is_integer ? std::optional<long long>(integer) : std::nullopt, number, e.Scalar()});
        }
        if (out.empty()) fail(file, v, what + ": empty list of values");
        return out;
    }
    if (v.IsScalar()) return {v.Scalar()};
    if (!v.IsMap()) fail(file, v, what + ": expected a list of values or a range {from, to, step}, got " + kind_name(v));
    check_keys(file, v, key, {"from", "to", "step", "points", "log"});
    if (!v["from"]) fail(file, v, what + ": range needs 'from'");
    if (!v["to"]) fail(file, v, what + ": range needs 'to'");
    const double from = expect_number(file, v["from"], what + " from");
    const double to = expect_number(file, v["to"], what + " to");
    const bool log = v["log"] ? expect_bool(file, v["log"], what + " log") : false;
    const bool int_ends = is_integer_text(v["from"]) && is_integer_text(v["to"]);
    // Whole-number ends read as such (beyond 2^53 a double would round them); nothing when they
    // do not fit a long long, whose ranges then run in doubles.
    long long from_i = 0, to_i = 0;
    const bool exact_ends = int_ends && YAML::convert<long long>::decode(v["from"], from_i) &&
                            YAML::convert<long long>::decode(v["to"], to_i);
    if (log) {
        if (!v["points"]) fail(file, v, what + ": a log range needs 'points'");
        if (v["step"]) fail(file, v["step"], what + ": a log range takes 'points', not 'step'");
        const double p = expect_number(file, v["points"], what + " points");
        if (p < 2 || p != std::floor(p) || p > 100000) fail(file, v["points"], what + ": points must be an integer from 2 to 100000");
        if (from <= 0 || to <= 0) fail(file, v, what + ": a log range needs from > 0 and to > 0");
        return log_range(from, to, static_cast<int>(p), int_ends);
    }
    if (v["points"] && v["step"]) fail(file, v["points"], what + ": give either 'step' or 'points', not both");
    if (v["points"]) {
        const double p = expect_number(file, v["points"], what + " points");
        if (p < 2 || p != std::floor(p) || p > 100000) fail(file, v["points"], what + ": points must be an integer from 2 to 100000");
        const int n = static_cast<int>(p);
        const unsigned long long distance = integer_distance(from_i, to_i), intervals = static_cast<unsigned long long>(n - 1);
        if (exact_ends && distance % intervals == 0) return integer_range(from_i, to_i, distance / intervals);
        const double step = (to - from) / (n - 1);
        if (step == 0 && from != to) fail(file, v["points"], what + ": from and to are too close to tell " + std::to_string(n) + " points apart");
        std::vector<std::string> values = linear_range(from, to, step, int_ends && !exact_ends && step == std::floor(step));
        if (exact_ends) {   // a step that is no whole number: decimal values between, the ends as written
            values.front() = std::to_string(from_i);
            values.back() = std::to_string(to_i);
        }
        return values;
    }
    if (!v["step"]) fail(file, v, what + ": range needs 'step' (or 'points', 'log: true')");
    const double step = expect_number(file, v["step"], what + " step");
    long long step_i = 0;
    if (exact_ends && is_integer_text(v["step"]) && YAML::convert<long long>::decode(v["step"], step_i)) {
        // Judged in whole numbers: beyond 2^53 the doubles see from and to as one number.
        if (step_i == 0 || (to_i != from_i && (to_i > from_i) != (step_i > 0)))
            fail(file, v["step"], what + ": step " + std::to_string(step_i) + " does not lead from " + std::to_string(from_i) + " to " +
                                      std::to_string(to_i));
        const unsigned long long step_size = step_i > 0 ? static_cast<unsigned long long>(step_i) : 0ULL - static_cast<unsigned long long>(step_i);
        if (integer_distance(from_i, to_i) / step_size >= 1000000) fail(file, v["step"], what + ": more than 10^6 values");
        return integer_range(from_i, to_i, step_size);
    }
    if (step == 0 || (to - from) / step < 0) fail(file, v["step"], what + ": step " + format_number(step) +
                                                                        " does not lead from " + format_number(from) +
                                                                        " to " + format_number(to));
    if ((to - from) / step >= 1e6) fail(file, v["step"], what + ": more than 10^6 values");   // values = intervals + 1
    return linear_range(from, to, step, int_ends && is_integer_text(v["step"]));
}

}  // namespace

std::string format_number(double v) {
    if (v == 0) return "0";
    // Round away accumulated binary error (0.30000000000000004), then the shortest exact text.
    char tmp[64];
    std::snprintf(tmp, sizeof tmp, "%.12g", v);
    const double r = std::strtod(tmp, nullptr);
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, r);
    return std::string(buf, res.ptr);
}

std::vector<std::string> linear_range(double from, double to, double step, bool integers) {
    std::vector<std::string> out;
    if (from == to || step == 0)   // one value (a step of 0 leads nowhere else; the count below would be NaN)
        return {integers ? std::to_string(static_cast<long long>(std::llround(from))) : format_number(from)};
    const double n = std::floor((to - from) / step + 1e-9);
    for (long long i = 0; i <= static_cast<long long>(n); ++i) {
        const double v = from + static_cast<double>(i) * step;
        out.push_back(integers ? std::to_string(static_cast<long long>(std::llround(v))) : format_number(v));
    }
    return out;
}

std::vector<std::string> integer_range(long long from, long long to, unsigned long long step_size) {
    if (from == to || step_size == 0) return {std::to_string(from)};
    // In unsigned 64-bit arithmetic, which wraps: every value lies between from and to, so each
    // one is exact once cast back.
    const auto u = [](long long x) { return static_cast<unsigned long long>(x); };
    const unsigned long long count = integer_distance(from, to) / step_size;
    std::vector<std::string> out;
    for (unsigned long long i = 0; i <= count; ++i)
        out.push_back(std::to_string(static_cast<long long>(to > from ? u(from) + i * step_size : u(from) - i * step_size)));
    return out;
}

std::vector<std::string> log_range(double from, double to, int points, bool integers) {
    std::vector<std::string> out;
    const double ratio = std::log(to / from);
    for (int i = 0; i < points; ++i) {
        double v = from * std::exp(ratio * i / (points - 1));
        if (i == 0) v = from;
        if (i == points - 1) v = to;
        const std::string s = integers ? std::to_string(static_cast<long long>(std::llround(v))) : format_number(v);
        if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
    }
    return out;
}

const char* same_point_cause(CombineMode mode) {
    return mode == CombineMode::zip ? "the zipped axes list one combination of values twice" : "an axis lists a value twice";
}

std::string point_base(const SweepSpec& spec, const Point& p) {
    for (const auto& [k, v] : p.assignments)
        if (k == kBaseAxis) return v;
    return spec.base;
}

namespace {
// The sweep file's line of a key, or of the axis or `set` section that holds it
// (plen_module.memory: [{...}]); 0 when the sweep file does not set it.
int sweep_line_of(const SweepSpec& spec, std::string key) {
    for (;;) {
        if (const auto line = spec.key_lines.find(key); line != spec.key_lines.end()) return line->second;
        const std::size_t dot = key.rfind('.');
        if (dot == std::string::npos) return 0;
        key.resize(dot);
    }
}

bool is_key_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; }
}  // namespace

std::string locate_key_error(const SweepSpec& spec, const std::string& error) {
    const std::string origin = config::kCommandLineOrigin;
    std::string located_error = error;
    // "<command line>: key 'k': ..." (a value) or "<command line>: unknown key 'k' ..." (a name).
    if (const std::size_t at = located_error.find(origin + ": "); at != std::string::npos) {
        for (const char* lead : {": key '", ": unknown key '"}) {
            if (located_error.compare(at + origin.size(), std::string(lead).size(), lead) != 0) continue;
            const std::size_t key_begin = at + origin.size() + std::string(lead).size();
            const std::size_t key_end = located_error.find('\'', key_begin);
            if (key_end == std::string::npos) break;
            if (const int line = sweep_line_of(spec, located_error.substr(key_begin, key_end - key_begin)); line > 0)
                located_error.replace(at, origin.size(), spec.file + ":" + std::to_string(line));
            break;
        }
    }
    // "... (k at <command line>)": a key the message names as the other side of a rule.
    const std::string named = " at " + origin;
    for (std::size_t at = located_error.find(named); at != std::string::npos; at = located_error.find(named, at + 1)) {
        std::size_t key_begin = at;
        while (key_begin > 0 && is_key_char(located_error[key_begin - 1])) --key_begin;
        const int line = key_begin < at ? sweep_line_of(spec, located_error.substr(key_begin, at - key_begin)) : 0;
        if (line > 0) located_error.replace(at + 4, origin.size(), spec.file + ":" + std::to_string(line));
    }
    return located_error;
}

std::string point_id(const std::vector<std::pair<std::string, std::string>>& assignments) {
    auto sorted = assignments;
    std::sort(sorted.begin(), sorted.end());
    std::string text;
    for (const auto& [k, v] : sorted) text += k + "=" + v + "\n";
    return hex16(fnv1a64(text));
}

bool Constraint::holds(double v) const {
    switch (op) {
        case CompareOp::lt: return v < bound;
        case CompareOp::le: return v <= bound;
        case CompareOp::gt: return v > bound;
        case CompareOp::ge: return v >= bound;
        case CompareOp::eq: return v == bound;
        case CompareOp::ne: return v != bound;
    }
    return false;
}

Constraint parse_constraint(const std::string& text, const std::string& file, int line) {
    static const std::regex re(R"(^\s*([A-Za-z_][A-Za-z0-9_.]*)\s*(<=|>=|==|!=|<|>)\s*(\S+)\s*$)");
    std::smatch m;
    if (!std::regex_match(text, m, re))
        throw InputError(located(file, line, "constraint '" + text + "': expected 'metric OP number', e.g. 'bram18k <= 1824'"));
    Constraint c;
    c.metric = m[1];
    c.text = text;
    c.line = line;
    const std::string op = m[2];
    c.op = op == "<" ? CompareOp::lt : op == "<=" ? CompareOp::le : op == ">" ? CompareOp::gt
         : op == ">=" ? CompareOp::ge : op == "==" ? CompareOp::eq : CompareOp::ne;
    const std::string num = m[3];
    char* end = nullptr;
    c.bound = std::strtod(num.c_str(), &end);
    if (!end || *end != '\0' || !std::isfinite(c.bound))
        throw InputError(located(file, line, "constraint '" + text + "': '" + num + "' is not a number"));
    return c;
}

const nlohmann::json* find_metric(const nlohmann::json& report, const std::string& dotted) {
    const nlohmann::json* cur = &report;
    std::size_t pos = 0;
    while (true) {
        const std::size_t dot = dotted.find('.', pos);
        const std::string part = dotted.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
        if (!cur->is_object()) return nullptr;
        auto it = cur->find(part);
        if (it == cur->end()) return nullptr;
        cur = &*it;
        if (dot == std::string::npos) return cur;
        pos = dot + 1;
    }
}

namespace {
void collect_value_paths(const nlohmann::json& node, const std::string& path, std::vector<std::string>& out) {
    if (node.is_object()) {
        for (const auto& [key, value] : node.items()) collect_value_paths(value, path.empty() ? key : path + "." + key, out);
    } else if (node.is_primitive()) {   // a number, a boolean, a string
        out.push_back(path);
    }
}

std::vector<std::string> words_of(const std::string& text) {
    std::vector<std::string> words;
    std::string word;
    for (const char c : text + ".") {
        if (c == '.' || c == '_') {
            if (word.size() >= 2) words.push_back(word);
            word.clear();
        } else {
            word += c;
        }
    }
    return words;
}
}  // namespace

std::vector<std::string> metrics_like(const nlohmann::json& report, const std::string& metric, std::size_t most) {
    std::vector<std::string> paths;
    collect_value_paths(report, "", paths);
    const std::vector<std::string> words = words_of(metric);
    // The most words in common first (stages.best_match.achieved_ii for stages.best_match.achieved_iii),
    // then the shortest.
    std::vector<std::pair<std::size_t, std::string>> scored;
    for (const std::string& p : paths) {
        std::size_t shared = 0;
        for (const std::string& w : words) shared += p.find(w) != std::string::npos;
        if (shared > 0) scored.emplace_back(shared, p);
    }
    std::stable_sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) {
        return a.first != b.first ? a.first > b.first : a.second.size() < b.second.size();
    });
    std::vector<std::string> like;
    for (std::size_t i = 0; i < scored.size() && i < most; ++i) like.push_back(scored[i].second);
    return like;
}

std::string violated_constraint(const std::vector<Constraint>& constraints, const nlohmann::json& report) {
    for (const Constraint& c : constraints) {
        const nlohmann::json* v = find_metric(report, c.metric);
        if (!v || !(v->is_number() || v->is_boolean()))
            return "constraint '" + c.text + "': metric '" + c.metric + "' is not a number in report.json";
        const double x = v->is_boolean() ? (v->get<bool>() ? 1.0 : 0.0) : v->get<double>();
        if (!c.holds(x)) return "violates '" + c.text + "' (" + c.metric + " = " + format_number(x) + ")";
    }
    return {};
}

// A config key an axis or `set` assigns: dotted names of letters, digits and '_' (an empty key or
// one holding '=' would reach `run --set` as another assignment than the file says).
static std::string config_key(const std::string& file, const YAML::Node& node, const char* what) {
    const std::string key = expect_string(file, node, what);
    bool ok = !key.empty() && key.front() != '.' && key.back() != '.' && key.find("..") == std::string::npos;
    for (const char c : key) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.');
    if (!ok) fail(file, node, std::string(what) + " '" + key + "': expected a config key such as plen_module.memory.max_burst_beats");
    return key;
}

SweepSpec parse_sweep_text(const std::string& text, const std::string& file) {
    // Strict as a design file: one document, no key twice, UTF-8 text.
    const YAML::Node root = load_yaml_text(text, file, "sweep file");
    if (!root.IsMap()) throw InputError(located(file, line_of(root), "expected a mapping with 'base' and 'axes'"));
    check_keys(file, root, "",
               {"name", "description", "base", "mode", "axes", "set", "constraints", "metrics", "input", "timeout_s"});
    SweepSpec s;
    s.file = file;
    s.name = root["name"] ? expect_string(file, root["name"], "name")
                          : std::filesystem::path(file).stem().string();
    if (root["description"]) (void)expect_string(file, root["description"], "description");
    if (root["mode"]) {
        const std::string m = expect_string(file, root["mode"], "mode");
        if (m == "cartesian") s.mode = CombineMode::cartesian;
        else if (m == "zip") s.mode = CombineMode::zip;
        else fail(file, root["mode"], "mode: expected 'cartesian' or 'zip', got '" + m + "'");
    }
    if (!root["axes"]) throw InputError(located(file, 1, "missing key 'axes'"));
    const YAML::Node axes = root["axes"];
    if (!axes.IsMap() || axes.size() == 0)
        fail(file, axes, "axes: expected a mapping of config keys to values, got " +
                             (axes.IsMap() ? std::string("an empty mapping") : kind_name(axes)));
    std::set<std::string> seen;
    for (auto it = axes.begin(); it != axes.end(); ++it) {
        Axis a;
        a.key = config_key(file, it->first, "axis key");
        a.line = line_of(it->first);
        if (!seen.insert(a.key).second) fail(file, it->first, "axis '" + a.key + "' appears twice");
        for (const Axis& other : s.axes)
            if (const std::optional<std::string> why = keys_overlap(a.key, other.key)) fail(file, it->first, "axis " + *why);
        a.values = axis_values(file, a.key, it->second, s.mode == CombineMode::cartesian);
        s.key_lines[a.key] = a.line;
        s.axes.push_back(std::move(a));
    }
    if (seen.count(kBaseAxis)) {
        if (root["base"]) fail(file, root["base"], "'base' is both a key and an axis; keep one of them");
        const Axis& designs = *std::find_if(s.axes.begin(), s.axes.end(), [](const Axis& a) { return a.key == kBaseAxis; });
        // Two names of one file (a relative and an absolute path, "./d.yaml") would be two points of one design.
        std::map<std::filesystem::path, std::string> named;
        const std::filesystem::path sweep_dir = std::filesystem::path(file).parent_path();
        for (const std::string& v : designs.values) {
            if (v.empty() || v.front() == '[' || v.front() == '{')
                throw InputError(located(file, designs.line, "axis 'base': expected design file names, got '" + v + "'"));
            if (s.mode != CombineMode::cartesian) continue;   // zipped, a design may be listed again with other partners
            std::error_code absolute_error, canonical_error;
            const std::filesystem::path absolute = std::filesystem::absolute(sweep_dir / v, absolute_error);
            std::filesystem::path at = absolute_error ? std::filesystem::path() : std::filesystem::weakly_canonical(absolute, canonical_error);
            if (absolute_error || canonical_error) at = (sweep_dir / v).lexically_normal();
            if (const auto [it, added] = named.emplace(at, v); !added)
                throw InputError(located(file, designs.line, "axis 'base': '" + it->second + "' and '" + v +
                                                                 "' name one design file (the same points twice)"));
        }
    } else {
        if (!root["base"])
            throw InputError(located(file, 1, "missing key 'base' (the base design file, or an axis 'base' of design files)"));
        s.base = expect_string(file, root["base"], "base");
        s.base_line = line_of(root["base"]);
    }
    if (s.mode == CombineMode::zip)
        for (const Axis& a : s.axes)
            if (a.values.size() != s.axes.front().values.size())
                throw InputError(located(file, a.line, "mode zip: axis '" + a.key + "' has " +
                                                           std::to_string(a.values.size()) + " values, axis '" +
                                                           s.axes.front().key + "' has " +
                                                           std::to_string(s.axes.front().values.size()) +
                                                           " (zipped axes need equal lengths)"));
    if (const YAML::Node set = root["set"]) {
        if (!set.IsMap()) fail(file, set, "set: expected a mapping of config keys to values, got " + kind_name(set));
        for (auto it = set.begin(); it != set.end(); ++it) {
            const std::string k = config_key(file, it->first, "set key");
            if (seen.count(k)) fail(file, it->first, "key '" + k + "' is both in 'set' and an axis");
            for (const Axis& axis : s.axes)
                if (const std::optional<std::string> why = keys_overlap(k, axis.key)) fail(file, it->first, "'set' key " + *why);
            s.fixed.emplace_back(k, value_text(it->second));
            s.key_lines[k] = line_of(it->first);
        }
    }
    if (const YAML::Node cs = root["constraints"]) {
        if (!cs.IsSequence()) fail(file, cs, "constraints: expected a list like ['bram18k <= 1824'], got " + kind_name(cs));
        for (const YAML::Node& c : cs)
            s.constraints.push_back(parse_constraint(expect_string(file, c, "constraint"), file, line_of(c)));
    }
    std::vector<std::string> metrics;
    if (const YAML::Node ms = root["metrics"]) {
        if (!ms.IsSequence()) fail(file, ms, "metrics: expected a list of dotted report.json paths, got " + kind_name(ms));
        for (const YAML::Node& m : ms) {
            const std::string name = expect_string(file, m, "metric");
            static const std::regex re(R"(^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_0-9]+)*$)");
            if (!std::regex_match(name, re)) fail(file, m, "metric '" + name + "': expected a dotted path like 'stages.best_match.busy_cycles'");
            metrics.push_back(name);
        }
    } else {
        metrics = {"execution_time_ms", "execution_cycles", "fps", "bram18k", "dsp48e2"};
    }
    auto add_metric = [&](const std::string& m) {
        if (std::find(s.metrics.begin(), s.metrics.end(), m) == s.metrics.end()) s.metrics.push_back(m);
    };
    add_metric("execution_time_ms");
    add_metric("bram18k");
    for (const std::string& m : metrics) add_metric(m);
    for (const Constraint& c : s.constraints) add_metric(c.metric);
    if (const YAML::Node in = root["input"]) {
        if (!in.IsMap())
            fail(file, in, "input: expected a mapping {image, calib, truth, bayer, sample_bits}, got " + kind_name(in));
        check_keys(file, in, "input", {"image", "calib", "truth", "bayer", "sample_bits"});
        for (auto it = in.begin(); it != in.end(); ++it) s.input_lines[it->first.Scalar()] = line_of(it->first);
        if (in["sample_bits"]) {
            const double bits = expect_number(file, in["sample_bits"], "input.sample_bits");
            if (bits < 9 || bits > 16 || bits != std::floor(bits))
                fail(file, in["sample_bits"], "input.sample_bits: expected an integer from 9 to 16");
            s.sample_bits = static_cast<int>(bits);
        }
        if (in["image"]) s.image = expect_string(file, in["image"], "input.image");
        if (in["calib"]) s.calib = expect_string(file, in["calib"], "input.calib");
        if (in["truth"]) s.truth = expect_string(file, in["truth"], "input.truth");
        if (in["bayer"]) {
            s.bayer = expect_string(file, in["bayer"], "input.bayer");
            try {
                (void)bayer_pattern_from(s.bayer);
            } catch (const InputError& e) {
                fail(file, in["bayer"], std::string("input.bayer: ") + e.what());
            }
        }
    }
    if (root["timeout_s"]) {
        const double t = expect_number(file, root["timeout_s"], "timeout_s");
        if (t <= 0) fail(file, root["timeout_s"], "timeout_s: expected a number > 0");
        s.timeout_s = t;
    }
    return s;
}

SweepSpec parse_sweep_file(const std::string& path) {
    // checked before opening: a FIFO would block, a directory read as empty, a disk image fill memory
    return parse_sweep_text(read_text_input(path, "sweep file"), path);
}

std::vector<Point> expand(const SweepSpec& spec) {
    std::vector<Point> points;
    if (spec.axes.empty()) return points;
    double total = 1;
    for (const Axis& a : spec.axes) total *= spec.mode == CombineMode::zip ? 1.0 : static_cast<double>(a.values.size());
    if (total > 1e7) throw InputError(located(spec.file, spec.axes.front().line, "more than 10^7 points; split the sweep"));
    if (spec.mode == CombineMode::zip) {
        const std::size_t n = spec.axes.front().values.size();
        for (std::size_t i = 0; i < n; ++i) {
            Point p;
            p.index = i;
            for (const Axis& a : spec.axes) p.assignments.emplace_back(a.key, a.values.at(i));
            points.push_back(std::move(p));
        }
    } else {
        std::vector<std::size_t> idx(spec.axes.size(), 0);
        while (true) {
            Point p;
            p.index = points.size();
            for (std::size_t a = 0; a < spec.axes.size(); ++a)
                p.assignments.emplace_back(spec.axes[a].key, spec.axes[a].values[idx[a]]);
            points.push_back(std::move(p));
            std::size_t a = spec.axes.size();
            bool carry = true;
            while (carry && a > 0) {
                --a;
                if (++idx[a] < spec.axes[a].values.size()) carry = false;
                else idx[a] = 0;
            }
            if (carry) break;
        }
    }
    // Two points with one set of assignments would be one result under two indices (and a merge
    // could never be complete), so a value listed twice is an error.
    std::map<std::string, std::size_t> first_index_of;
    for (Point& p : points) {
        p.id = point_id(p.assignments);
        const auto [it, fresh] = first_index_of.emplace(p.id, p.index);
        if (!fresh) {
            std::string what;
            for (const auto& [k, v] : p.assignments) what += (what.empty() ? "" : ", ") + k + "=" + v;
            throw InputError(located(spec.file, spec.axes.front().line,
                                     "points " + std::to_string(it->second) + " and " + std::to_string(p.index) +
                                         " are the same point (" + what + "): " + same_point_cause(spec.mode)));
        }
    }
    return points;
}

bool in_shard(std::size_t index, std::pair<int, int> shard) {
    return index % static_cast<std::size_t>(shard.second) == static_cast<std::size_t>(shard.first);
}

}  // namespace plensim::sweep
