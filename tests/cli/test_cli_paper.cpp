// plensim paper through the real executable (issue 4, deliverable 3): one Table 3 row (the final
// design, which runs in about a second) with --only, its paper.json fields, and input errors.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "tests/support/cli_process.h"

#include <nlohmann/json.hpp>

using namespace plensim;
using test::quoted;
using test::read_file;
using test::run_plensim;

TEST_CASE("paper --only writes paper.json with the model beside the paper for that row", "[cli][paper]") {
    test::TempDir tmp("paper_row", "plensim_paper_");
    const auto r = run_plensim(tmp, "paper --only 08_memory_opt.yaml -j 2 --out " + quoted(tmp / "out"));
    REQUIRE(r.status == 0);
    const nlohmann::json j = nlohmann::json::parse(read_file(tmp / "out/paper.json"));
    REQUIRE(j["rows"].size() == 1);
    const nlohmann::json& row = j["rows"][0];
    for (const char* k : {"name", "paper_ms", "model_ms", "paper_max_latency_clocks", "model_hls_estimate_clocks",
                          "model_worst_case_clocks", "paper_bram18k", "model_bram18k", "paper_dsp", "model_dsp", "fitted",
                          "model_best_match_busy_cycles", "model_best_match_stall_cycles", "model_best_match_stall_percent"})
        CHECK(row.contains(k));
    // The final design searches codes in BRAM: its best-match stage never waits for memory.
    CHECK(row["model_best_match_stall_cycles"].get<std::uint64_t>() == 0);
    // The paper's figures come from configs/paper/table3.yaml (Table 3 row 8).
    CHECK(row["name"] == "Memory_Opt.");
    CHECK(row["paper_ms"].get<double>() == Approx(27.18));
    CHECK(row["paper_bram18k"].get<int>() == 1797);
    CHECK(row["fitted"].get<bool>());
    // The model's: the same figures the row's own tests pin (tests/model/plen/test_paper_rows.cpp).
    CHECK(row["model_bram18k"].get<int>() == 1647);
    CHECK(row["model_dsp"].get<int>() == 32);
    CHECK(row["model_worst_case_clocks"].get<std::int64_t>() == 6861343);
    CHECK(row["model_ms"].get<double>() == Approx(27.032).epsilon(0.01));
    // Table 5 for the final design.
    REQUIRE(j.contains("table5"));
    CHECK(j["table5"]["paper_fps"].get<double>() == Approx(37.0));
    CHECK(j["table5"]["model_fps"].get<double>() >= 33.0);
    // The printed table puts each accuracy figure beside the paper's: Table 3 row 8 has BPR 18.45 % and
    // AbsRel 0.147 on the paper's recorded data, the model 36.78 % and 1.697 on the embedded synthetic
    // scene (docs/algorithm.md, "Where the bad pixels come from").
    CHECK(row["paper_bpr_percent"].get<double>() == Approx(18.45));
    CHECK(row["paper_abs_rel"].get<double>() == Approx(0.147));
    const std::string text = read_file(tmp / "out/paper.txt");
    CHECK(text.find("BPR % paper/model   AbsRel paper/model") != std::string::npos);
    CHECK(text.find("18.45 / 36.78       0.147 / 1.697") != std::string::npos);
}

TEST_CASE("paper with a directory that has no table3.yaml is a one-line error naming the file", "[cli][paper]") {
    test::TempDir tmp("paper_nodir", "plensim_paper_");
    const auto r = run_plensim(tmp, "paper --paper-dir " + quoted(tmp / "nothing") + " --out " + quoted(tmp / "out"));
    CHECK(r.status == 2);
    CHECK(r.err.find("table3.yaml") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(tmp / "out/paper.json"));
}

TEST_CASE("paper --only with a row file the table does not list is an error naming it", "[cli][paper]") {
    test::TempDir tmp("paper_only", "plensim_paper_");
    const auto r = run_plensim(tmp, "paper --only 09_no_such_row.yaml --out " + quoted(tmp / "out"));
    CHECK(r.status == 2);
    CHECK(r.err.find("09_no_such_row.yaml") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(tmp / "out"));
}

