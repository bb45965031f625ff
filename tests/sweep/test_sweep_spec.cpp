// Sweep files as pure functions: expansion (cartesian, zip, ranges, log-ranges), point ids,
// constraints, shards, CSV/JSONL helpers, Pareto front, and errors with file and line.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <unistd.h>

#include "apps/sweep/report.h"
#include "apps/sweep/results.h"
#include "apps/sweep/points.h"
#include "apps/sweep/spec.h"
#include "tests/support/temp_dir.h"
#include "kernels/errors.h"

using namespace plensim;
using namespace plensim::sweep;

namespace {

std::string error_of(const std::string& yaml, const std::string& file = "s.yaml") {
    try {
        (void)parse_sweep_text(yaml, file);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("sweep: cartesian product, first axis slowest", "[sweep]") {
    const SweepSpec s = parse_sweep_text("base: d.yaml\naxes:\n  a.x: [1, 2]\n  b.y: [p, q, r]\n", "s.yaml");
    const std::vector<Point> pts = expand(s);
    REQUIRE(pts.size() == 6);
    CHECK(pts[0].assignments == std::vector<std::pair<std::string, std::string>>{{"a.x", "1"}, {"b.y", "p"}});
    CHECK(pts[1].assignments[1].second == "q");
    CHECK(pts[3].assignments == std::vector<std::pair<std::string, std::string>>{{"a.x", "2"}, {"b.y", "p"}});
    for (std::size_t i = 0; i < pts.size(); ++i) CHECK(pts[i].index == i);
}

TEST_CASE("sweep: zip pairs the axes value by value", "[sweep]") {
    const SweepSpec s =
        parse_sweep_text("base: d.yaml\nmode: zip\naxes:\n  a.x: [1, 2, 3]\n  b.y: [4, 5, 6]\n", "s.yaml");
    const std::vector<Point> pts = expand(s);
    REQUIRE(pts.size() == 3);
    CHECK(pts[2].assignments == std::vector<std::pair<std::string, std::string>>{{"a.x", "3"}, {"b.y", "6"}});
}

TEST_CASE("sweep: linear ranges include the end, integers stay integers", "[sweep]") {
    const SweepSpec s = parse_sweep_text(
        "base: d.yaml\naxes:\n  a: {from: 4, to: 16, step: 4}\n  b: {from: 0.1, to: 0.3, step: 0.1}\n"
        "  c: {from: 10, to: 0, step: -5}\n  d: {from: 0, to: 1, points: 3}\n",
        "s.yaml");
    CHECK(s.axes[0].values == std::vector<std::string>{"4", "8", "12", "16"});
    CHECK(s.axes[1].values == std::vector<std::string>{"0.1", "0.2", "0.3"});
    CHECK(s.axes[2].values == std::vector<std::string>{"10", "5", "0"});
    CHECK(s.axes[3].values == std::vector<std::string>{"0", "0.5", "1"});
}

TEST_CASE("sweep: a linear range whose ends are equal is its one value, as a log range's is", "[sweep]") {
    // {from: 1, to: 1, points: 3} once gave no value (a step of 0: (to - from) / step is NaN) and a
    // sweep of 0 points that exited 0.
    const SweepSpec s = parse_sweep_text(
        "base: d.yaml\naxes:\n  a: {from: 1, to: 1, points: 3}\n  b: {from: 0.5, to: 0.5, points: 4}\n"
        "  c: {from: 7, to: 7, step: 2}\n  d: {from: 5, to: 5, points: 3, log: true}\n",
        "s.yaml");
    CHECK(s.axes[0].values == std::vector<std::string>{"1"});
    CHECK(s.axes[1].values == std::vector<std::string>{"0.5"});
    CHECK(s.axes[2].values == std::vector<std::string>{"7"});
    CHECK(s.axes[3].values == std::vector<std::string>{"5"});
}

TEST_CASE("sweep: whole-number ranges and lists stay exact beyond 2^53", "[sweep]") {
    // Through a double, 2^63 - 1 became -2^63 and 2^53 + 1 the same number as 2^53.
    const SweepSpec s = parse_sweep_text(
        "base: d.yaml\naxes:\n  a: {from: 9223372036854775806, to: 9223372036854775807, step: 1}\n"
        "  b: {from: 1, to: 9223372036854775807, step: 4611686018427387904}\n"
        "  c: {from: 9007199254740993, to: 9007199254740995, points: 3}\n"
        "  d: [9007199254740993, 9007199254740992]\n  e: {from: -9223372036854775808, to: 9223372036854775807, points: 2}\n",
        "s.yaml");
    CHECK(s.axes[0].values == std::vector<std::string>{"9223372036854775806", "9223372036854775807"});
    CHECK(s.axes[1].values == std::vector<std::string>{"1", "4611686018427387905"});
    CHECK(s.axes[2].values == std::vector<std::string>{"9007199254740993", "9007199254740994", "9007199254740995"});
    CHECK(s.axes[3].values == std::vector<std::string>{"9007199254740993", "9007199254740992"});
    CHECK(s.axes[4].values == std::vector<std::string>{"-9223372036854775808", "9223372036854775807"});
    // A step that is no whole number keeps the ends as written (the middle in decimals).
    const SweepSpec t = parse_sweep_text("base: d.yaml\naxes:\n  a: {from: 0, to: 9223372036854775807, points: 3}\n", "s.yaml");
    CHECK(t.axes[0].values.front() == "0");
    CHECK(t.axes[0].values.back() == "9223372036854775807");
}

TEST_CASE("sweep: a whole-number step that leads away from 'to' is refused beyond 2^53 too", "[sweep]") {
    // In doubles 2^53 + 1 and 2^53 are one number, so any step seemed to lead there, and the range
    // walked the other way.
    CHECK(error_of("base: d.yaml\naxes:\n  a: {from: 9007199254740993, to: 9007199254740992, step: 1}\n") ==
          "s.yaml:3: axis 'a': step 1 does not lead from 9007199254740993 to 9007199254740992");
    CHECK(error_of("base: d.yaml\naxes:\n  a: {from: 9007199254740992, to: 9007199254740993, step: -1}\n") ==
          "s.yaml:3: axis 'a': step -1 does not lead from 9007199254740992 to 9007199254740993");
}

TEST_CASE("sweep: log ranges are geometric, integer ends round and dedupe", "[sweep]") {
    const SweepSpec s = parse_sweep_text(
        "base: d.yaml\naxes:\n  a: {from: 1, to: 256, points: 9, log: true}\n"
        "  b: {from: 0.001, to: 1, points: 4, log: true}\n  c: {from: 1, to: 4, points: 8, log: true}\n",
        "s.yaml");
    CHECK(s.axes[0].values == std::vector<std::string>{"1", "2", "4", "8", "16", "32", "64", "128", "256"});
    CHECK(s.axes[1].values == std::vector<std::string>{"0.001", "0.01", "0.1", "1"});
    CHECK(s.axes[2].values == std::vector<std::string>{"1", "2", "3", "4"});
}

TEST_CASE("sweep: list values keep their YAML text, nested lists as flow YAML", "[sweep]") {
    const SweepSpec s = parse_sweep_text("base: d.yaml\naxes:\n  m.ports: [[0], [0, 3]]\n  m.t: [0.9375, x]\n", "s.yaml");
    CHECK(s.axes[0].values == std::vector<std::string>{"[0]", "[0, 3]"});
    CHECK(s.axes[1].values == std::vector<std::string>{"0.9375", "x"});
}

TEST_CASE("sweep: point ids are stable and depend only on the assignments", "[sweep]") {
    const std::string a = point_id({{"a.x", "1"}, {"b.y", "2"}});
    CHECK(a.size() == 16);
    CHECK(a == point_id({{"b.y", "2"}, {"a.x", "1"}}));
    CHECK(a != point_id({{"a.x", "1"}, {"b.y", "3"}}));
    const std::vector<Point> pts =
        expand(parse_sweep_text("base: d.yaml\naxes:\n  a: [1, 2, 3]\n  b: [1, 2]\n", "s.yaml"));
    std::set<std::string> ids;
    for (const Point& p : pts) ids.insert(p.id);
    CHECK(ids.size() == pts.size());
}

TEST_CASE("sweep: metrics always include execution_time_ms, bram18k and the constraint metrics", "[sweep]") {
    const SweepSpec s = parse_sweep_text(
        "base: d.yaml\naxes: {a: [1]}\nmetrics: [fps]\nconstraints: ['stages.best_match.busy_cycles < 10']\n", "s.yaml");
    CHECK(s.metrics == std::vector<std::string>{"execution_time_ms", "bram18k", "fps", "stages.best_match.busy_cycles"});
}

TEST_CASE("sweep: constraints reject the reports that violate them", "[sweep]") {
    const std::vector<Constraint> cs{parse_constraint("bram18k <= 1824", "s.yaml", 3),
                                     parse_constraint("execution_time_ms < 40", "s.yaml", 4)};
    CHECK(violated_constraint(cs, {{"bram18k", 1824}, {"execution_time_ms", 39.9}}).empty());
    CHECK(violated_constraint(cs, {{"bram18k", 1825}, {"execution_time_ms", 1.0}}).find("bram18k <= 1824") !=
          std::string::npos);
    CHECK(violated_constraint(cs, {{"bram18k", 10}, {"execution_time_ms", 40.0}}).find("execution_time_ms < 40") !=
          std::string::npos);
    CHECK(violated_constraint(cs, {{"bram18k", 10}}).find("not a number") != std::string::npos);
    const Constraint nested = parse_constraint("a.b >= 2", "s.yaml", 1);
    CHECK(violated_constraint({nested}, {{"a", {{"b", 2}}}}).empty());
}

TEST_CASE("sweep: a malformed constraint names file and line", "[sweep]") {
    CHECK(error_of("base: d.yaml\naxes: {a: [1]}\nconstraints:\n  - 'bram18k <=> 3'\n").rfind("s.yaml:4: ", 0) == 0);
}

TEST_CASE("sweep: an alias inside the node its anchor names is an error with file and line, not a crash", "[sweep]") {
    CHECK(error_of("base: d.yaml\nset: &a\n  x: *a\naxes:\n  a: [1]\n") ==
          "s.yaml:2: a YAML alias stands inside the node its anchor names (a document without end)");
}

TEST_CASE("sweep: an axis or set key that is empty or holds '=' is an error with file and line", "[sweep]") {
    // either would reach `run --set` as another assignment than the file says
    CHECK(error_of("base: d.yaml\naxes:\n  \"\": [1]\n") ==
          "s.yaml:3: axis key '': expected a config key such as plen_module.memory.max_burst_beats");
    CHECK(error_of("base: d.yaml\naxes:\n  \"a.b=3\": [1]\n") ==
          "s.yaml:3: axis key 'a.b=3': expected a config key such as plen_module.memory.max_burst_beats");
    CHECK(error_of("base: d.yaml\nset:\n  a..b: 1\naxes:\n  a.c: [1]\n") ==
          "s.yaml:3: set key 'a..b': expected a config key such as plen_module.memory.max_burst_beats");
}

TEST_CASE("sweep: an axis or set key inside another axis's section is an error naming both", "[sweep]") {
    // Axes plen_module.memory (a section) and plen_module.memory.max_outstanding once ran 4 points
    // of which two pairs were one design (the same config_hash).
    CHECK(error_of("base: d.yaml\naxes:\n  m: [{o: 1}, {o: 2}]\n  m.o: [1, 2]\n") ==
          "s.yaml:4: axis 'm.o' lies inside axis 'm', which sets its whole section");
    CHECK(error_of("base: d.yaml\naxes:\n  m.o: [1, 2]\n  m: [{o: 1}]\n") ==
          "s.yaml:4: axis 'm' is the section of axis 'm.o', which sets a key inside it");
    CHECK(error_of("base: d.yaml\nset:\n  m: {o: 4}\naxes:\n  m.o: [1, 2]\n") ==
          "s.yaml:3: 'set' key 'm' is the section of axis 'm.o', which sets a key inside it");
    // A common prefix that is no section is no overlap.
    CHECK(error_of("base: d.yaml\naxes:\n  m.o: [1]\n  m.out: [2]\n") == "");
}

TEST_CASE("sweep: an unknown key is an error with file and line", "[sweep]") {
    const std::string e = error_of("base: d.yaml\naxes:\n  a: [1]\nconstraint: []\n");
    CHECK(e.rfind("s.yaml:4: unknown key 'constraint'", 0) == 0);
    CHECK(error_of("base: d.yaml\naxes:\n  a: {from: 1, to: 3, stp: 1}\n").rfind("s.yaml:3: unknown key 'a.stp'", 0) == 0);
}

TEST_CASE("sweep: input.bayer names the image's Bayer pattern, and an unknown one is an error with file and line", "[sweep]") {
    CHECK(parse_sweep_text("base: d.yaml\naxes: {a: [1]}\ninput: {image: m.png, calib: c.xml, bayer: GRBG}\n", "s.yaml").bayer == "GRBG");
    CHECK(error_of("base: d.yaml\naxes: {a: [1]}\ninput:\n  image: m.png\n  bayer: rgbg\n")
              .rfind("s.yaml:5: input.bayer: unknown Bayer pattern 'rgbg'", 0) == 0);
}

TEST_CASE("sweep: a value of the wrong type is an error with file and line", "[sweep]") {
    CHECK(error_of("base: d.yaml\naxes:\n  a: {from: 1, to: x, step: 1}\n").rfind("s.yaml:3: axis 'a' to: expected a number", 0) == 0);
    CHECK(error_of("base: d.yaml\naxes: [1, 2]\n").rfind("s.yaml:2: axes: expected a mapping", 0) == 0);
    CHECK(error_of("base: [d.yaml]\naxes: {a: [1]}\n").rfind("s.yaml:1: base: expected a string", 0) == 0);
    CHECK(error_of("base: d.yaml\naxes: {a: [1]}\ntimeout_s: soon\n").rfind("s.yaml:3: timeout_s: expected a number", 0) == 0);
}

TEST_CASE("sweep: zip of unequal lengths is an error with file and line", "[sweep]") {
    const std::string e = error_of("base: d.yaml\nmode: zip\naxes:\n  a: [1, 2]\n  b: [1, 2, 3]\n");
    CHECK(e.rfind("s.yaml:5: mode zip: axis 'b' has 3 values", 0) == 0);
}

TEST_CASE("sweep: missing base, empty axes and bad ranges are errors", "[sweep]") {
    CHECK(error_of("axes: {a: [1]}\n").find("missing key 'base'") != std::string::npos);
    CHECK(error_of("base: d.yaml\naxes: {}\n").find("axes: expected a mapping") != std::string::npos);
    CHECK(error_of("base: d.yaml\naxes:\n  a: {from: 1, to: 3, step: -1}\n").rfind("s.yaml:3:", 0) == 0);
    CHECK(error_of("base: d.yaml\naxes:\n  a: {from: 0, to: 3, points: 3, log: true}\n").find("from > 0") != std::string::npos);
    CHECK(error_of("base: d.yaml\naxes:\n  a: [1]\n  a: [2]\n").find("s.yaml:") == 0);
}

TEST_CASE("sweep: an axis 'base' gives each point its own design and replaces the key 'base'", "[sweep]") {
    const SweepSpec s = parse_sweep_text("axes:\n  base: [a.yaml, b.yaml]\n  k.x: [1]\n", "s.yaml");
    CHECK(s.base.empty());
    const std::vector<Point> pts = expand(s);
    REQUIRE(pts.size() == 2);
    CHECK(point_base(s, pts[0]) == "a.yaml");
    CHECK(point_base(s, pts[1]) == "b.yaml");
    CHECK(pts[0].id != pts[1].id);   // the design is part of the point's identity
}

TEST_CASE("sweep: without an axis 'base' every point runs the key 'base'", "[sweep]") {
    const SweepSpec s = parse_sweep_text("base: d.yaml\naxes:\n  k.x: [1, 2]\n", "s.yaml");
    for (const Point& p : expand(s)) CHECK(point_base(s, p) == "d.yaml");
}

TEST_CASE("sweep: 'base' as both key and axis, or a list as a design, is an error with file and line", "[sweep]") {
    CHECK(error_of("base: d.yaml\naxes:\n  base: [a.yaml]\n") ==
          "s.yaml:1: 'base' is both a key and an axis; keep one of them");
    CHECK(error_of("axes:\n  base: [[a.yaml, b.yaml]]\n") ==
          "s.yaml:2: axis 'base': expected design file names, got '[a.yaml, b.yaml]'");
}

TEST_CASE("sweep: shards split the points by index mod N", "[sweep]") {
    CHECK(parse_shard_of_points("1/3") == std::pair<int, int>{1, 3});
    CHECK_THROWS_AS(parse_shard_of_points("3/3"), InputError);
    CHECK_THROWS_AS(parse_shard_of_points("x"), InputError);
    std::size_t count[3] = {0, 0, 0};
    for (std::size_t i = 0; i < 10; ++i)
        for (int k = 0; k < 3; ++k) count[k] += in_shard(i, {k, 3}) ? 1 : 0;
    CHECK(count[0] == 4);
    CHECK(count[1] == 3);
    CHECK(count[2] == 3);
}

TEST_CASE("sweep: CSV quoting round-trips", "[sweep]") {
    const std::vector<std::string> cells{"a", "[0, 3]", "say \"hi\"", ""};
    CHECK(csv_line(cells) == "a,\"[0, 3]\",\"say \"\"hi\"\"\",");
    CHECK(parse_csv_line(csv_line(cells)) == cells);
}

TEST_CASE("sweep: a torn last line is truncated, complete rows stay", "[sweep]") {
    const std::string path =
        (std::filesystem::temp_directory_path() / ("plensim_sweep_torn_" + std::to_string(::getpid()) + ".jsonl")).string();
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out << "{\"point_index\":0,\"point_id\":\"a\"}\n{\"point_index\":1,\"point_id\":\"b\"}\n{\"point_in";
    }
    CHECK(truncate_torn_tail(path) == 10);
    CHECK(read_jsonl(path).size() == 2);
    CHECK(truncate_torn_tail(path) == 0);
    std::filesystem::remove(path);
}

TEST_CASE("sweep: the Pareto front minimises time and BRAM among ok points", "[sweep]") {
    std::vector<Row> rows;
    auto add = [&](double t, double b, const char* st) {
        rows.push_back({{"point_id", std::to_string(rows.size())}, {"status", st}, {"execution_time_ms", t}, {"bram18k", b}});
    };
    add(5, 10, "ok");        // 0 front
    add(3, 20, "ok");        // 1 front
    add(4, 30, "ok");        // 2 dominated by 1
    add(1, 5, "rejected");   // 3 not ok
    add(2, 40, "ok");        // 4 front
    add(6, 10, "ok");        // 5 dominated by 0
    CHECK(pareto_front(rows) == std::vector<std::size_t>{0, 1, 4});
    const std::string svg = pareto_svg(rows);
    CHECK(svg.rfind("<svg", 0) == 0);
    CHECK(svg.find("(Pareto)") != std::string::npos);
}

TEST_CASE("sweep: the fastest point is the quickest ok one, a rejected faster point does not count", "[sweep]") {
    std::vector<Row> rows;
    auto add = [&](double t, double b, const char* st, const char* beats) {
        rows.push_back({{"point_index", rows.size()}, {"point_id", std::to_string(rows.size())},
                        {"plen_module.memory.max_burst_beats", beats}, {"status", st}, {"execution_time_ms", t},
                        {"bram18k", b}});
    };
    add(5, 10, "ok", "4");
    add(1, 5, "rejected", "8");    // faster, but violates a constraint
    add(3, 20, "ok", "16");        // the answer
    add(3, 20, "ok", "32");        // a tie: the earlier point wins
    add(0.5, 1, "failed", "64");
    REQUIRE(fastest_ok_point(rows) == std::optional<std::size_t>{2});
    const std::vector<AxisInfo> axes{{"plen_module.memory.max_burst_beats", {"4", "8", "16", "32", "64"}}};
    CHECK(fastest_summary(axes, rows) ==
          "fastest within the constraints: point 2 (plen_module.memory.max_burst_beats=16): 3.000 ms, 20 BRAM_18K");
}

TEST_CASE("sweep: an axis plot shortens design paths to their file names and keeps the full value as a tooltip", "[sweep]") {
    // Three values share the plot's 550 px: 183 px each, 26 characters at about 7 px.
    const std::string long_path = "/home/someone/projects/plenoptic/designs/variants/final_wide.yaml";
    const AxisInfo axis{"base", {long_path, "/a/b.yaml", "x/" + std::string(40, 'q') + ".yaml"}};
    std::vector<Row> rows;
    for (const std::string& v : axis.values) rows.push_back({{"status", "ok"}, {"execution_time_ms", 1.0}, {"base", v}});
    const std::string svg = axis_svg(axis, rows);
    CHECK(svg.find("<title>" + long_path + "</title>final_wide.yaml</text>") != std::string::npos);
    CHECK(svg.find("<title>/a/b.yaml</title>/a/b.yaml</text>") != std::string::npos);   // short enough as it is
    // a file name that is itself too long keeps its last 25 characters after the ellipsis
    CHECK(svg.find("</title>\u2026" + std::string(20, 'q') + ".yaml</text>") != std::string::npos);
}

TEST_CASE("sweep: an axis plot of a zipped axis that lists a value again draws its mean at every position", "[sweep]") {
    // ddr_speed.yaml's tccd_l_cycles [5, 5, 6, 6]: four points, two values, each mean over its two rows
    const AxisInfo axis{"ddr4_controller.tccd_l_cycles", {"5", "5", "6", "6"}};
    std::vector<Row> rows;
    const double ms[] = {1.0, 3.0, 5.0, 7.0};
    for (int i = 0; i < 4; ++i) rows.push_back({{"status", "ok"}, {"execution_time_ms", ms[i]}, {axis.key, axis.values[i]}});
    const std::string svg = axis_svg(axis, rows);
    std::size_t bars = 0;
    for (std::size_t at = svg.find("fill=\"#1f77b4\""); at != std::string::npos; at = svg.find("fill=\"#1f77b4\"", at + 1)) ++bars;   // the bars' colour
    CHECK(bars == 4);
    CHECK(svg.find(axis.key + " = 5: mean 2 ms over 2 points") != std::string::npos);   // (1 + 3) / 2
    CHECK(svg.find(axis.key + " = 6: mean 6 ms over 2 points") != std::string::npos);   // (5 + 7) / 2
}

TEST_CASE("sweep: without an ok point the summary says so", "[sweep]") {
    const std::vector<Row> rows{{{"point_index", 0}, {"status", "failed"}}};
    CHECK_FALSE(fastest_ok_point(rows).has_value());
    CHECK(fastest_summary({}, rows) == "no point ran within the constraints");
}

TEST_CASE("sweep: an axis that lists a value twice is an error naming both points", "[sweep]") {
    const SweepSpec spec = parse_sweep_text("base: d.yaml\naxes:\n  a.b: [1, 2, 1]\n", "dup.yaml");
    try {
        (void)expand(spec);
        FAIL("expected an InputError");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()) == "dup.yaml:3: points 0 and 2 are the same point (a.b=1): an axis lists a value twice");
    }
}

