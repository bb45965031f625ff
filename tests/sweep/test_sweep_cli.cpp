// The real `plensim sweep` / `plensim merge`: resume after kill -9, torn lines, shards + merge,
// failing and timed-out points, rejected points, bad sweep files. Tiny sweeps on the `small` scene.
#include <catch2/catch.hpp>

#include "apps/sweep/dir_lock.h"
#include "kernels/image_io.h"
#include "tests/support/cli_process.h"
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using namespace plensim;


namespace {

using test::quoted;
using test::read_file;
using test::RunResult;
using test::run_plensim;
using test::write_file;

struct TempDir : test::TempDir {
    explicit TempDir(const std::string& tag) : test::TempDir(tag, "plensim_sweep_") {}
};

const char* kDesign = R"(plen_module:
  name: sweep test design
  scan_order: column_major
  channel_depth_slices: 2
  preprocessing:
    lens_loop: {pipelined: true}
    pixel_loop: {pipelined: true}
  census:
    pixel_loop: {pipelined: true}
    line_buffer_partition: complete
  best_match:
    census_storage: bram
    target_loop: {pipelined: true}
    candidate_loop: {pipelined: false}
    hamming: balanced_tree
    buffer_slices: 96
    buffer_partition: cyclic
    buffer_partition_slices_factor: 8
    buffer_partition_positions_factor: 8
    validity_lut_in_bram: true
  depth:
    pixel_loop: {pipelined: true}
  memory:
    image_hp_ports: [0, 3]
    output_hp_port: 0
    image_layout: column_blocks
    block_columns: 32
    data_width_bytes: 16
    max_burst_beats: 16
  algorithm:
    census_window: 5
    l_max: 4
    arithmetic: fixed_point
    fixed_integer_bits: 8
    fixed_fraction_bits: 8
)";

// Renders the small scene into dir/small once per test and writes a sweep file using it.
std::string small_sweep(const TempDir& dir, const std::string& body) {
    if (!fs::exists(dir / "small/raw.png")) {
        const RunResult r = run_plensim(dir, "render small --out " + quoted(dir / "small"));
        REQUIRE(r.status == 0);
    }
    // A design of our own (the final design as of this test), so edits of configs/designs do not
    // move the BRAM figures the constraint below relies on.
    const std::string platform = std::string(PLENSIM_SOURCE_DIR) + "/configs/platform/";
    write_file(dir / "design.yaml", "include: ['" + platform + "zcu102.yaml', '" + platform + "hls_operators.yaml']\n" +
                                        kDesign);
    const std::string path = dir / "sweep.yaml";
    write_file(path, "base: design.yaml\ninput: {image: small/raw.png, calib: small/calibration.xml}\n" + body);
    return path;
}

// Sweep file `name` with `text` (beside small_sweep's design.yaml and small/) is refused before
// any point runs: exit status 2, stderr exactly `expected_err`, no --out made.
void check_sweep_file_refused(const TempDir& d, const std::string& name, const std::string& text, const std::string& expected_err) {
    const std::string sweep = d / name;
    write_file(sweep, text);
    const RunResult r = run_plensim(d, "sweep " + quoted(sweep) + " --out " + quoted(d / "out"));
    CHECK(r.status == 2);
    CHECK(r.err == expected_err);
    CHECK_FALSE(fs::exists(d / "out"));
}

// As if an older plensim had written the sweep directory: its sources' fingerprint differs.
void pretend_other_build(const std::string& dir) {
    nlohmann::json meta = nlohmann::json::parse(read_file(dir + "/sweep.json"));
    REQUIRE(meta["plensim_sources"].get<std::string>().size() == 16);
    meta["plensim_sources"] = "0123456789abcdef";
    write_file(dir + "/sweep.json", meta.dump(2) + "\n");
}

// Rerunning the sweep into `out` is refused: exit status 2, one line containing `needle`, and the
// directory's rows and sweep.json as they were.
void check_resume_refused(const TempDir& d, const std::string& sweep, const std::string& out, const std::string& needle) {
    const std::string rows_before = read_file(out + "/results.jsonl"), meta_before = read_file(out + "/sweep.json");
    const std::string csv_before = read_file(out + "/results.csv");
    const RunResult r = run_plensim(d, "sweep " + quoted(sweep) + " --out " + quoted(out));
    CHECK(r.status == 2);
    CHECK(r.err.find(needle) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(read_file(out + "/results.jsonl") == rows_before);
    CHECK(read_file(out + "/results.csv") == csv_before);
    CHECK(read_file(out + "/sweep.json") == meta_before);
}

std::vector<nlohmann::json> jsonl_rows(const std::string& path) {
    std::vector<nlohmann::json> rows;
    std::istringstream in(read_file(path));
    std::string line;
    while (std::getline(in, line))
        if (!line.empty()) rows.push_back(nlohmann::json::parse(line));
    return rows;
}

std::size_t count_lines(const std::string& path) {
    const std::string t = read_file(path);
    return static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n'));
}

// Runs the sweep file `sweep` into d/out with two jobs; it must succeed with `points` rows.
std::vector<nlohmann::json> swept_rows(const TempDir& d, const std::string& sweep, std::size_t points) {
    const RunResult r = run_plensim(d, "sweep " + quoted(sweep) + " --out " + quoted(d / "out") + " -j 2");
    REQUIRE(r.status == 0);
    std::vector<nlohmann::json> rows = jsonl_rows(d / "out/results.jsonl");
    REQUIRE(rows.size() == points);
    return rows;
}

// Writes `text` as the sweep file d/name and runs it: refused with exit status 2 before anything is
// written. The caller checks the error line.
RunResult refused_sweep(const TempDir& d, const std::string& name, const std::string& text) {
    write_file(d / name, text);
    const RunResult r = run_plensim(d, "sweep " + quoted(d / name) + " --out " + quoted(d / "out"));
    CHECK(r.status == 2);
    CHECK_FALSE(fs::exists(d / "out"));
    return r;
}

const char* kSixPoints =
    "axes:\n  plen_module.best_match.buffer_partition_slices_factor: [4, 8]\n"
    "  plen_module.memory.max_burst_beats: [4, 8, 16]\n";

}  // namespace

TEST_CASE("sweep cli: rows stream to CSV and JSONL with status, metrics and config_hash", "[sweep]") {
    TempDir d("basic");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    const std::vector<nlohmann::json> rows = swept_rows(d, s, 2);
    for (const auto& row : rows) {
        CHECK(row["status"] == "ok");
        CHECK(row["execution_time_ms"].is_number());
        CHECK(row["bram18k"].is_number());
        CHECK(row["config_hash"].get<std::string>().size() == 16);
        const nlohmann::json report =
            nlohmann::json::parse(read_file(d / ("out/points/" + row["point_id"].get<std::string>() + "/report.json")));
        CHECK(row["config_hash"] == report["design"]["config_hash"]);
        // the point ran the code the directory records (what a resumed sweep checks)
        CHECK(report["plensim_sources"] == nlohmann::json::parse(read_file(d / "out/sweep.json"))["plensim_sources"]);
    }
    const std::string csv = read_file(d / "out/results.csv");
    CHECK(csv.rfind("point_index,point_id,plen_module.memory.max_burst_beats,status,execution_time_ms,", 0) == 0);
    CHECK(count_lines(d / "out/results.csv") == 3);
    CHECK(fs::exists(d / "out/report.html"));
    CHECK(fs::exists(d / "out/pareto.svg"));
    CHECK(fs::exists(d / "out/axis_plen_module.memory.max_burst_beats.svg"));
    CHECK(read_file(d / "out/report.html").find("http") == read_file(d / "out/report.html").find("http://www.w3.org"));
}