TEST_CASE("paper --set applies an override to every row run and records it in paper.json", "[cli][paper]") {
    test::TempDir tmp("paper_set", "plensim_paper_");
    const auto r = run_plensim(tmp, "paper --only 08_memory_opt.yaml -j 2 --set plen_module.memory.max_outstanding=1 --out " +
                                        quoted(tmp / "out"));
    REQUIRE(r.status == 0);
    const nlohmann::json j = nlohmann::json::parse(read_file(tmp / "out/paper.json"));
    CHECK(j["overrides"] == nlohmann::json::array({"plen_module.memory.max_outstanding=1"}));
    // Both runs of the row, measured and worst case, got it.
    for (const char* run : {"out/08_memory_opt/resolved_config.yaml", "out/08_memory_opt_worst_case/resolved_config.yaml"})
        CHECK(read_file(tmp / run).find("max_outstanding: 1  # <command line>") != std::string::npos);
    // One m_axi burst in flight instead of 16 slows the image stream a little: 27.038 ms, not 27.032
    // (configs/sweeps/designs.yaml measures the same point).
    CHECK(j["rows"][0]["model_ms"].get<double>() == Approx(27.038).epsilon(0.0001));
    CHECK(read_file(tmp / "out/paper.txt").rfind("overrides in every row: plen_module.memory.max_outstanding=1\n", 0) == 0);
}

TEST_CASE("paper into a directory of an earlier table shows a row that fails now as failed, not the earlier figures", "[cli][paper]") {
    test::TempDir tmp("paper_stale", "plensim_paper_");
    const std::string out = quoted(tmp / "out");
    REQUIRE(run_plensim(tmp, "paper --only 08_memory_opt.yaml -j 2 --out " + out).status == 0);
    const std::string earlier_report = read_file(tmp / "out/08_memory_opt/report.json");
    // Under a 40 KiB file size limit the row's run cannot write its 1 MiB depth.pfm and fails (paper.json,
    // about 1 KiB, is still written): the report.json the first table left must not stand for it.
    const auto r = test::run_plensim_file_limited(tmp, 40, {"paper", "--only", "08_memory_opt.yaml", "-j", "2", "--out", tmp / "out"});
    CHECK(r.status == 1);
    const nlohmann::json j = nlohmann::json::parse(read_file(tmp / "out/paper.json"));
    CHECK(j["rows"][0]["status"] == "failed");
    CHECK_FALSE(j["rows"][0].contains("model_ms"));
    CHECK_FALSE(j.contains("table5"));
    // ... nor is it lost: the failed run replaced none of the row's files, and its own log is kept beside them.
    CHECK(read_file(tmp / "out/08_memory_opt/report.json") == earlier_report);
    CHECK(read_file(tmp / "out/08_memory_opt.failed/stderr.txt").find("depth.pfm") != std::string::npos);
    // The next table whose row runs drops that log with the row it replaces.
    REQUIRE(run_plensim(tmp, "paper --only 08_memory_opt.yaml -j 2 --out " + out).status == 0);
    CHECK_FALSE(std::filesystem::exists(tmp / "out/08_memory_opt.failed"));
}

TEST_CASE("paper interrupted after a row has run leaves the earlier table whole, and the next table clears what it staged",
          "[cli][paper]") {
    // Each row's run once replaced its directory at once: Ctrl-C between the row and its worst-case
    // run left the row of the new table (max_outstanding 2) beside the earlier paper.json.
    test::TempDir tmp("paper_interrupted", "plensim_paper_");
    const std::string out = tmp / "out";
    REQUIRE(run_plensim(tmp, "paper --only 08_memory_opt.yaml -j 1 --out " + quoted(out)).status == 0);
    const std::string earlier_table = read_file(out + "/paper.json"), earlier_row = read_file(out + "/08_memory_opt/resolved_config.yaml");
    // In the background, where sh leaves SIGINT ignored, env restores its default so that plensim
    // installs its handler; the signal comes once the measured row's report is staged.
    const std::string script =
        "env --default-signal=INT " + quoted(PLENSIM_EXE) + " paper --only 08_memory_opt.yaml -j 1 --set "
        "plen_module.memory.max_outstanding=2 --out " + quoted(out) + " >/dev/null 2>&1 & pid=$!; i=0; "
        "while [ ! -f " + quoted(out + "/.paper-staging/runs/08_memory_opt/report.json") + " ] && [ $i -lt 6000 ]; do sleep 0.01; "
        "i=$((i+1)); done; kill -INT $pid; wait $pid; echo $?";
    const auto r = test::run_executable(tmp, "/bin/sh", "-c " + quoted(script));
    REQUIRE(r.out == "130\n");   // 128 + SIGINT: ended by the signal, not run to its end
    CHECK(read_file(out + "/paper.json") == earlier_table);
    CHECK(read_file(out + "/08_memory_opt/resolved_config.yaml") == earlier_row);
    // The next table into the directory finds the staged rows of the interrupted one and drops them
    // (a file planted there does not reach the row it writes).
    REQUIRE(std::filesystem::is_directory(out + "/.paper-staging/runs/08_memory_opt"));
    test::write_file(out + "/.paper-staging/runs/08_memory_opt/stale.txt", "from the interrupted table\n");
    REQUIRE(run_plensim(tmp, "paper --only 08_memory_opt.yaml -j 1 --out " + quoted(out)).status == 0);
    CHECK_FALSE(std::filesystem::exists(out + "/.paper-staging"));
    CHECK_FALSE(std::filesystem::exists(out + "/08_memory_opt/stale.txt"));
    CHECK(read_file(out + "/08_memory_opt/resolved_config.yaml") == earlier_row);
}