TEST_CASE("sweep: zipped axes that list one combination twice are an error saying so", "[sweep]") {
    // each axis repeats a value, and the two repeats fall on one point: points 0 and 2
    const SweepSpec spec = parse_sweep_text("base: d.yaml\nmode: zip\naxes:\n  a.b: [1, 2, 1]\n  a.c: [5, 6, 5]\n", "zip.yaml");
    try {
        (void)expand(spec);
        FAIL("expected an InputError");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()) ==
              "zip.yaml:4: points 0 and 2 are the same point (a.b=1, a.c=5): the zipped axes list one combination of values twice");
    }
}

TEST_CASE("sweep: a results line whose point_index is not an integer is not a row", "[sweep]") {
    const std::string path =
        (std::filesystem::temp_directory_path() / ("plensim_sweep_types_" + std::to_string(::getpid()) + ".jsonl")).string();
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out << "{\"point_index\":0,\"point_id\":\"a\"}\n{\"point_index\":\"x\",\"point_id\":\"b\"}\n";
    }
    try {
        (void)read_jsonl(path);
        FAIL("expected an InputError");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()) == path + ":2: not a result row (point_index is not an integer >= 0)");
    }
    std::filesystem::remove(path);
}

TEST_CASE("sweep: a results line whose status is no status a sweep records is not a row", "[sweep]") {
    // A hand-edited "weird" was taken as a point done and carried into results.csv.
    const test::TempDir d("status_word", "plensim_sweep_");
    const std::string path = (d.path / "results.jsonl").string();
    std::ofstream(path, std::ios::binary) << "{\"point_index\":0,\"point_id\":\"a\",\"status\":\"timeout\"}\n"
                                             "{\"point_index\":1,\"point_id\":\"b\",\"status\":\"weird\"}\n";
    CHECK_THROWS_MATCHES(read_jsonl(path), InputError,
                         Catch::Matchers::Message(path + ":2: not a result row (status 'weird' is none of ok, rejected, failed, timeout)"));
}