TEST_CASE("sweep cli: resume after kill -9 runs every point exactly once", "[sweep]") {
    TempDir d("resume");
    const std::string s = small_sweep(d, kSixPoints);
    const std::string out = d / "out";
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        ::setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1);
        const std::string log = d / "first.log";
        std::freopen(log.c_str(), "w", stderr);
        std::freopen(log.c_str(), "a", stdout);
        ::execl(PLENSIM_EXE, PLENSIM_EXE, "sweep", s.c_str(), "--out", out.c_str(), "-j", "1", (char*)nullptr);
        ::_exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (count_lines(out + "/results.jsonl") < 1 && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ::kill(pid, SIGKILL);
    int st = 0;
    ::waitpid(pid, &st, 0);
    const std::size_t first = count_lines(out + "/results.jsonl");
    REQUIRE(first >= 1);
    CHECK(first < 6);
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(out) + " -j 3");
    REQUIRE(r.status == 0);
    CHECK(r.err.find("resuming") != std::string::npos);
    const std::vector<nlohmann::json> rows = jsonl_rows(out + "/results.jsonl");
    std::map<std::string, int> seen;
    for (const auto& row : rows) ++seen[row["point_id"].get<std::string>()];
    CHECK(rows.size() == 6);
    CHECK(seen.size() == 6);
    for (const auto& [id, n] : seen) CHECK(n == 1);
    for (std::size_t i = 0; i < rows.size(); ++i) CHECK(rows[i]["point_index"] == i);
    CHECK(count_lines(out + "/results.csv") == 7);
}

namespace {
// The processes whose parent is `parent` (/proc/<pid>/stat: "pid (comm) state ppid ...").
std::vector<pid_t> children_of(pid_t parent) {
    std::vector<pid_t> kids;
    for (const fs::directory_entry& e : fs::directory_iterator("/proc")) {
        const std::string name = e.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos) continue;
        std::ifstream in(e.path() / "stat");
        std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const std::size_t close = stat.rfind(')');
        if (close == std::string::npos) continue;
        std::istringstream rest(stat.substr(close + 1));
        char state = 0;
        pid_t ppid = 0;
        if (rest >> state >> ppid && ppid == parent) kids.push_back(static_cast<pid_t>(std::stoi(name)));
    }
    return kids;
}

// True while `pid` runs (a zombie, ended but not reaped by an init that does not reap, has ended).
bool running(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t close = stat.rfind(')');
    return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] != 'Z' && stat[close + 2] != 'X';
}
}  // namespace

TEST_CASE("sweep cli: a point of a sweep started with SIGTERM ignored ends when the sweep is killed", "[sweep]") {
    // A shell's `trap '' TERM` (or nohup's relatives) hands the sweep SIGTERM ignored, and a forked
    // point inherits that: without taking SIGTERM's default action, the point's death signal from
    // its parent (PR_SET_PDEATHSIG) would be ignored and it would run on as an orphan, holding its
    // point directory's lock against the resume. Row 1 with worst-case trips: a point of about a
    // minute, so an orphan would still run when the test looks.
    TempDir d("term_ignored");
    write_file(d / "slow.yaml", "include: '" + std::string(PLENSIM_SOURCE_DIR) +
                                    "/configs/paper/01_bs1pp_bs2pp_bs1ct.yaml'\nplen_module:\n  worst_case_trip_counts: true\n");
    write_file(d / "sweep.yaml", "base: slow.yaml\naxes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    const std::string out = d / "out";
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        ::setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1);
        ::signal(SIGTERM, SIG_IGN);   // an ignored disposition survives exec
        const std::string log = d / "sweep.log";
        std::freopen(log.c_str(), "w", stderr);
        std::freopen(log.c_str(), "a", stdout);
        const std::string spec = d / "sweep.yaml";
        ::execl(PLENSIM_EXE, PLENSIM_EXE, "sweep", spec.c_str(), "--out", out.c_str(), "-j", "1", (char*)nullptr);
        ::_exit(127);
    }
    // The point: a child that has run for a second (the sweep's shorter children before it, e.g.
    // the one that loads the frame, are not it).
    pid_t point = -1;
    auto seen_since = std::chrono::steady_clock::now();
    const auto deadline = seen_since + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
        const std::vector<pid_t> kids = children_of(pid);
        const pid_t now = kids.size() == 1 ? kids[0] : -1;   // -j 1
        if (now != point) point = now, seen_since = std::chrono::steady_clock::now();
        if (point > 0 && std::chrono::steady_clock::now() - seen_since > std::chrono::seconds(1)) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    REQUIRE(point > 0);
    REQUIRE(running(point));
    ::kill(pid, SIGKILL);
    int st = 0;
    ::waitpid(pid, &st, 0);
    const auto gone_by = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (running(point) && std::chrono::steady_clock::now() < gone_by)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const bool orphan = running(point);
    if (orphan) ::kill(point, SIGKILL);   // do not leave it running past the test
    CHECK_FALSE(orphan);
}

TEST_CASE("sweep cli: a torn last line is truncated on resume", "[sweep]") {
    TempDir d("torn");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [4, 8, 16]\n");
    const std::string out = d / "out";
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(out) + " -j 3").status == 0);
    // Drop the last row and leave half of it, as a write cut by power loss would.
    for (const char* name : {"results.jsonl", "results.csv"}) {
        std::string t = read_file(out + "/" + name);
        t.pop_back();
        const std::size_t last = t.rfind('\n') + 1;
        write_file(out + "/" + name, t.substr(0, last) + t.substr(last, (t.size() - last) / 2));
    }
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(out) + " -j 3");
    REQUIRE(r.status == 0);
    CHECK(r.err.find("sweep: " + out + "/results.jsonl: truncated a torn last line (") != std::string::npos);
    CHECK(r.err.find("sweep: " + out + "/results.csv: truncated a torn last line (") != std::string::npos);
    const std::vector<nlohmann::json> rows = jsonl_rows(out + "/results.jsonl");  // throws on a torn line
    REQUIRE(rows.size() == 3);
    CHECK(rows[2]["status"] == "ok");
    CHECK(count_lines(out + "/results.csv") == 4);
}

TEST_CASE("sweep cli: a results.jsonl that lost rows the CSV still holds is not resumed: one-line error, nothing touched", "[sweep]") {
    TempDir d("lostjsonl");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " -j 2").status == 0);
    // emptied, as a restore or a copy that went wrong would leave it: rebuilding the CSV from it
    // would throw away the two rows the CSV still has
    const std::string first_point = jsonl_rows(d / "out/results.jsonl")[0]["point_id"].get<std::string>();
    write_file(d / "out/results.jsonl", "");
    check_resume_refused(d, s, d / "out", "results.jsonl: has no row of point " + first_point + ", which results.csv holds as run");
}

TEST_CASE("sweep cli: a torn last row of results.jsonl that the CSV holds is not cut: one-line error naming the cut, nothing touched", "[sweep]") {
    TempDir d("tornjsonl");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " -j 2").status == 0);
    const std::string last_point = jsonl_rows(d / "out/results.jsonl")[1]["point_id"].get<std::string>();
    // as `truncate -s -20` leaves it: the CSV still holds the row whole
    const std::string rows = read_file(d / "out/results.jsonl");
    write_file(d / "out/results.jsonl", rows.substr(0, rows.size() - 20));
    check_resume_refused(d, s, d / "out",
                         "results.jsonl: has no row of point " + last_point +
                             ", which results.csv holds as run (its last line is torn, " +
                             std::to_string(rows.size() - 20 - (rows.rfind('\n', rows.size() - 2) + 1)) + " bytes; left as it is)");
}

TEST_CASE("sweep cli: a failed point whose row is deleted from results.jsonl runs again, the CSV rebuilt", "[sweep]") {
    TempDir d("retryfailed");
    // max_burst_beats 0 is refused by the model: that point fails as a row
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [0, 8]\n");
    const std::string out = d / "out";
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(out) + " -j 2").status == 0);
    std::vector<nlohmann::json> rows = jsonl_rows(out + "/results.jsonl");
    REQUIRE(rows.size() == 2);
    REQUIRE(rows[0]["status"] == "failed");
    write_file(out + "/results.jsonl", rows[1].dump() + "\n");   // the documented way to retry it
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(out) + " -j 2");
    REQUIRE(r.status == 0);
    CHECK(r.err.find("results.csv: rebuilt from results.jsonl") != std::string::npos);
    rows = jsonl_rows(out + "/results.jsonl");
    CHECK(rows.size() == 2);
    CHECK(count_lines(out + "/results.csv") == 3);
}