namespace {
// `plensim paper ARGS --out DIR/out` refused before any row runs: exit status 2, nothing written.
// Returns its stderr for the caller to check.
std::string refused_before_rows(const test::TempDir& tmp, const std::string& args) {
    const auto r = run_plensim(tmp, "paper " + args + " --out " + quoted(tmp / "out"));
    CHECK(r.status == 2);
    CHECK_FALSE(std::filesystem::exists(tmp / "out"));
    return r.err;
}
}  // namespace

TEST_CASE("paper --set with a key the model does not read is a one-line input error before any row runs", "[cli][paper]") {
    test::TempDir tmp("paper_set_bad", "plensim_paper_");
    CHECK(refused_before_rows(tmp, "--only 08_memory_opt.yaml --set plen_module.no_such_key=1") ==
          "plensim: error: <command line>: unknown key 'plen_module.no_such_key' (not read by the model; misspelled?)\n");
}

TEST_CASE("paper --set with a value every row refuses is one input error before any row runs", "[cli][paper]") {
    test::TempDir tmp("paper_set_value", "plensim_paper_");
    // hls.maxi_latency_cycles must lie in 0..1024 (model/hls/hls_config.cpp); 5000 used to give a FAILED row each
    CHECK(refused_before_rows(tmp, "--set hls.maxi_latency_cycles=5000") ==
          "plensim: error: <command line>: key 'hls.maxi_latency_cycles': expected an integer in [0, 1024], got '5000'\n");
}

TEST_CASE("paper --set that makes a row's design too large for the device is one input error before any row runs", "[cli][paper]") {
    test::TempDir tmp("paper_set_fit", "plensim_paper_");
    // 100 RAMB36 = 200 BRAM_18K, far below Memory_Opt.'s 1647: the fit check of the row's run, made up front
    const std::string err = refused_before_rows(tmp, "--only 08_memory_opt.yaml --set bram.ramb36_count=100");
    CHECK(err.find("the design's buffers need 1647 BRAM_18K") != std::string::npos);
    CHECK(err.find("the device has 200") != std::string::npos);
    CHECK(std::count(err.begin(), err.end(), '\n') == 1);
}