TEST_CASE("sweep: of two rows of one point the one that ran is kept over a failure", "[sweep]") {
    const std::vector<Row> rows{{{"point_index", 0}, {"point_id", "a"}, {"status", "timeout"}},
                                {{"point_index", 1}, {"point_id", "b"}, {"status", "ok"}},
                                {{"point_index", 0}, {"point_id", "a"}, {"status", "ok"}},
                                {{"point_index", 1}, {"point_id", "b"}, {"status", "failed"}}};
    std::size_t differing = 0;
    const std::vector<Row> kept = dedupe_sorted(rows, &differing);
    REQUIRE(kept.size() == 2);
    CHECK(kept[0]["status"] == "ok");
    CHECK(kept[1]["status"] == "ok");
    CHECK(differing == 2);
}

TEST_CASE("sweep: a point's error about a key the sweep file sets names the sweep file's line of that key", "[sweep]") {
    // line 3: the axis key, line 5: the `set` key
    const SweepSpec s = parse_sweep_text("base: d.yaml\naxes:\n  a.x: [1, q]\nset:\n  b.y: 2\n", "s.yaml");
    CHECK(locate_key_error(s, "plensim: error: <command line>: key 'a.x': expected a non-negative integer, got 'q'") ==
          "plensim: error: s.yaml:3: key 'a.x': expected a non-negative integer, got 'q'");
    CHECK(locate_key_error(s, "<command line>: key 'b.y': expected at most 1, got '2'") ==
          "s.yaml:5: key 'b.y': expected at most 1, got '2'");
}