TEST_CASE("sweep cli: shard 0/2 and 1/2 merged equal the unsharded run", "[sweep]") {
    TempDir d("shard");
    const std::string s = small_sweep(d, std::string(kSixPoints) + "constraints: ['bram18k <= 100']\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "all") + " -j 4").status == 0);
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s0") + " -j 4 --shard 0/2").status == 0);
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s1") + " -j 4 --shard 1/2").status == 0);
    CHECK(count_lines(d / "s0/results.jsonl") == 3);
    CHECK(count_lines(d / "s1/results.jsonl") == 3);
    // Merging twice the same shard must not duplicate rows.
    const RunResult m = run_plensim(d, "merge " + quoted(d / "s1") + " " + quoted(d / "s0") + " " + quoted(d / "s0") +
                                           " --out " + quoted(d / "merged"));
    REQUIRE(m.status == 0);
    const std::string all = read_file(d / "all/results.csv");
    CHECK(read_file(d / "merged/results.csv") == all);
    CHECK(all.find(",rejected,") != std::string::npos);   // factor 8 uses more than 100 BRAM_18K
    CHECK(all.find(",ok,") != std::string::npos);
    CHECK(fs::exists(d / "merged/report.html"));
}

TEST_CASE("sweep cli: merge into a directory of the same sweep keeps the rows it already holds", "[sweep]") {
    TempDir d("mergeinto");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_outstanding: [4, 8]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "all") + " -j 2").status == 0);
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s0") + " --shard 0/2").status == 0);
    fs::copy(d / "all", d / "out", fs::copy_options::recursive);
    const RunResult m = run_plensim(d, "merge " + quoted(d / "s0") + " --out " + quoted(d / "out"));
    REQUIRE(m.status == 0);
    CHECK(m.out.find("merge: 2 rows (1 from 1 directory, 2 that --out held; 1 duplicate dropped)") != std::string::npos);
    CHECK(read_file(d / "out/results.csv") == read_file(d / "all/results.csv"));   // point 1's row is still there
    CHECK(count_lines(d / "out/results.jsonl") == 2);
}

TEST_CASE("sweep cli: shards merged one at a time into one directory equal the unsharded run", "[sweep]") {
    TempDir d("mergeincremental");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_outstanding: [4, 8]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "all") + " -j 2").status == 0);
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s0") + " --shard 0/2").status == 0);
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s1") + " --shard 1/2").status == 0);
    REQUIRE(run_plensim(d, "merge " + quoted(d / "s0") + " --out " + quoted(d / "merged")).status == 0);
    const RunResult m = run_plensim(d, "merge " + quoted(d / "s1") + " --out " + quoted(d / "merged"));
    REQUIRE(m.status == 0);
    CHECK(m.out.find(" points missing") == std::string::npos);
    CHECK(read_file(d / "merged/results.csv") == read_file(d / "all/results.csv"));
}

TEST_CASE("sweep cli: merge does not write over a directory whose rows have no sweep.json", "[sweep]") {
    TempDir d("mergenometa");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_outstanding: [4, 8]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s0") + " --shard 0/2").status == 0);
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " --shard 1/2").status == 0);
    fs::remove(d / "out/sweep.json");
    const std::string rows = read_file(d / "out/results.jsonl");
    const RunResult m = run_plensim(d, "merge " + quoted(d / "s0") + " --out " + quoted(d / "out"));
    CHECK(m.status == 2);
    CHECK(m.err.find("out/results.jsonl: --out holds rows without a sweep.json") != std::string::npos);
    CHECK(std::count(m.err.begin(), m.err.end(), '\n') == 1);
    CHECK(read_file(d / "out/results.jsonl") == rows);
}

TEST_CASE("sweep cli: a directory another sweep holds is refused in one line and left as it was", "[sweep][lock]") {
    TempDir d("locked");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " -j 2").status == 0);
    {
        const sweep::DirectoryLock other(d / "out");   // as a sweep still running into it holds it
        check_resume_refused(d, s, d / "out", "out: another plensim command is writing this directory");
        const RunResult m = run_plensim(d, "merge " + quoted(d / "out") + " --out " + quoted(d / "out"));
        CHECK(m.status == 2);
        CHECK(m.err.find("another plensim command is writing this directory") != std::string::npos);
    }
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out"));
    CHECK(r.status == 0);   // released: the rerun resumes (nothing left to run)
    CHECK(count_lines(d / "out/results.jsonl") == 2);
}

namespace {
// The names in `dir`, sorted.
std::vector<std::string> entries(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}
}  // namespace

TEST_CASE("sweep cli: merge refuses an --out whose results.jsonl lost rows its results.csv holds, and leaves it as it was", "[sweep]") {
    // as a resumed sweep refuses it: rebuilt from the JSONL, the merge would drop the CSV's rows
    TempDir d("mergelostjsonl");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_outstanding: [4, 8]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " -j 2").status == 0);
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s0") + " --shard 0/2").status == 0);
    write_file(d / "out/results.jsonl", "");
    const std::string csv = read_file(d / "out/results.csv");
    const RunResult m = run_plensim(d, "merge " + quoted(d / "s0") + " --out " + quoted(d / "out"));
    CHECK(m.status == 2);
    CHECK(m.err.find((d / "out/results.jsonl") + ": has no row of point ") != std::string::npos);
    CHECK(m.err.find(", which results.csv holds as run") != std::string::npos);
    CHECK(std::count(m.err.begin(), m.err.end(), '\n') == 1);
    CHECK(read_file(d / "out/results.csv") == csv);
}

TEST_CASE("sweep cli: merge refuses a shard whose results.jsonl is gone while its results.csv holds rows", "[sweep]") {
    TempDir d("mergeshardnojsonl");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_outstanding: [4, 8]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s0") + " --shard 0/2").status == 0);
    fs::remove(d / "s0/results.jsonl");
    const RunResult m = run_plensim(d, "merge " + quoted(d / "s0") + " --out " + quoted(d / "merged"));
    CHECK(m.status == 2);
    CHECK(m.err.find((d / "s0/results.jsonl") + ": has no row of point ") != std::string::npos);
    CHECK_FALSE(fs::exists(d / "merged/results.csv"));
}

TEST_CASE("sweep cli: a merge that cannot write all its files (a full disk) leaves --out's earlier files as they were", "[sweep]") {
    TempDir d("mergefulldisk");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_outstanding: [4, 8]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s0") + " --shard 0/2").status == 0);
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s1") + " --shard 1/2").status == 0);
    REQUIRE(run_plensim(d, "merge " + quoted(d / "s0") + " --out " + quoted(d / "m")).status == 0);
    const std::vector<std::string> before = entries(d / "m");
    const std::string csv = read_file(d / "m/results.csv"), html = read_file(d / "m/report.html");
    // 4 KiB holds the results files (about 1 KiB each) but not report.html (about 7 KiB): before,
    // results.csv took the second shard's row beside a report of the first's alone
    const RunResult r = test::run_plensim_file_limited(d, 4, {"merge", d / "s1", "--out", d / "m"});
    CHECK(r.status == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(entries(d / "m") == before);
    CHECK(read_file(d / "m/results.csv") == csv);
    CHECK(read_file(d / "m/report.html") == html);
}

TEST_CASE("sweep cli: an OUT/points that is a file is refused in one line naming it, the directory left as it was", "[sweep]") {
    TempDir d("pointsfile");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    fs::create_directories(d / "out");
    write_file(d / "out/points", "x\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out"));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + (d / "out/points") +
                       ": is not a directory, and the sweep keeps its points there; move it away or use another --out\n");
    CHECK(entries(d / "out") == std::vector<std::string>{"points"});
    CHECK(read_file(d / "out/points") == "x\n");
}