TEST_CASE("paper with a table figure that is not a number is an error naming its line before any row runs", "[cli][paper]") {
    test::TempDir tmp("paper_badtable", "plensim_paper_");
    const std::string dir = tmp / "paper";
    std::filesystem::copy(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper", dir, std::filesystem::copy_options::recursive);
    std::string table = read_file(dir + "/table3.yaml");
    const std::string figure = "paper_ms: 27.18,";
    REQUIRE(table.find(figure) != std::string::npos);
    table.replace(table.find(figure), figure.size(), "paper_ms: fast,");
    test::write_file(dir + "/table3.yaml", table);
    const auto r = run_plensim(tmp, "paper --paper-dir " + quoted(dir) + " --only 08_memory_opt.yaml --out " + quoted(tmp / "out"));
    CHECK(r.status == 2);
    // Row 8 is line 12 of the table (its comment header takes 3 lines, `rows:` one).
    CHECK(r.err.find("table3.yaml:12: row 8: 'paper_ms': expected a number > 0, got 'fast'") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(tmp / "out"));
}

namespace {
// A copy of configs/paper in tmp/paper whose table3.yaml one test case edits, once per refusal.
struct TableEdits {
    const test::TempDir& tmp;
    std::string dir, table;
    explicit TableEdits(const test::TempDir& t) : tmp(t), dir(t / "paper") {
        std::filesystem::copy(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper", dir, std::filesystem::copy_options::recursive);
        table = read_file(dir + "/table3.yaml");
    }
    // `plensim paper` with `from` replaced by `to` in the table: refused before any row runs (exit
    // status 2, nothing written); its stderr.
    std::string refused(const std::string& from, const std::string& to) const {
        std::string edited = table;
        REQUIRE(edited.find(from) != std::string::npos);
        edited.replace(edited.find(from), from.size(), to);
        test::write_file(dir + "/table3.yaml", edited);
        const auto r = run_plensim(tmp, "paper --paper-dir " + quoted(dir) + " --only 08_memory_opt.yaml --out " + quoted(tmp / "out"));
        CHECK(r.status == 2);
        CHECK_FALSE(std::filesystem::exists(tmp / "out"));
        return r.err;
    }
};
}  // namespace

TEST_CASE("paper with a table whose rows or final design do not fit together is an error naming its line", "[cli][paper]") {
    test::TempDir tmp("paper_table_rows", "plensim_paper_");
    const TableEdits edits(tmp);
    const std::string& dir = edits.dir;
    auto refused = [&](const std::string& from, const std::string& to) { return edits.refused(from, to); };
    // Table 5's design (line 14) must be a row: a misspelt one would drop Table 5 without a word
    CHECK(refused("  file: 08_memory_opt.yaml", "  file: 09_nosuch.yaml") ==
          "plensim: error: " + dir + "/table3.yaml:14: final: file '09_nosuch.yaml' is not one of the rows' files\n");
    // a row listed twice (row 7 at line 11 made a second Memory_Opt.) would run twice into one directory
    CHECK(refused("{file: 07_hamm_distance.yaml", "{file: 08_memory_opt.yaml") ==
          "plensim: error: " + dir + "/table3.yaml:12: row file '08_memory_opt.yaml' is listed twice (first at line 11)\n");
    // a row file that does not exist, also when --only leaves that row out
    CHECK(refused("{file: 07_hamm_distance.yaml", "{file: 07_nosuch.yaml") ==
          "plensim: error: " + dir + "/table3.yaml:11: row file '07_nosuch.yaml' is not a file in " + dir + "\n");
}

TEST_CASE("paper refuses a table figure that is no published figure: zero, negative, not a number, misspelt or given twice",
          "[cli][paper]") {
    test::TempDir tmp("paper_table_figures", "plensim_paper_");
    const TableEdits edits(tmp);
    const std::string& dir = edits.dir;
    auto refused = [&](const std::string& from, const std::string& to) { return edits.refused(from, to); };
    const std::string at = "plensim: error: " + dir + "/table3.yaml:12: row 8: ";   // row 8 is line 12
    // The % errors divide by the paper's figure: 0 would print an error of 0.0 %.
    CHECK(refused("paper_ms: 27.18,", "paper_ms: 0,") == at + "'paper_ms': expected a number > 0, got '0'\n");
    CHECK(refused("paper_ms: 27.18,", "paper_ms: -27,") == at + "'paper_ms': expected a number > 0, got '-27'\n");
    CHECK(refused("paper_ms: 27.18,", "paper_ms: .nan,") == at + "'paper_ms': expected a number > 0, got '.nan'\n");
    CHECK(refused("paper_dsp: 272,", "paper_dsp: -1,") == at + "'paper_dsp': expected an integer >= 0, got '-1'\n");
    // A misspelt key would leave the figure it meant missing or unused.
    CHECK(refused("paper_ms: 27.18,", "paper_ms: 27.18, extra: 1,").rfind(at + "unknown key 'extra' (the keys: file, name,", 0) == 0);
    CHECK(refused("paper_ms: 27.18,", "paper_ms: 27.18, [a]: 1,") == at + "keys must be plain names\n");
    // yaml-cpp alone keeps one of two equal keys without a word.
    CHECK(refused("paper_ms: 27.18,", "paper_ms: 27.18, paper_ms: 30,") ==
          "plensim: error: " + dir + "/table3.yaml:12: duplicate key 'paper_ms' (first at line 12)\n");
}

TEST_CASE("paper refuses a row name or file that is null, empty or too long, and a figure too small to divide by", "[cli][paper]") {
    test::TempDir tmp("paper_table_text", "plensim_paper_");
    const TableEdits edits(tmp);
    const std::string& dir = edits.dir;
    auto refused = [&](const std::string& from, const std::string& to) { return edits.refused(from, to); };
    const std::string at = "plensim: error: " + dir + "/table3.yaml:12: row 8: ";   // row 8 is line 12
    // `file: ~` read as the text "null", and an empty name ran as a row called "null" or "".
    CHECK(refused("{file: 08_memory_opt.yaml,", "{file: ~,") == at + "'file': expected a non-empty string\n");
    CHECK(refused("name: \"Memory_Opt.\"", "name: ") == at + "'name': expected a non-empty string\n");
    CHECK(refused("name: \"Memory_Opt.\"", "name: \"\"") == at + "'name': expected a non-empty string, got ''\n");
    // 101 characters: the row's line of paper.txt would lose its figures
    CHECK(refused("name: \"Memory_Opt.\"", "name: " + std::string(101, 'm')) ==
          at + "'name': at most 100 characters (it heads the row's line of the table), got 101\n");
    // characters, not bytes: 60 two-byte characters are 60
    CHECK(refused("name: \"Memory_Opt.\"", "name: " + [] { std::string d; for (int i = 0; i < 101; ++i) d += "\u03b4"; return d; }()) ==
          at + "'name': at most 100 characters (it heads the row's line of the table), got 101\n");
    // > 0, yet the model's % error against it would be infinite (paper.json null)
    CHECK(refused("paper_ms: 27.18,", "paper_ms: 1e-320,") ==
          at + "'paper_ms': expected a number of at least 1e-06 (a published figure), got '1e-320'\n");
    // a figure tagged as text is text, as a quoted one is
    CHECK(refused("paper_ms: 27.18,", "paper_ms: !!str 27.18,") ==
          at + "'paper_ms': expected a number > 0, got the quoted text \"27.18\" (write it without quotes)\n");
}

TEST_CASE("paper reports an empty row of the table at its dash's line", "[cli][paper]") {
    test::TempDir tmp("paper_table_empty_row", "plensim_paper_");
    const TableEdits edits(tmp);
    // An empty item before row 8 (line 12) becomes row 8; yaml-cpp marks it at the next dash, 3 lines on.
    CHECK(edits.refused("  - {file: 08_memory_opt.yaml", "  -   # to be filled in\n\n  # the final design\n  - {file: 08_memory_opt.yaml") ==
          "plensim: error: " + edits.dir + "/table3.yaml:12: row 8: expected a mapping\n");
}

TEST_CASE("paper runs a row whose file the table gives as an absolute path", "[cli][paper]") {
    test::TempDir tmp("paper_absolute_row", "plensim_paper_");
    const TableEdits edits(tmp);
    // the rows include ../platform/: beside the copied paper directory, as in configs/
    std::filesystem::copy(std::string(PLENSIM_SOURCE_DIR) + "/configs/platform", tmp / "platform", std::filesystem::copy_options::recursive);
    std::string edited = edits.table;
    const std::string row = "{file: 08_memory_opt.yaml,", final_row = "  file: 08_memory_opt.yaml";
    const std::string absolute = std::filesystem::absolute(edits.dir + "/08_memory_opt.yaml").string();
    edited.replace(edited.find(row), row.size(), "{file: " + absolute + ",");
    edited.replace(edited.find(final_row), final_row.size(), "  file: " + absolute);
    test::write_file(edits.dir + "/table3.yaml", edited);
    // it joined the text to the paper directory: "cannot open 'DIR//tmp/.../08_memory_opt.yaml'"
    const auto r = run_plensim(tmp, "paper --paper-dir " + quoted(edits.dir) + " --only " + quoted(absolute) + " --out " +
                                        quoted(tmp / "out"));
    INFO(r.err);
    CHECK(r.status == 0);
    const nlohmann::json table = nlohmann::json::parse(read_file(tmp / "out/paper.json"));
    REQUIRE(table["rows"].size() == 1);
    CHECK(table["rows"][0]["status"] == "ok");
}

TEST_CASE("paper with an empty --paper-dir is an error, not a look for /table3.yaml", "[cli][paper]") {
    test::TempDir tmp("paper_empty_dir", "plensim_paper_");
    const auto r = run_plensim(tmp, "paper --paper-dir '' --out " + quoted(tmp / "out"));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: --paper-dir: empty; give the directory with table3.yaml and the row designs\n");
}

TEST_CASE("paper takes two spellings of one row file, or two rows of one name or one output directory, as a table error",
          "[cli][paper]") {
    test::TempDir tmp("paper_table_spellings", "plensim_paper_");
    const TableEdits edits(tmp);
    const std::string& dir = edits.dir;
    auto refused = [&](const std::string& from, const std::string& to) { return edits.refused(from, to); };
    // ./08_memory_opt.yaml is row 8's file (line 12): once two rows, run into one directory.
    CHECK(refused("{file: 07_hamm_distance.yaml", "{file: ./08_memory_opt.yaml") ==
          "plensim: error: " + dir + "/table3.yaml:12: row file '08_memory_opt.yaml' is listed twice (first at line 11)\n");
    // Another directory's 08_memory_opt.yaml would run into the same DIR/08_memory_opt.
    std::filesystem::create_directories(dir + "/other");
    std::filesystem::copy_file(dir + "/08_memory_opt.yaml", dir + "/other/08_memory_opt.yaml");
    CHECK(refused("{file: 07_hamm_distance.yaml", "{file: other/08_memory_opt.yaml") ==
          "plensim: error: " + dir + "/table3.yaml:12: row file '08_memory_opt.yaml' writes its outputs to '08_memory_opt', as the row "
          "file at line 11 does\n");
    // ... and so would a row whose name is another's worst-case run, or the table's own staging.
    CHECK(refused("{file: 07_hamm_distance.yaml", "{file: 08_memory_opt_worst_case.yaml") ==
          "plensim: error: " + dir + "/table3.yaml:12: row file '08_memory_opt.yaml' writes its outputs to '08_memory_opt_worst_case', "
          "as the row file at line 11 does\n");
    CHECK(refused("{file: 07_hamm_distance.yaml", "{file: .paper-staging.yaml") ==
          "plensim: error: " + dir + "/table3.yaml:11: row file '.paper-staging.yaml' writes its outputs to '.paper-staging', as "
          "plensim paper itself does\n");
    // Two rows of one name would be two lines of the printed table no reader could tell apart.
    CHECK(refused("name: \"Hamm_Distance\"", "name: \"Memory_Opt.\"") ==
          "plensim: error: " + dir + "/table3.yaml:12: row name 'Memory_Opt.' is given twice (first at line 11)\n");
    // Table 5's design named by another spelling of its row file is that row.
    test::write_file(dir + "/table3.yaml", [&] {
        std::string t = edits.table;
        t.replace(t.find("  file: 08_memory_opt.yaml"), 26, "  file: ./08_memory_opt.yaml");
        return t;
    }());
    std::filesystem::remove_all(dir + "/other");
    std::filesystem::copy(std::string(PLENSIM_SOURCE_DIR) + "/configs/platform", tmp / "platform",   // the rows include ../platform
                          std::filesystem::copy_options::recursive);
    const auto r = run_plensim(tmp, "paper --paper-dir " + quoted(dir) + " --only 08_memory_opt.yaml --out " + quoted(tmp / "out"));
    CHECK(r.status == 0);
    CHECK(nlohmann::json::parse(read_file(tmp / "out/paper.json")).contains("table5"));
}

TEST_CASE("paper refuses a quoted table figure and checks Table 5's PC and Jetson figures, when given, like the FPGA's", "[cli][paper]") {
    test::TempDir tmp("paper_table_quoted", "plensim_paper_");
    const TableEdits edits(tmp);
    const std::string& dir = edits.dir;
    auto refused = [&](const std::string& from, const std::string& to) { return edits.refused(from, to); };
    CHECK(refused("paper_ms: 27.18,", "paper_ms: \"27.18\",") ==
          "plensim: error: " + dir + "/table3.yaml:12: row 8: 'paper_ms': expected a number > 0, got the quoted text \"27.18\" (write it "
          "without quotes)\n");
    CHECK(refused("fitted: true}\nfinal", "fitted: \"true\"}\nfinal") ==
          "plensim: error: " + dir + "/table3.yaml:12: row 8: 'fitted': expected true or false, got the quoted text \"true\" (write it "
          "without quotes)\n");
    CHECK(refused("paper_luts: 29412,", "paper_luts: many,") ==
          "plensim: error: " + dir + "/table3.yaml:12: row 8: 'paper_luts': expected an integer >= 0, got 'many'\n");
    CHECK(refused("pc: {ms: 88,", "pc: {ms: slow,") ==
          "plensim: error: " + dir + "/table3.yaml:19: final.pc: 'ms': expected a number > 0, got 'slow'\n");
    CHECK(refused("jetson_xavier_nx: {ms: 34,", "jetson_xavier_nx: {ms: 34, watts: 2,") ==
          "plensim: error: " + dir + "/table3.yaml:20: final.jetson_xavier_nx: unknown key 'watts' (the keys: ms, fps, power_w, fps_per_w)\n");
}

TEST_CASE("paper --only takes a path to the row file as well as its name in the table", "[cli][paper]") {
    test::TempDir tmp("paper_only_path", "plensim_paper_");
    const auto r = run_plensim(tmp, "paper --only " + quoted(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/08_memory_opt.yaml") +
                                        " --out " + quoted(tmp / "out"));
    REQUIRE(r.status == 0);
    const nlohmann::json j = nlohmann::json::parse(read_file(tmp / "out/paper.json"));
    REQUIRE(j["rows"].size() == 1);
    CHECK(j["rows"][0]["name"] == "Memory_Opt.");
    // Table 5 beside the paper's other platforms (configs/paper/table3.yaml, final).
    CHECK(j["table5"]["paper_pc"]["ms"].get<double>() == Approx(88));
    CHECK(j["table5"]["paper_jetson_xavier_nx"]["fps_per_w"].get<double>() == Approx(2.19));
}

TEST_CASE("paper with a row design the model cannot read is a one-line error before any row runs", "[cli][paper]") {
    test::TempDir tmp("paper_badrow", "plensim_paper_");
    const std::string dir = tmp / "paper";
    std::filesystem::copy(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper", dir, std::filesystem::copy_options::recursive);
    // The rows include ../platform/*.yaml.
    std::filesystem::copy(std::string(PLENSIM_SOURCE_DIR) + "/configs/platform", tmp / "platform",
                          std::filesystem::copy_options::recursive);
    std::string row = read_file(dir + "/08_memory_opt.yaml");
    REQUIRE(row.find("\nplen_module:\n") != std::string::npos);
    row.replace(row.find("\nplen_module:\n"), 14, "\nplen_module:\n  bogus_knob: 1\n");
    test::write_file(dir + "/08_memory_opt.yaml", row);
    const auto r = run_plensim(tmp, "paper --paper-dir " + quoted(dir) + " --only 08_memory_opt.yaml --out " + quoted(tmp / "out"));
    CHECK(r.status == 2);
    CHECK(r.err.find("08_memory_opt.yaml") != std::string::npos);
    CHECK(r.err.find("unknown key 'plen_module.bogus_knob'") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(tmp / "out"));
}

TEST_CASE("paper into a directory another plensim command holds is refused in one line, nothing written", "[cli][paper]") {
    test::TempDir tmp("paper_locked", "plensim_paper_");
    std::filesystem::create_directories(tmp / "out");
    // What a running sweep, merge or paper holds on its --out (apps/sweep/dir_lock.h).
    const int fd = ::open((tmp / "out").c_str(), O_RDONLY | O_DIRECTORY);
    REQUIRE(fd >= 0);
    REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
    const auto r = run_plensim(tmp, "paper --only 08_memory_opt.yaml --out " + quoted(tmp / "out"));
    ::close(fd);
    CHECK(r.status == 2);
    CHECK(r.err.find("out: another plensim command is writing this directory") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(std::filesystem::is_empty(tmp / "out"));
}

TEST_CASE("paper whose row directory another command is writing is refused before any row runs", "[cli][paper]") {
    test::TempDir tmp("paper_row_locked", "plensim_paper_");
    // An earlier table's row directory, which a `plensim run --out out/08_memory_opt` is writing now.
    std::filesystem::create_directories(tmp / "out/08_memory_opt");
    const int fd = ::open((tmp / "out/08_memory_opt").c_str(), O_RDONLY | O_DIRECTORY);
    REQUIRE(fd >= 0);
    REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
    const auto r = run_plensim(tmp, "paper --only 08_memory_opt.yaml --out " + quoted(tmp / "out"));
    ::close(fd);
    CHECK(r.status == 2);
    CHECK(r.err.find("out/08_memory_opt: another plensim command is writing this directory") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(std::filesystem::is_empty(tmp / "out/08_memory_opt"));   // the other command's directory, untouched
    // nothing staged: the row directory is all there is
    CHECK(std::distance(std::filesystem::directory_iterator(tmp / "out"), std::filesystem::directory_iterator()) == 1);
}

TEST_CASE("paper refuses to replace a row directory that another command made and locked while the table ran", "[cli][paper]") {
    test::TempDir tmp("paper_row_locked_later", "plensim_paper_");
    // Once the row runs in the staging directory (past the table's own start), another command
    // makes out/08_memory_opt and holds its lock (flock(1), as a `plensim run --out` there would)
    // until the table has ended; the table's commit must not move that directory away.
    const std::string script =
        std::string("\"") + PLENSIM_EXE + "\" paper --only 08_memory_opt.yaml --out out 2>paper.err & p=$!; "
        "while [ ! -d out/.paper-staging/runs/08_memory_opt ]; do sleep 0.02; done; "
        "mkdir out/08_memory_opt && touch out/08_memory_opt/mine && "
        "flock -n out/08_memory_opt sh -c \"while kill -0 $p 2>/dev/null; do sleep 0.05; done\"; "
        "wait $p; echo paper=$?";
    const auto r = test::run_executable(tmp, "/bin/sh", "-c " + quoted(script), tmp.path.string());
    CHECK(r.out == "paper=2\n");
    CHECK(test::read_file(tmp / "paper.err").find("out/08_memory_opt: another plensim command is writing this directory") !=
          std::string::npos);
    CHECK(std::filesystem::exists(tmp / "out/08_memory_opt/mine"));   // the other command's directory, where it was
    CHECK_FALSE(std::filesystem::exists(tmp / "out/paper.json"));      // and no table half committed
}

TEST_CASE("paper reports the order of speed step by step and names the steps where the model differs", "[cli][paper]") {
    // Three rows made from the final design (each about a second): A leaves the target loop at the
    // early-termination stop (16.42 ms on the embedded scene, docs/paper.md row 8), B and C keep the
    // fixed trip count (27.03 ms). The table says B is faster than A and C the same as B, so the model
    // agrees with the second step and not with the first.
    test::TempDir tmp("paper_order", "plensim_paper_");
    const std::string dir = tmp / "paper";
    std::filesystem::create_directories(dir);
    const std::string final_row = quoted(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/08_memory_opt.yaml");
    test::write_file(dir + "/a.yaml", "include: " + final_row + "\nplen_module:\n  best_match:\n    early_termination: exit\n");
    test::write_file(dir + "/b.yaml", "include: " + final_row + "\n");
    test::write_file(dir + "/c.yaml", "include: " + final_row + "\n");
    const std::string figures = "paper_max_latency_clocks: 1e7, paper_bpr_percent: 18, paper_abs_rel: 0.15, paper_bram18k: 1797, "
                                "paper_dsp: 272, fitted: false}\n";
    test::write_file(dir + "/table3.yaml", "rows:\n  - {file: a.yaml, name: A, paper_ms: 30, " + figures +
                                               "  - {file: b.yaml, name: B, paper_ms: 20, " + figures +
                                               "  - {file: c.yaml, name: C, paper_ms: 20, " + figures +
                                               "final: {file: c.yaml, paper_ms: 27, paper_fps: 37, paper_power_w: 7.1, paper_fps_per_w: 5.21}\n");
    const auto r = run_plensim(tmp, "paper --paper-dir " + quoted(dir) + " -j 2 --out " + quoted(tmp / "out"));
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("Order of speed, each row against the one before: as in the paper in 1 of 2 steps "
                     "(not: B against A: paper faster, model slower)\n") != std::string::npos);
    const nlohmann::json j = nlohmann::json::parse(read_file(tmp / "out/paper.json"));
    REQUIRE(j["order_of_speed"].size() == 2);
    CHECK(j["order_of_speed"][0] == nlohmann::json({{"row", "B"}, {"previous", "A"}, {"paper", "faster"}, {"model", "slower"}, {"agrees", false}}));
    CHECK(j["order_of_speed"][1] == nlohmann::json({{"row", "C"}, {"previous", "B"}, {"paper", "the same"}, {"model", "the same"}, {"agrees", true}}));
}