TEST_CASE("sweep: an unknown key the sweep file sets, alone or inside a section axis, names that line", "[sweep]") {
    const SweepSpec s = parse_sweep_text("base: d.yaml\naxes:\n  a.x: [1, 2]\n  b: [{y: 1}]\n", "s.yaml");
    CHECK(locate_key_error(s, "<command line>: unknown key 'a.x' (misspelt?)") == "s.yaml:3: unknown key 'a.x' (misspelt?)");
    // the key lies in the section axis `b` (line 4)
    CHECK(locate_key_error(s, "<command line>: unknown key 'b.yy' (misspelt?)") == "s.yaml:4: unknown key 'b.yy' (misspelt?)");
}

TEST_CASE("sweep: a point's other errors are kept as the run gave them", "[sweep]") {
    const SweepSpec s = parse_sweep_text("base: d.yaml\naxes:\n  a.x: [1, q]\n", "s.yaml");
    // a key the sweep does not set, an error located in a design file, and one without a key
    const std::string other_key = "plensim: error: <command line>: key 'c.z': expected a number, got 'q'";
    const std::string in_design = "plensim: error: d.yaml:7: key 'a.x': 100 is not a multiple of 8";
    const std::string no_key = "plensim: error: <command line>: expected key=value, got 'a.x'";
    CHECK(locate_key_error(s, other_key) == other_key);
    CHECK(locate_key_error(s, in_design) == in_design);
    CHECK(locate_key_error(s, no_key) == no_key);
}