TEST_CASE("sweep cli: a directory in the way of an axis plot is refused before any point runs", "[sweep]") {
    TempDir d("axisplotdir");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    const fs::path plot = d / "out/axis_plen_module.memory.max_burst_beats.svg";
    fs::create_directories(plot / "x");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out"));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + plot.string() + ": is not a regular file, and the sweep writes its "
                   "axis_plen_module.memory.max_burst_beats.svg there; move it away or use another --out\n");
    CHECK(entries(d / "out") == std::vector<std::string>{"axis_plen_module.memory.max_burst_beats.svg"});
}

TEST_CASE("sweep cli: merge into a directory whose report.html is a directory writes nothing", "[sweep]") {
    TempDir d("mergereportdir");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s0")).status == 0);
    fs::create_directories(d / "m/report.html");
    const RunResult r = run_plensim(d, "merge " + quoted(d / "s0") + " --out " + quoted(d / "m"));
    CHECK(r.status == 2);
    CHECK(r.err.find(d / "m/report.html" + ": is not a regular file") != std::string::npos);
    CHECK(entries(d / "m") == std::vector<std::string>{"report.html"});   // no sweep.json, no results
}

TEST_CASE("sweep cli: a directory another sweep left with no rows (interrupted before its first) takes a new sweep", "[sweep]") {
    TempDir d("norowsleft");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    fs::create_directories(d / "out");
    write_file(d / "out/results.jsonl", "");
    write_file(d / "out/results.csv", "point_index,point_id,other_metric\n");   // another sweep's header, no row
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out"));
    CHECK(r.status == 0);
    CHECK(r.err.find("results.csv: held another sweep's header and no rows; rewritten") != std::string::npos);
    CHECK(count_lines(d / "out/results.csv") == 3);   // this sweep's header and its two rows
}

TEST_CASE("sweep cli: a one-line results.csv that no sweep left (no results.jsonl beside it) is refused, not rewritten", "[sweep]") {
    TempDir d("stray_csv");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8]\n");
    fs::create_directories(d / "out");
    write_file(d / "out/results.csv", "my own notes\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out"));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + (d / "out/results.csv") + ":1: written by a different sweep (header differs); use another --out\n");
    CHECK(read_file(d / "out/results.csv") == "my own notes\n");
    CHECK(entries(d / "out") == std::vector<std::string>{"results.csv"});
}

TEST_CASE("sweep cli: a results.csv of the user's without a last newline and no results.jsonl is refused, not cut", "[sweep]") {
    TempDir d("stray_csv_torn");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8]\n");
    fs::create_directories(d / "out");
    write_file(d / "out/results.csv", "my own notes");   // would pass for a torn last line
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out"));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + (d / "out/results.csv") + ":1: written by a different sweep (header differs); use another --out\n");
    CHECK(read_file(d / "out/results.csv") == "my own notes");
}

TEST_CASE("sweep cli: a refused output directory is the one line, without the frame's warning before it", "[sweep]") {
    TempDir d("pointsfile_flat");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");   // renders small/
    // A black frame of the small scene's size: its warning says the depth map means nothing, but
    // the sweep is refused before anything runs.
    plensim::write_png(d / "black.png", plensim::GreyImage(160, 128));
    fs::create_directories(d / "out");
    write_file(d / "out/points", "x\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --image " + quoted(d / "black.png") + " --calib " +
                                           quoted(d / "small/calibration.xml") + " --out " + quoted(d / "out"));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + (d / "out/points") +
                       ": is not a directory, and the sweep keeps its points there; move it away or use another --out\n");
}

TEST_CASE("sweep cli: a point directory that cannot be made is a one-line error naming it, nothing added", "[sweep]") {
    TempDir d("pointdirfile");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    const RunResult dry = run_plensim(d, "sweep " + quoted(s) + " --dry-run");
    REQUIRE(dry.status == 0);
    const std::string first_id = dry.out.substr(2, 16);   // "0 <id> ..."
    fs::create_directories(d / "out/points");
    write_file(d / ("out/points/" + first_id), "x\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " -j 1");
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + (d / ("out/points/" + first_id)) + ": cannot create the point's directory: Not a directory\n");
    CHECK(entries(d / "out") == std::vector<std::string>{"points"});
    CHECK(entries(d / "out/points") == std::vector<std::string>{first_id});
}

TEST_CASE("sweep cli: a sweep refused after making its output directory leaves no half-made directory", "[sweep]") {
    TempDir d("halfmade");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    // 512 bytes a file: the CSV header fits, sweep.json does not (after results.jsonl, results.csv, functional_cache/)
    const RunResult r = test::run_plensim_file_limited(d, 1, {"sweep", s, "--out", d / "out"});
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + (d / "out/sweep.json.tmp") + ": cannot write: File too large\n");
    CHECK_FALSE(fs::exists(d / "out"));
}

TEST_CASE("sweep cli: a sweep refused in a directory that was there leaves it with what it had", "[sweep]") {
    TempDir d("halfmadeold");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    fs::create_directories(d / "out");
    write_file(d / "out/notes.txt", "mine\n");
    const RunResult r = test::run_plensim_file_limited(d, 1, {"sweep", s, "--out", d / "out"});
    CHECK(r.status == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(entries(d / "out") == std::vector<std::string>{"notes.txt"});
    CHECK(read_file(d / "out/notes.txt") == "mine\n");
}

TEST_CASE("sweep cli: rows of another plensim build are not resumed: one-line error, nothing touched", "[sweep]") {
    TempDir d("otherbuild");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " -j 2").status == 0);
    pretend_other_build(d / "out");
    check_resume_refused(d, s, d / "out", "holds results of another plensim build (sources 0123456789abcdef");
}

TEST_CASE("sweep cli: after an edit of the base design the old rows are not resumed: the point is named", "[sweep]") {
    TempDir d("editedbase");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " -j 2").status == 0);
    write_file(d / "design.yaml", read_file(d / "design.yaml") + "hp_port:\n  afi_request_latency_cycles: 9\n");
    // the first point in index order is the first one checked, so the error names it
    const std::string first_point = jsonl_rows(d / "out/results.jsonl")[0]["point_id"].get<std::string>();
    check_resume_refused(d, s, d / "out", "point " + first_point + " was run with another configuration");
}

TEST_CASE("sweep cli: a row that is not a point of the sweep is not resumed: one-line error, nothing touched", "[sweep]") {
    TempDir d("foreignrow");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " -j 2").status == 0);
    // A hand-edited row: its point_id belongs to no value of the axis.
    std::string rows = read_file(d / "out/results.jsonl");
    const std::string id = jsonl_rows(d / "out/results.jsonl")[1]["point_id"].get<std::string>();
    REQUIRE(rows.find(id) != std::string::npos);
    rows.replace(rows.find(id), id.size(), "handedited");
    write_file(d / "out/results.jsonl", rows);
    check_resume_refused(d, s, d / "out", "holds a row (point_id 'handedited') that is not a point of this sweep");
}

TEST_CASE("sweep cli: merge refuses shards of different plensim builds", "[sweep]") {
    TempDir d("mergebuilds");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s0") + " --shard 0/2").status == 0);
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s1") + " --shard 1/2").status == 0);
    pretend_other_build(d / "s1");
    const RunResult r = run_plensim(d, "merge " + quoted(d / "s0") + " " + quoted(d / "s1") + " --out " + quoted(d / "m"));
    CHECK(r.status == 2);
    CHECK(r.err.find("results of another plensim build") != std::string::npos);
    CHECK_FALSE(fs::exists(d / "m/results.jsonl"));
}