TEST_CASE("sweep: a key a message names as the other side of a rule is located at the sweep file's line too", "[sweep]") {
    // line 3: the axis key; the device count the DSP check names beside the design's own need
    const SweepSpec s = parse_sweep_text("base: d.yaml\naxes:\n  dsp.dsp48e2_count: [31]\n", "s.yaml");
    CHECK(locate_key_error(s, "d.yaml: the data path needs 32 DSP48E2, the device has 31 (dsp.dsp48e2_count at <command line>)") ==
          "d.yaml: the data path needs 32 DSP48E2, the device has 31 (dsp.dsp48e2_count at s.yaml:3)");
}

TEST_CASE("sweep: a named key the sweep file does not set, and 'defined at <command line>', are kept as they are", "[sweep]") {
    const SweepSpec s = parse_sweep_text("base: d.yaml\naxes:\n  dsp.dsp48e2_count: [31]\n", "s.yaml");
    const std::string other_key = "d.yaml: needs 40 flip-flops (fabric.ff_count at <command line>)";
    const std::string no_key = "d.yaml:3: key 'x.y': cannot override a value (defined at <command line>)";
    const std::string value_before = "d.yaml: tCK 0.9 at <command line>";   // a number, not a key of the sweep
    CHECK(locate_key_error(s, other_key) == other_key);
    CHECK(locate_key_error(s, no_key) == no_key);
    CHECK(locate_key_error(s, value_before) == value_before);
}

TEST_CASE("metrics_like puts the report keys sharing the most words with a misspelt metric first", "[sweep]") {
    const nlohmann::json report = nlohmann::json::parse(R"({"stages": {"best_match": {"achieved_ii": 1.5, "bytes": 3},
        "census": {"bytes": 2}}, "depth": {"matches_equal": true}, "ddr": {"bandwidth_gb_per_s": 0.05}})");
    // stages, best, match, achieved, iii: achieved_ii shares four, bytes of best_match three
    const std::vector<std::string> like = sweep::metrics_like(report, "stages.best_match.achieved_iii");
    REQUIRE(like.size() == 4);
    CHECK(like[0] == "stages.best_match.achieved_ii");
    CHECK(like[1] == "stages.best_match.bytes");
    CHECK(sweep::metrics_like(report, "ddr.bandwidth") == std::vector<std::string>{"ddr.bandwidth_gb_per_s"});
}

TEST_CASE("a sweep file is read as strictly as a design file: no key twice, one document, UTF-8", "[sweep]") {
    // yaml-cpp alone keeps one of two `base:` lines without a word, and only the first document.
    CHECK(error_of("base: d.yaml\nbase: e.yaml\naxes:\n  a.x: [1]\n") == "s.yaml:2: duplicate key 'base' (first at line 1)");
    CHECK(error_of("base: d.yaml\naxes:\n  a.x: {from: 1, to: 4, step: 1, step: 2}\n") ==
          "s.yaml:3: duplicate key 'step' (first at line 3)");
    CHECK(error_of("base: d.yaml\naxes:\n  a.x: [1]\n---\nbase: e.yaml\n") ==
          "s.yaml:5: a second YAML document ('---'): a sweep file holds one");
    // an axis value the points pass to `run --set`, which report.json (UTF-8) records
    CHECK(error_of("base: d.yaml\naxes:\n  plen_module.name: [\"\xFF\"]\n") == "s.yaml:3: byte 0xFF is not UTF-8 (YAML text is UTF-8)");
}