TEST_CASE("sweep cli: a failing point is recorded with its stderr's last line and the sweep goes on", "[sweep]") {
    TempDir d("fail");
    const std::string s = small_sweep(d, "axes:\n  plen_module.best_match.buffer_slices: [96, 100]\n");
    const std::vector<nlohmann::json> rows = swept_rows(d, s, 2);
    CHECK(rows[0]["status"] == "ok");
    CHECK(rows[1]["status"] == "failed");
    CHECK(rows[1]["error"].get<std::string>().find("buffer_slices': 100 is not a multiple of buffer_partition_slices_factor") != std::string::npos);
}

TEST_CASE("sweep cli: a point whose run broke the AXI protocol is rejected, so it cannot win the sweep", "[sweep]") {
    TempDir d("axi_violation");
    // The design's 16-beat bursts (kDesign) on a PL side that allows 4 beats: every burst is a
    // violation (tests/cli/test_cli_run.cpp), and the point ran about as fast as the other.
    const std::string s = small_sweep(d, "axes:\n  hp_port.pl_max_burst_beats: [4, 256]\n");
    const std::vector<nlohmann::json> rows = swept_rows(d, s, 2);
    CHECK(rows[0]["status"] == "rejected");
    CHECK(rows[0]["error"].get<std::string>().find(" AXI protocol violations (transactions.protocol_violations): its timing is "
                                                   "not to be trusted") != std::string::npos);
    CHECK(rows[1]["status"] == "ok");
    const RunResult again = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out"));   // resumes: all done
    CHECK(again.out.find("fastest within the constraints: point 1 ") != std::string::npos);
}

TEST_CASE("sweep cli: a failing point whose axis value the model refuses names the sweep file's line", "[sweep]") {
    TempDir d("badvalue");
    const std::string s = small_sweep(d, "axes:\n  hp_port.afi_request_latency_cycles: [4, x]\n");
    const std::vector<nlohmann::json> rows = swept_rows(d, s, 2);
    CHECK(rows[0]["status"] == "ok");
    CHECK(rows[1]["status"] == "failed");
    // sweep.yaml line 4 is the axis key (base, input, axes: before it; small_sweep above)
    CHECK(rows[1]["error"].get<std::string>().find(
              "sweep.yaml:4: key 'hp_port.afi_request_latency_cycles': expected a non-negative integer, got 'x'") !=
          std::string::npos);
}

TEST_CASE("sweep cli: a point too large for the device names the sweep file's line of the axis that made it so", "[sweep]") {
    TempDir d("toolarge");
    // 96 x 128 positions of the small scene in 96 x 128 banks: one a word, 12288 BRAM_18K at least
    const std::string s = small_sweep(d, "set:\n  plen_module.best_match.buffer_partition_slices_factor: 96\n"
                                         "axes:\n  plen_module.best_match.buffer_partition_positions_factor: [8, 128]\n");
    const std::vector<nlohmann::json> rows = swept_rows(d, s, 2);
    CHECK(rows[0]["status"] == "ok");
    CHECK(rows[1]["status"] == "failed");
    // line 6 is the axis (base, input, set:, its key, axes: before it)
    CHECK(rows[1]["error"].get<std::string>().find(
              "sweep.yaml:6: key 'plen_module.best_match.buffer_partition_positions_factor': the design's buffers need") !=
          std::string::npos);
}

TEST_CASE("sweep cli: a point too small a device refuses names the sweep file's line of the device key too", "[sweep]") {
    TempDir d("dsp_too_few");
    // The final design's pre-processing needs 32 DSP48E2 (plen_resources.h: 20 + 12); 31 is too few.
    const std::string s = small_sweep(d, "axes:\n  dsp.dsp48e2_count: [2520, 31]\n");
    const std::vector<nlohmann::json> rows = swept_rows(d, s, 2);
    CHECK(rows[0]["status"] == "ok");
    CHECK(rows[1]["status"] == "failed");
    // line 4 is the axis (base, input, axes: before it)
    const std::string error = rows[1]["error"].get<std::string>();
    CHECK(error.find("the device has 31 (dsp.dsp48e2_count at " + s + ":4)") != std::string::npos);
    CHECK(error.find("<command line>") == std::string::npos);
}

TEST_CASE("sweep cli: an axis that gives a whole section one value stops the sweep at its line, nothing written", "[sweep]") {
    TempDir d("section_axis");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory: [4, 8]\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out"));
    CHECK(r.status == 2);
    CHECK(r.err.rfind("plensim: error: " + s + ":4: key 'plen_module.memory': cannot override a section with a value", 0) == 0);
    CHECK_FALSE(fs::exists(d / "out"));
}

TEST_CASE("sweep cli: a sweep none of whose points ran exits 1 and says so, its rows recorded", "[sweep]") {
    TempDir d("allfail");
    // Neither 100 nor 101 is a multiple of the design's buffer_partition_slices_factor 8 (kDesign).
    const std::string s = small_sweep(d, "axes:\n  plen_module.best_match.buffer_slices: [100, 101]\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " -j 2");
    CHECK(r.status == 1);
    CHECK(r.err.find("sweep: no point ran (2 failed or timed out; results.csv's error column says why)\n") != std::string::npos);
    const std::vector<nlohmann::json> rows = jsonl_rows(d / "out/results.jsonl");
    REQUIRE(rows.size() == 2);
    CHECK(rows[0]["status"] == "failed");
    CHECK(rows[1]["status"] == "failed");
}

TEST_CASE("sweep cli: a shard that holds no point says so and exits 0 (a cluster job with nothing to do)", "[sweep]") {
    TempDir d("emptyshard");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    // points 0 and 1; shard 5/10 takes the points with index % 10 == 5
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " --shard 5/10");
    CHECK(r.status == 0);
    CHECK(r.err.find("sweep: shard 5/10 holds no point (the sweep has 2)\n") != std::string::npos);
    CHECK(r.out.find(": 0 rows; wrote ") != std::string::npos);   // not "0 rows ()"
    CHECK(r.out.find("fastest") == std::string::npos);            // nothing ran, nothing to rank
    CHECK(count_lines(d / "out/results.jsonl") == 0);
}

TEST_CASE("sweep cli: a point at another index since an axis value was added is not resumed: both indices named", "[sweep]") {
    TempDir d("axisgrew");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " -j 2").status == 0);
    const std::string id_of_8 = jsonl_rows(d / "out/results.jsonl")[0]["point_id"].get<std::string>();
    // 8 was point 0; with 4 in front of it, it is point 1
    write_file(s, read_file(s).replace(read_file(s).find("[8, 16]"), 7, "[4, 8, 16]"));
    check_resume_refused(d, s, d / "out", "holds point_id '" + id_of_8 + "' as point 0, which is point 1 of this sweep (an axis value was added or removed, or the axes reordered?)");
}

TEST_CASE("sweep cli: a point over --timeout-s is killed and recorded as timeout", "[sweep]") {
    // The point keeps the census codes in DDR (one TLM read per candidate, about 0.5 s on the small
    // scene), far over the 20 ms limit: the final design's point can finish within 20 ms in a
    // forked child that has the frame loaded already, and then the test saw "ok".
    TempDir d("timeout");
    const std::string s = small_sweep(d, "axes:\n  plen_module.best_match.census_storage: [ddr]\n");
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " --timeout-s 0.02");
    REQUIRE(r.status == 1);   // its only point did not run (the test below)
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));
    const std::vector<nlohmann::json> rows = jsonl_rows(d / "out/results.jsonl");
    REQUIRE(rows.size() == 1);
    CHECK(rows[0]["status"] == "timeout");
}

TEST_CASE("sweep cli: a malformed sweep file exits 2 with one line naming file and line", "[sweep]") {
    TempDir d("bad");
    const RunResult r = refused_sweep(d, "bad.yaml", "base: x.yaml\nmode: zip\naxes:\n  a.b: [1, 2]\n  c.d: [1]\n");
    CHECK(r.err == "plensim: error: " + (d / "bad.yaml") +
                       ":5: mode zip: axis 'c.d' has 1 values, axis 'a.b' has 2 (zipped axes need equal lengths)\n");
}