TEST_CASE("an axis listing one number in two spellings is an error, not two points of one design", "[sweep]") {
    CHECK(error_of("base: d.yaml\naxes:\n  a.x: [4, 0x4]\n") == "s.yaml:3: axis 'a.x': '4' and '0x4' are one number (the same point twice)");
    CHECK(error_of("base: d.yaml\naxes:\n  a.x: [1000, 8, 1e3]\n") == "s.yaml:3: axis 'a.x': '1000' and '1e3' are one number (the same point twice)");
    // text that is no number is two values
    CHECK(error_of("base: d.yaml\naxes:\n  a.x: [four, 4x, x4]\n").empty());
}

TEST_CASE("an axis listing a quoted and a plain spelling of one number is the same point twice", "[sweep]") {
    // the quotes do not reach `run --set`: "16" and 0x10 set the key to 16 both
    CHECK(error_of("base: d.yaml\naxes:\n  a.x: [\"16\", 0x10]\n") == "s.yaml:3: axis 'a.x': '16' and '0x10' are one number (the same point twice)");
}

TEST_CASE("an axis listing two YAML spellings of one boolean is the same point twice", "[sweep]") {
    CHECK(error_of("base: d.yaml\naxes:\n  a.x: [true, false, yes]\n") ==
          "s.yaml:3: axis 'a.x': 'true' and 'yes' are one boolean to YAML (the same point twice)");
    CHECK(error_of("base: d.yaml\naxes:\n  a.x: [true, false]\n").empty());
}