TEST_CASE("sweep cli: a missing base design is an error naming the sweep file's line and the design", "[sweep]") {
    TempDir d("nobase");
    const RunResult r = refused_sweep(d, "s.yaml", "name: s\nbase: nowhere.yaml\naxes:\n  a.b: [1]\n");
    CHECK(r.err == "plensim: error: " + (d / "s.yaml") + ":2: key 'base': design file '" + (d / "nowhere.yaml") +
                       "' does not exist\n");
}

TEST_CASE("sweep cli: a base that is a directory is an error naming the sweep file's line", "[sweep]") {
    TempDir d("basedir");
    fs::create_directories(d / "sub");
    const RunResult r = refused_sweep(d, "sub/s.yaml", "name: s\nbase: ..\naxes:\n  a.b: [1]\n");
    CHECK(r.err == "plensim: error: " + (d / "sub/s.yaml") + ":2: key 'base': '" + (d / "") +
                       "' is a directory, not a design file\n");
}

TEST_CASE("sweep cli: an axis 'base' runs each point on its own design", "[sweep]") {
    TempDir d("designs");
    const std::string s = small_sweep(d, "");   // writes design.yaml and renders the scene
    // A second design: the first with the target loop rolled (slower, same BRAM).
    write_file(d / "rolled.yaml", "include: design.yaml\nplen_module:\n  best_match:\n    target_loop: {pipelined: false}\n");
    write_file(s, "input: {image: small/raw.png, calib: small/calibration.xml}\n"
                  "axes:\n  base: [design.yaml, rolled.yaml]\n  plen_module.memory.max_burst_beats: [16]\n"
                  "metrics: [design.file]\n");
    const std::vector<nlohmann::json> rows = swept_rows(d, s, 2);
    CHECK(rows[0]["base"] == "design.yaml");
    CHECK(rows[1]["base"] == "rolled.yaml");
    CHECK(rows[0]["design.file"] == d / "design.yaml");
    CHECK(rows[1]["design.file"] == d / "rolled.yaml");
    CHECK(rows[0]["config_hash"] != rows[1]["config_hash"]);
    CHECK(rows[1]["execution_time_ms"].get<double>() > rows[0]["execution_time_ms"].get<double>());
    CHECK(read_file(d / "out/results.csv").rfind("point_index,point_id,base,plen_module.memory.max_burst_beats,status,", 0) == 0);
}

TEST_CASE("sweep cli: input.bayer reaches every point's run", "[sweep]") {
    TempDir d("bayer");
    const std::string s = small_sweep(d, "");   // writes design.yaml and renders the scene
    write_file(s, "base: design.yaml\ninput: {image: small/raw.png, calib: small/calibration.xml, bayer: gbrg}\n"
                  "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\nmetrics: [input.bayer]\n");
    const std::vector<nlohmann::json> rows = swept_rows(d, s, 2);
    for (const nlohmann::json& row : rows) CHECK(row["input.bayer"] == "gbrg");   // report.json's input, from run --bayer
}

TEST_CASE("sweep cli: a damaged staged frame of the embedded scene is staged again, said in one line", "[sweep]") {
    TempDir d("stagedframe");
    const std::string s = small_sweep(d, "");   // writes design.yaml
    write_file(s, "base: design.yaml\naxes:\n  plen_module.memory.max_burst_beats: [16]\n");   // the embedded scene
    fs::create_directories(d / "out/input");
    write_file(d / "out/input/raw.png", "x\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out"));
    CHECK(r.status == 0);
    CHECK(r.err.find("sweep: " + (d / "out/input/raw.png")) != std::string::npos);
    CHECK(r.err.find("; staged the embedded scene again\n") != std::string::npos);
    const std::vector<nlohmann::json> rows = jsonl_rows(d / "out/results.jsonl");
    REQUIRE(rows.size() == 1);
    CHECK(rows[0]["status"] == "ok");
    // staged whole, as a fresh render writes it
    REQUIRE(run_plensim(d, "render r5_default --out " + quoted(d / "r5")).status == 0);
    for (const char* f : {"raw.png", "calibration.xml", "truth.pfm"})
        CHECK(read_file(d / (std::string("out/input/") + f)) == read_file(d / (std::string("r5/") + f)));
}

TEST_CASE("sweep cli: an intact staged frame of the embedded scene is used as it is", "[sweep]") {
    TempDir d("stagedintact");
    const std::string s = small_sweep(d, "");   // writes design.yaml
    write_file(s, "base: design.yaml\naxes:\n  plen_module.memory.max_burst_beats: [16]\n");   // the embedded scene
    REQUIRE(run_plensim(d, "render r5_default --out " + quoted(d / "out/input")).status == 0);
    const auto staged_at = fs::last_write_time(d / "out/input/raw.png");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out"));
    CHECK(r.status == 0);
    CHECK(r.err.find("staged") == std::string::npos);
    CHECK(fs::last_write_time(d / "out/input/raw.png") == staged_at);
}

TEST_CASE("sweep cli: a --truth given with the embedded scene is the points' truth, not the staged scene's", "[sweep]") {
    TempDir d("embedded_truth");
    const std::string s = small_sweep(d, "");   // writes design.yaml
    write_file(s, "base: design.yaml\naxes:\n  plen_module.memory.max_burst_beats: [16]\nmetrics: [input.truth]\n");
    // A truth of the embedded frame's size: the scene's own, copied (what the sweep identity hashes).
    REQUIRE(run_plensim(d, "render r5_default --out " + quoted(d / "r5")).status == 0);
    fs::copy_file(d / "r5/truth.pfm", d / "my_truth.pfm");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --truth " + quoted(d / "my_truth.pfm") + " --out " + quoted(d / "out"));
    REQUIRE(r.status == 0);
    const std::vector<nlohmann::json> rows = jsonl_rows(d / "out/results.jsonl");
    REQUIRE(rows.size() == 1);
    CHECK(rows[0]["input.truth"] == d / "my_truth.pfm");   // report.json's input, from run --truth
}

TEST_CASE("sweep cli: a missing design in the axis 'base' is an error naming the sweep file's line and the design", "[sweep]") {
    TempDir d("designs_missing");
    const RunResult r = refused_sweep(d, "s.yaml", "axes:\n  base: [nowhere.yaml]\n");
    CHECK(r.err.find((d / "s.yaml") + ":2: axis 'base': ") != std::string::npos);
    CHECK(r.err.find(d / "nowhere.yaml") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
}

TEST_CASE("sweep cli: every shipped sweep file parses and its designs load (--dry-run)", "[sweep]") {
    TempDir d("shipped");
    std::size_t files = 0;
    for (const auto& entry : fs::directory_iterator(std::string(PLENSIM_SOURCE_DIR) + "/configs/sweeps")) {
        if (entry.path().extension() != ".yaml") continue;
        ++files;
        INFO(entry.path().string());
        const RunResult r = run_plensim(d, "sweep " + quoted(entry.path().string()) + " --out " + quoted(d / "out") + " --dry-run");
        CHECK(r.status == 0);
        CHECK(r.err.empty());
        CHECK_FALSE(r.out.empty());
        // No point's design is refused, but for the two that buffer_partition.yaml ships as examples
        // of a failing point (C0 = 100 with factors 8 and 16, which do not divide it).
        std::size_t fails = 0;
        for (std::size_t at = r.out.find("# fails: "); at != std::string::npos; at = r.out.find("# fails: ", at + 1)) ++fails;
        CHECK(fails == (entry.path().filename() == "buffer_partition.yaml" ? 2u : 0u));
    }
    CHECK(files >= 9);   // configs/sweeps/ ships nine example sweeps
}

TEST_CASE("sweep cli: a dry run marks the points whose design the model refuses, naming the sweep file's line", "[sweep]") {
    TempDir d("dry_refused");
    const std::string s = small_sweep(d, "axes:\n  plen_module.best_match.buffer_slices: [96, 100]\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --dry-run");
    REQUIRE(r.status == 0);
    // 96 is a multiple of the test design's 8-slice banks, 100 is not
    const std::string second = r.out.substr(r.out.find("\n1 "));
    CHECK(r.out.substr(0, r.out.find('\n')).find("# fails") == std::string::npos);
    CHECK(second.find("# fails: " + s + ":4: key 'plen_module.best_match.buffer_slices'") != std::string::npos);
}

TEST_CASE("sweep cli: a dry run marks a point too large for the device, naming the line of the axis that made it so", "[sweep]") {
    TempDir d("dry_too_large");
    // As in the run above: 96 x 128 banks on the small scene, at least 12288 BRAM_18K
    const std::string s = small_sweep(d, "set:\n  plen_module.best_match.buffer_partition_slices_factor: 96\n"
                                         "axes:\n  plen_module.best_match.buffer_partition_positions_factor: [8, 128]\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --dry-run");
    REQUIRE(r.status == 0);
    CHECK(r.out.substr(0, r.out.find('\n')).find("# fails") == std::string::npos);
    CHECK(r.out.find("# fails: " + s + ":6: key 'plen_module.best_match.buffer_partition_positions_factor': the design's buffers need") !=
          std::string::npos);
}

TEST_CASE("sweep cli: a dry run of one shard of a sweep of nearly 10^7 points takes the shard's memory, not the sweep's", "[sweep]") {
    TempDir d("huge");
    // 64 x 256 x 600 = 9830400 points; the shard holds 99 of them. Listing every point took 6 GB.
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_outstanding: {from: 1, to: 64, step: 1}\n"
                                         "  hp_port.afi_request_latency_cycles: {from: 0, to: 255, step: 1}\n"
                                         "  ddr4_controller.trefi_ns: {from: 3900, to: 4499, step: 1}\n");
    const std::string out = d / "dry.txt";
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        ::setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1);
        std::freopen(out.c_str(), "w", stdout);
        ::execl(PLENSIM_EXE, PLENSIM_EXE, "sweep", s.c_str(), "--dry-run", "--shard", "0/100000", (char*)nullptr);
        ::_exit(127);
    }
    int st = 0;
    struct rusage usage {};
    REQUIRE(::wait4(pid, &st, 0, &usage) == pid);
    CHECK(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 0);
    CHECK(count_lines(out) == 99);
    CHECK(read_file(out).find("\n9800000 ") != std::string::npos);
    CHECK(usage.ru_maxrss < 512 * 1024);   // KiB
}

TEST_CASE("sweep cli: --shard takes N up to the point limit", "[sweep]") {
    TempDir d("manyshards");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " --shard 1/2000000");
    CHECK(r.status == 0);
    CHECK(r.out.find(": 1 rows (1 ok)") != std::string::npos);
    const RunResult over = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out2") + " --shard 0/10000001");
    CHECK(over.status == 2);
    CHECK(over.err.find("--shard: expected K/N with 0 <= K < N <= 10000000") != std::string::npos);
}

TEST_CASE("sweep cli: after a change of the constraints the old rows are not resumed", "[sweep]") {
    TempDir d("constraints");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " -j 2").status == 0);
    // The old rows were judged without the constraint; resumed, they would pass it unseen.
    write_file(s, read_file(s) + "constraints: ['execution_time_ms < 0.001']\n");
    check_resume_refused(d, s, d / "out", "holds rows of another sweep, which differs in its constraints");
}

TEST_CASE("sweep cli: after a change of the input image the old rows are not resumed", "[sweep]") {
    TempDir d("otherimage");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " -j 2").status == 0);
    REQUIRE(run_plensim(d, "render rotated_noninteger --out " + quoted(d / "small")).status == 0);   // same paths, other frame
    check_resume_refused(d, s, d / "out", "differs in its input frame");
}

TEST_CASE("sweep cli: a misspelt axis key stops the sweep before any point runs", "[sweep]") {
    TempDir d("badkey");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beatz: [8, 16]\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out"));
    CHECK(r.status == 2);
    // the axis key's line, where the run would say "<command line>"
    CHECK(r.err.find("sweep.yaml:4: unknown key 'plen_module.memory.max_burst_beatz'") != std::string::npos);
    CHECK(r.err.find("<command line>") == std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(d / "out"));
}

TEST_CASE("sweep cli: a misspelt set key stops the sweep at that key's line, not the first axis's", "[sweep]") {
    TempDir d("badsetkey");
    // lines 3-4: the axis; 5-6: `set` with the misspelt key on line 6
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\nset:\n"
                                         "  plen_module.best_match.early_terminaton: exit\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out"));
    CHECK(r.status == 2);
    CHECK(r.err.find("sweep.yaml:6: unknown key 'plen_module.best_match.early_terminaton'") != std::string::npos);
    CHECK(r.err.find("<command line>") == std::string::npos);
    CHECK_FALSE(fs::exists(d / "out"));
}

TEST_CASE("sweep cli: a missing input image stops the sweep before any point runs", "[sweep]") {
    TempDir d("noimage");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " --image " +
                                           quoted(d / "nothere.png") + " --calib " + quoted(d / "small/calibration.xml"));
    CHECK(r.status == 2);
    CHECK(r.err.find("nothere.png") != std::string::npos);
    CHECK_FALSE(fs::exists(d / "out"));
}

TEST_CASE("sweep cli: a bad image the sweep file names is refused at the sweep file's line", "[sweep]") {
    const TempDir d("bad_input_image");
    (void)small_sweep(d, "");   // renders small/ and writes design.yaml
    write_file(d / "garbled.png", "not an image");
    // line 2: input, line 3: its image, line 4: its calibration
    check_sweep_file_refused(d, "garbled.yaml",
                             "base: design.yaml\ninput:\n  image: garbled.png\n  calib: small/calibration.xml\n"
                             "axes:\n  plen_module.memory.max_outstanding: [4]\n",
                             "plensim: error: " + (d / "garbled.yaml") + ":3: input.image: " + (d / "garbled.png") +
                                 ": cannot decode image (corrupt or unsupported format)\n");
}

TEST_CASE("sweep cli: a calibration whose path begins with the image's is refused at the calibration's line", "[sweep]") {
    const TempDir d("prefix_paths");
    (void)small_sweep(d, "");
    fs::copy_file(d / "small/raw.png", d / "frame.png");
    check_sweep_file_refused(d, "prefix.yaml",
                             "base: design.yaml\ninput:\n  image: frame.png\n  calib: frame.png.xml\n"
                             "axes:\n  plen_module.memory.max_outstanding: [4]\n",
                             "plensim: error: " + (d / "prefix.yaml") + ":4: input.calib: " + (d / "frame.png.xml") +
                                 ": calibration file does not exist\n");
}

TEST_CASE("sweep cli: a set: key that gives a section one value is refused at its line", "[sweep]") {
    const TempDir d("section_set");
    (void)small_sweep(d, "");
    const std::string error = [&] {
        const std::string sweep = d / "section_set.yaml";
        write_file(sweep, "base: design.yaml\ninput: {image: small/raw.png, calib: small/calibration.xml}\nset:\n  plen_module.memory: 4\n"
                          "axes:\n  ddr4_controller.cl_cycles: [15]\n");
        const RunResult r = run_plensim(d, "sweep " + quoted(sweep) + " --out " + quoted(d / "out"));
        CHECK(r.status == 2);
        CHECK_FALSE(fs::exists(d / "out"));
        return r.err;
    }();
    INFO(error);
    CHECK(error.rfind("plensim: error: " + (d / "section_set.yaml") + ":4: key 'plen_module.memory': cannot override a section with a value", 0) == 0);
}

TEST_CASE("sweep cli: an axis value of the wrong shape beside good ones fails its own point, the others run", "[sweep]") {
    TempDir d("shape_value");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [{a: 1}, 8]\n");
    const std::vector<nlohmann::json> rows = swept_rows(d, s, 2);
    CHECK(rows[0]["status"] == "failed");
    CHECK(rows[0]["error"].get<std::string>().find("sweep.yaml:4: key 'plen_module.memory.max_burst_beats': cannot override a value with a section") !=
          std::string::npos);
    CHECK(rows[1]["status"] == "ok");
}