TEST_CASE("an axis of base designs naming one file twice, by two paths, is the same points twice", "[sweep]") {
    CHECK(error_of("axes:\n  base: [d.yaml, ./d.yaml]\n  a.x: [1]\n") ==
          "s.yaml:2: axis 'base': 'd.yaml' and './d.yaml' name one design file (the same points twice)");
    CHECK(error_of("axes:\n  base: [d.yaml, sub/../d.yaml]\n  a.x: [1]\n") ==
          "s.yaml:2: axis 'base': 'd.yaml' and 'sub/../d.yaml' name one design file (the same points twice)");
    CHECK(error_of("axes:\n  base: [d.yaml, e.yaml]\n  a.x: [1]\n").empty());
}

TEST_CASE("zipped axes may list one value in two spellings, or one design twice, beside other partners", "[sweep]") {
    // each point pairs the values at one position: (true, 1) and (yes, 2) are two designs
    CHECK(error_of("base: d.yaml\nmode: zip\naxes:\n  a.x: [true, yes]\n  a.y: [1, 2]\n").empty());
    CHECK(error_of("base: d.yaml\nmode: zip\naxes:\n  a.x: [16, 0x10]\n  a.y: [1, 2]\n").empty());
    CHECK(error_of("mode: zip\naxes:\n  base: [d.yaml, ./d.yaml]\n  a.y: [1, 2]\n").empty());
}

TEST_CASE("a stepped range of exactly 10^6 values is allowed, one more is refused", "[sweep]") {
    CHECK(error_of("base: d.yaml\naxes:\n  a.x: {from: 1, to: 1000000, step: 1}\n").empty());
    CHECK(error_of("base: d.yaml\naxes:\n  a.x: {from: 1, to: 1000001, step: 1}\n") == "s.yaml:3: axis 'a.x': more than 10^6 values");
}