TEST_CASE("sweep cli: a missing calibration the sweep file names is refused at the sweep file's line", "[sweep]") {
    const TempDir d("missing_input_calib");
    (void)small_sweep(d, "");
    check_sweep_file_refused(d, "nocalib.yaml",
                             "base: design.yaml\ninput:\n  image: small/raw.png\n  calib: small/calib.xml\n"
                             "axes:\n  plen_module.memory.max_outstanding: [4]\n",
                             "plensim: error: " + (d / "nocalib.yaml") + ":4: input.calib: " + (d / "small/calib.xml") +
                                 ": calibration file does not exist\n");
}

TEST_CASE("sweep cli: merge refuses shards whose constraints differ", "[sweep]") {
    TempDir d("mergeconstraints");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s0") + " --shard 0/2").status == 0);
    write_file(s, read_file(s) + "constraints: ['bram18k <= 100']\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s1") + " --shard 1/2").status == 0);
    const RunResult r = run_plensim(d, "merge " + quoted(d / "s0") + " " + quoted(d / "s1") + " --out " + quoted(d / "m"));
    CHECK(r.status == 2);
    CHECK(r.err.find("it differs in its constraints") != std::string::npos);
    CHECK_FALSE(fs::exists(d / "m"));
}

TEST_CASE("sweep cli: merge does not write over another sweep's directory", "[sweep]") {
    TempDir d("mergevictim");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_burst_beats: [8, 16]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "s0") + " --shard 0/2").status == 0);
    write_file(d / "other.yaml", read_file(s) + "constraints: ['bram18k <= 100']\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(d / "other.yaml") + " --out " + quoted(d / "victim")).status == 0);
    const std::string victim_rows = read_file(d / "victim/results.jsonl");
    const RunResult r = run_plensim(d, "merge " + quoted(d / "s0") + " --out " + quoted(d / "victim"));
    CHECK(r.status == 2);
    CHECK(r.err.find("--out holds another sweep's results") != std::string::npos);
    CHECK(read_file(d / "victim/results.jsonl") == victim_rows);
}

TEST_CASE("sweep cli: --set is refused with where an override of every point goes, nothing written", "[sweep]") {
    const TempDir d("set_refused");
    const std::string sweep = small_sweep(d, "axes:\n  plen_module.memory.max_outstanding: [4, 16]\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(sweep) + " --out " + quoted(d / "out") + " --set plen_module.memory.max_burst_beats=8");
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: sweep: --set plen_module.memory.max_burst_beats=8: a sweep takes its overrides from the sweep "
                   "file: put it under `set:` (every point) or make it an axis\n");
    CHECK_FALSE(fs::exists(d / "out"));
}

TEST_CASE("sweep cli: --image and --calib replace the sweep file's whole input, its truth included", "[sweep]") {
    // The file's truth (here 8 x 8, its own frame's) once stayed beside a frame from the command
    // line and refused it: "ground truth is 8x8, image is 160x128".
    const TempDir d("frame_from_command_line");
    (void)small_sweep(d, "");   // renders small/ (160 x 128) and writes design.yaml
    write_file(d / "tiny.pfm", "Pf\n8 8\n-1.0\n" + std::string(8 * 8 * 4, '\0'));
    const std::string sweep = d / "own_frame.yaml";
    write_file(sweep, "base: design.yaml\ninput: {image: small/raw.png, calib: small/calibration.xml, truth: tiny.pfm}\n"
                      "axes:\n  plen_module.memory.max_outstanding: [4]\n");
    REQUIRE(run_plensim(d, "sweep " + quoted(sweep) + " --out " + quoted(d / "out") + " --dry-run").status == 2);
    const RunResult r = run_plensim(d, "sweep " + quoted(sweep) + " --out " + quoted(d / "out") + " --dry-run --image " +
                                           quoted(d / "small/raw.png") + " --calib " + quoted(d / "small/calibration.xml"));
    CHECK(r.status == 0);
    CHECK(r.out.rfind("0 ", 0) == 0);   // the one point listed
}

TEST_CASE("sweep cli: --image without --calib is refused in one line (the file's calibration is its own image's)", "[sweep]") {
    const TempDir d("image_without_calib");
    const std::string s = small_sweep(d, "axes:\n  plen_module.memory.max_outstanding: [4]\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(s) + " --out " + quoted(d / "out") + " --image " + quoted(d / "small/raw.png"));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + (d / "small/raw.png") + ": --image needs --calib (the RayCalibData XML of this image; the "
                                                               "sweep file's input belongs to its own image)\n");
    CHECK_FALSE(fs::exists(d / "out"));
}

TEST_CASE("sweep cli: a truth without an image names the sweep file's input key, not only run's option", "[sweep]") {
    const TempDir d("truth_without_image");
    (void)small_sweep(d, "");   // renders small/ (160 x 128) and writes design.yaml
    check_sweep_file_refused(d, "truth_only.yaml",
                             "base: design.yaml\ninput: {truth: small/truth.pfm}\naxes:\n  plen_module.memory.max_outstanding: [4]\n",
                             "plensim: error: " + (d / "truth_only.yaml") + ":2: input.truth: " + (d / "small/truth.pfm") +
                                 ": ground truth is 160x128, image is 512x512 (the embedded scene: no input.image or --image was given)\n");
}

TEST_CASE("sweep cli: a constraint on a section of the report, not a number, ends the sweep with exit 1 at its line", "[sweep]") {
    const TempDir d("constraint_on_section");
    // report.json's `stages` is an object: no point can be judged by it (line 6 of the sweep file)
    const std::string sweep = small_sweep(d, "axes:\n  plen_module.memory.max_outstanding: [4]\nconstraints:\n  - stages <= 3\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(sweep) + " --out " + quoted(d / "out") + " -j 1");
    CHECK(r.status == 1);
    CHECK(r.err.ends_with("plensim: error: " + sweep + ":6: constraint 'stages <= 3': metric 'stages' is no number in any point's "
                          "report.json (a section or a text), so it rejected every point that ran\n"));
    CHECK(fs::exists(d / "out/results.csv"));
}

TEST_CASE("sweep cli: a metric or constraint the first report lacks is named at once, with the report's keys like it", "[sweep]") {
    const TempDir d("metric_misspelt");
    const std::string sweep = small_sweep(d, "axes:\n  plen_module.memory.max_outstanding: [4]\n"
                                             "constraints:\n  - bram <= 1500\nmetrics: [power_w]\n");
    const RunResult r = run_plensim(d, "sweep " + quoted(sweep) + " --out " + quoted(d / "out") + " -j 1");
    CHECK(r.status == 1);   // the point ran; its row is rejected by the constraint it cannot evaluate
    CHECK(r.err.find("sweep: constraint 'bram <= 1500': metric 'bram' is not in point 0's report.json (its keys like it: "
                     "bram18k, bram18k_available,") != std::string::npos);
    CHECK(r.err.find("sweep: metric 'power_w' is not in point 0's report.json (its keys like it: power.ps_w, power.total_w,") !=
          std::string::npos);
    // After the last point the summary refers back to that note instead of guessing a misspelling again.
    CHECK(r.err.find("sweep: metric 'power_w' is in no point's report.json (its column is empty; the keys like it were named "
                     "above)\n") != std::string::npos);
    CHECK(r.err.find("power_w' is in no point's report.json (misspelt?)") == std::string::npos);
    // A constraint no report could judge rejected every point: the sweep is wrong, and its last line
    // says so, at the constraint's line (6) of the sweep file.
    CHECK(r.err.ends_with("plensim: error: " + sweep + ":6: constraint 'bram <= 1500': metric 'bram' is in no point's report.json, so "
                          "it rejected every point that ran (misspelt?)\n"));
    CHECK(fs::exists(d / "out/results.csv"));   // the rows are kept all the same
}
