// plensim run through the real executable: outputs, the functional cache, input errors.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <csignal>
#include <sstream>

#include "tests/support/cli_process.h"

#include <nlohmann/json.hpp>
#include <algorithm>

#include "kernels/scenes.h"
#include "kernels/synth_camera.h"

using namespace plensim;
using test::quoted;
using test::read_file;
using test::write_file;
using test::run_plensim;

namespace {

struct Small {
    test::TempDir tmp;
    std::string args;
    explicit Small(const std::string& tag) : tmp(tag, "plensim_run_") {
        write_rendered_scene(render_scene(builtin_scene("small")), tmp / "scene");
        args = "--image " + quoted(tmp / "scene/raw.png") + " --calib " + quoted(tmp / "scene/calibration.xml") +
               " --truth " + quoted(tmp / "scene/truth.pfm");
    }
};

nlohmann::json report_of(const std::string& dir) { return nlohmann::json::parse(read_file(dir + "/report.json")); }

// `plensim run` on the small scene with one bad `--set` assignment: exit status 2 and no report
// written. The caller checks what the error says.
test::RunResult run_refused(const Small& s, const std::string& assignment) {
    const auto r = run_plensim(s.tmp, "run " + s.args + " --set " + assignment + " --out " + quoted(s.tmp / "out"));
    CHECK(r.status == 2);
    CHECK_FALSE(std::filesystem::exists(s.tmp / "out/report.json"));
    return r;
}

// `plensim run` on the small scene with command-line options it refuses before the run: exit status
// 2 and no output directory. Returns stderr, for the caller to check what it says.
std::string refused_run(const Small& s, const std::string& options) {
    const auto r = run_plensim(s.tmp, "run " + s.args + " " + options + " --out " + quoted(s.tmp / "out"));
    CHECK(r.status == 2);
    CHECK_FALSE(std::filesystem::exists(s.tmp / "out"));
    return r.err;
}

}  // namespace

TEST_CASE("run writes the report, the resolved configuration and the depth maps", "[cli][run]") {
    Small s("outputs");
    const auto r = run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "out"));
    REQUIRE(r.status == 0);
    for (const char* f : {"report.json", "report.txt", "resolved_config.yaml", "depth.pfm", "depth.png"})
        CHECK(std::filesystem::exists(s.tmp / (std::string("out/") + f)));
    const nlohmann::json rep = report_of(s.tmp / "out");
    CHECK(rep["depth"]["golden_equal"].get<bool>());
    CHECK(read_file(s.tmp / "out/resolved_config.yaml").find("plen_module:") != std::string::npos);
}

TEST_CASE("run of a resolved_config.yaml keeps the banking fall-back's note at the design's own line", "[cli][run]") {
    // A 7 x 7 census window: the paper's 23 x 32 banks do not fit the small scene's buffer, so
    // final.yaml:18 (buffer_partition_fallback_auto) banks it as auto does; the reloaded resolved
    // configuration named its own line instead before 2026-12-25
    Small s("fallback_reload");
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --report-only --set plen_module.algorithm.census_window=7 --out " + quoted(s.tmp / "first"))
                .status == 0);
    REQUIRE(run_plensim(s.tmp, "run " + quoted(s.tmp / "first/resolved_config.yaml") + " " + s.args + " --report-only --out " +
                                   quoted(s.tmp / "again"))
                .status == 0);
    const nlohmann::json first = report_of(s.tmp / "first"), again = report_of(s.tmp / "again");
    CHECK(again["design"]["config_hash"] == first["design"]["config_hash"]);
    CHECK(again["design_notes"] == first["design_notes"]);
    const std::string notes = first["design_notes"].dump();
    CHECK(notes.find("configs/designs/final.yaml:18: key 'plen_module.best_match.buffer_partition_fallback_auto'") != std::string::npos);
}

TEST_CASE("run names the part of a fixed point too wide in all that the command line set, not the one a row file sets", "[cli][run]") {
    // final.yaml inherits Q8.8 from 07_hamm_distance.yaml; 24 integer bits make 32 > 30
    Small s("fixed_too_wide");
    const auto r = run_refused(s, "plen_module.algorithm.fixed_integer_bits=24");
    CHECK(r.err == "plensim: error: <command line>: key 'plen_module.algorithm.fixed_integer_bits': fixed point of at most 30 bits in all, "
                   "got 24 + 8\n");
}

TEST_CASE("run reports the estimates whose census window is flat, and none on a textured frame", "[cli][run]") {
    // the rendered small scene has texture everywhere a lens sees (noise of 1 DN on every sample)
    Small s("flat_windows");
    const auto r = run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "out"));
    REQUIRE(r.status == 0);
    CHECK(report_of(s.tmp / "out")["depth"]["flat_window_estimates"] == 0);
    CHECK(r.err.find("census window holds one grey level") == std::string::npos);
}

TEST_CASE("A --report-only run into an earlier run's directory removes that run's report.txt and depth maps", "[cli][run]") {
    Small s("report_only_over_full");
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "out")).status == 0);
    REQUIRE(std::filesystem::exists(s.tmp / "out/depth.pfm"));
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --report-only --out " + quoted(s.tmp / "out")).status == 0);
    // The directory holds one run's files: no depth map beside a report that did not make it.
    for (const char* f : {"report.txt", "depth.pfm", "depth.png"})
        CHECK_FALSE(std::filesystem::exists(s.tmp / (std::string("out/") + f)));
    CHECK(std::filesystem::exists(s.tmp / "out/report.json"));
    CHECK(std::filesystem::exists(s.tmp / "out/resolved_config.yaml"));
}

TEST_CASE("run and depth into one directory leave only the last command's files: no report beside another depth map", "[cli][run]") {
    Small s("run_then_depth");
    const std::string out = s.tmp / "out";
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --out " + quoted(out)).status == 0);
    // depth replaces the run's depth map: the run's report of it goes
    REQUIRE(run_plensim(s.tmp, "depth " + s.args + " --out " + quoted(out)).status == 0);
    for (const char* f : {"report.json", "report.txt", "resolved_config.yaml"}) CHECK_FALSE(std::filesystem::exists(out + "/" + f));
    for (const char* f : {"depth.pfm", "depth.png", "summary.json"}) CHECK(std::filesystem::exists(out + "/" + f));
    // and a run after it takes depth's summary away
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --out " + quoted(out)).status == 0);
    CHECK_FALSE(std::filesystem::exists(out + "/summary.json"));
    CHECK(std::filesystem::exists(out + "/report.json"));
}

TEST_CASE("report.txt names the bottleneck stage with the fractions report.json gives, below the stage table", "[cli][run]") {
    const Small s("report_bottleneck");
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "out")).status == 0);
    const nlohmann::json b = report_of(s.tmp / "out")["bottleneck"];
    const std::string text = read_file(s.tmp / "out/report.txt");
    char expected[200];
    std::snprintf(expected, sizeof expected, "\nbottleneck        %s: busy %.1f %%, stalled on memory %.1f %% of the accelerator's ",
                  b["stage"].get<std::string>().c_str(), 100.0 * b["busy_fraction"].get<double>(), 100.0 * b["stall_fraction"].get<double>());
    CHECK(text.find(expected) != std::string::npos);
    CHECK(b["stage"] == "best_match");   // the final design: the census stage waits on the search
    CHECK(text.find("stage (cycles)         busy      stall    blocked       idle  achieved II   transactions\n") != std::string::npos);
}

TEST_CASE("report.txt prints the loop table plensim check prints for the same design and frame", "[cli][run]") {
    // The final design's candidate loop is unrolled into its pipelined target loop (UG1399): both
    // say so, and neither describes it as a rolled loop of one trip.
    const Small s("report_loops");
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "out")).status == 0);
    const auto check = run_plensim(s.tmp, "check " + s.args);
    REQUIRE(check.status == 0);
    auto loop_table = [](const std::string& text) {
        const std::size_t begin = text.find("loops (HLS schedule)\n");
        const std::size_t end = text.find("\n", text.find("  early termination ", begin));
        return begin == std::string::npos || end == std::string::npos ? std::string() : text.substr(begin, end + 1 - begin);
    };
    const std::string report = loop_table(read_file(s.tmp / "out/report.txt"));
    // M = 16 candidates on the small scene (17.3 px lenses; the run's report.json schedule.candidates_per_target)
    CHECK(report.find("BS3bc candidate loop   unrolled into the pipelined target loop: 16 candidates an iteration\n") != std::string::npos);
    CHECK(report == loop_table(check.out));
}

TEST_CASE("A run that cannot write one of its files (a full disk) leaves the earlier run's files as they were", "[cli][run]") {
    Small s("full_disk");
    const std::string out = s.tmp / "out";
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --out " + quoted(out)).status == 0);
    const std::string earlier_config = read_file(out + "/resolved_config.yaml");
    // A file size limit of 40 KiB with SIGXFSZ ignored fails the 80 KiB depth.pfm as a full disk
    // would; the new resolved_config.yaml (100 MHz) must not sit beside the earlier report.
    const auto r = test::run_plensim_file_limited(
        s.tmp, 40, {"run", "--image", s.tmp / "scene/raw.png", "--calib", s.tmp / "scene/calibration.xml", "--truth",
                    s.tmp / "scene/truth.pfm", "--set", "clock.pl_clock_mhz=100", "--out", out});
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + out + "/depth.pfm: write failed: File too large\n");   // EFBIG
    CHECK(read_file(out + "/resolved_config.yaml") == earlier_config);
    CHECK(std::distance(std::filesystem::directory_iterator(out), std::filesystem::directory_iterator()) == 5);
}

TEST_CASE("A VCD that cannot be written whole (a full disk) fails the run, leaving no VCD and no output", "[cli][run]") {
    Small s("vcd_full");
    const std::string out = s.tmp / "out", vcd = s.tmp / "run.vcd";
    // SystemC's VCD writer ignores write errors; the small scene's VCD passes a 40 KiB file size limit
    const auto r = test::run_plensim_file_limited(s.tmp, 40, {"run", "--image", s.tmp / "scene/raw.png", "--calib",
                                                              s.tmp / "scene/calibration.xml", "--report-only", "--out", out,
                                                              "--vcd", vcd});
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + vcd +
                       ": the VCD file could not be written whole (the disk is full or the file size limit was reached)\n");
    CHECK_FALSE(std::filesystem::exists(vcd));
    CHECK_FALSE(std::filesystem::exists(out));
    // nothing partial beside it either: only the scene
    CHECK(std::distance(std::filesystem::directory_iterator(s.tmp.path), std::filesystem::directory_iterator()) == 3);
}

TEST_CASE("A run whose outputs cannot be committed leaves the earlier VCD and transaction trace as they were", "[cli][run][trace]") {
    Small s("traces_uncommitted");
    const std::string out = s.tmp / "out", vcd = s.tmp / "keep.vcd", trace = s.tmp / "keep.json";
    // depth.png a directory: the run finishes and its traces are written, but its outputs are not
    // replaceable, so none of its files (the traces neither) may take the place of the earlier ones
    std::filesystem::create_directories(out + "/depth.png");
    test::write_file(vcd, "earlier vcd\n");
    test::write_file(trace, "earlier trace\n");
    const auto r = run_plensim(s.tmp, "run " + s.args + " --out " + quoted(out) + " --vcd " + quoted(vcd) + " --trace-tx " + quoted(trace));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + out + "/depth.png: is a directory, not a file the run can replace\n");
    CHECK(read_file(vcd) == "earlier vcd\n");
    CHECK(read_file(trace) == "earlier trace\n");
    // no partial trace beside them: the scene, out/, the two earlier traces and the run's captured stdout and stderr
    CHECK(std::distance(std::filesystem::directory_iterator(s.tmp.path), std::filesystem::directory_iterator()) == 6);
    CHECK(std::distance(std::filesystem::directory_iterator(out), std::filesystem::directory_iterator()) == 1);
}

TEST_CASE("A --vcd or --trace-tx naming an input file is refused before the run, the input untouched", "[cli][run]") {
    Small s("output_on_input");
    const std::string image = s.tmp / "scene/raw.png", calib = s.tmp / "scene/calibration.xml";
    const std::string image_bytes = read_file(image), calib_bytes = read_file(calib);
    const auto vcd = run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "out") + " --vcd " + quoted(image));
    CHECK(vcd.status == 2);
    CHECK(vcd.err == "plensim: error: " + image + ": --vcd would overwrite the --image input; write it elsewhere\n");
    const auto tx = run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "out") + " --trace-tx " + quoted(calib));
    CHECK(tx.status == 2);
    CHECK(tx.err == "plensim: error: " + calib + ": --trace-tx would overwrite the --calib input; write it elsewhere\n");
    // --out into the scene's directory with the truth named depth.pfm: the run's depth.pfm would replace it
    std::filesystem::copy_file(s.tmp / "scene/truth.pfm", s.tmp / "scene/depth.pfm");
    const auto dir = run_plensim(s.tmp, "run --image " + quoted(image) + " --calib " + quoted(calib) + " --truth " +
                                            quoted(s.tmp / "scene/depth.pfm") + " --out " + quoted(s.tmp / "scene"));
    CHECK(dir.status == 2);
    CHECK(dir.err.find(": depth.pfm would overwrite the --truth input") != std::string::npos);
    CHECK(read_file(image) == image_bytes);
    CHECK(read_file(calib) == calib_bytes);
    CHECK_FALSE(std::filesystem::exists(s.tmp / "out"));
}

TEST_CASE("A --vcd, --trace-tx or run output naming the design file or one it includes is refused, the files untouched", "[cli][run]") {
    Small s("output_on_design");
    const std::string base = s.tmp / "base.yaml", design = s.tmp / "my.yaml";
    write_file(base, "include: " + std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml\n");
    write_file(design, "include: base.yaml\n");
    const std::string base_bytes = read_file(base), design_bytes = read_file(design);
    const std::string run = "run " + quoted(design) + " " + s.args + " --out " + quoted(s.tmp / "out");
    const auto vcd = run_plensim(s.tmp, run + " --vcd " + quoted(design));
    CHECK(vcd.status == 2);
    CHECK(vcd.err == "plensim: error: " + design + ": --vcd would overwrite the design file; write it elsewhere\n");
    const auto tx = run_plensim(s.tmp, run + " --trace-tx " + quoted(base));
    CHECK(tx.status == 2);
    CHECK(tx.err == "plensim: error: " + base + ": --trace-tx would overwrite the design's include; write it elsewhere\n");
    // a design named report.txt in the output directory: the run's report.txt would replace it
    const std::string in_out = s.tmp / "out2/report.txt";
    std::filesystem::create_directory(s.tmp / "out2");
    write_file(in_out, base_bytes);
    const auto report = run_plensim(s.tmp, "run " + quoted(in_out) + " " + s.args + " --out " + quoted(s.tmp / "out2"));
    CHECK(report.status == 2);
    CHECK(report.err.find(": report.txt would overwrite the design file") != std::string::npos);
    CHECK(read_file(base) == base_bytes);
    CHECK(read_file(design) == design_bytes);
    CHECK(read_file(in_out) == base_bytes);
    CHECK_FALSE(std::filesystem::exists(s.tmp / "out"));
}

TEST_CASE("A run ended by SIGXFSZ (a write past the file size limit) leaves no partial VCD and no output", "[cli][run]") {
    Small s("sigxfsz");
    const std::string out = s.tmp / "out", vcd = s.tmp / "run.vcd";
    const auto r = test::run_plensim_file_limited(s.tmp, 40, {"run", "--image", s.tmp / "scene/raw.png", "--calib",
                                                              s.tmp / "scene/calibration.xml", "--report-only", "--out", out,
                                                              "--vcd", vcd},
                                                  /*ignore_sigxfsz=*/false);
    CHECK(r.status == 128 + SIGXFSZ);   // the signal's default action, after the cleanup
    // plensim's line first (a shell that ran it may add its own "File size limit exceeded")
    CHECK(r.err.rfind("plensim: error: a file reached the file size limit (ulimit -f); the command's partial files are removed\n", 0) == 0);
    CHECK_FALSE(std::filesystem::exists(out));
    // only the scene and the captured stdout and stderr: no run.vcd.partial.<pid>.vcd
    CHECK(std::distance(std::filesystem::directory_iterator(s.tmp.path), std::filesystem::directory_iterator()) == 3);
}

TEST_CASE("A timing-only rerun from the functional cache gives identical metrics", "[cli][run][cache]") {
    Small s("cache");
    const std::string cache = " --functional-cache " + quoted(s.tmp / "cache");
    REQUIRE(run_plensim(s.tmp, "run " + s.args + cache + " --out " + quoted(s.tmp / "a")).status == 0);
    // a different HP burst length: timing changes, the functional results do not
    REQUIRE(run_plensim(s.tmp, "run " + s.args + cache + " --set plen_module.memory.max_burst_beats=8 --out " +
                                   quoted(s.tmp / "b"))
                .status == 0);
    REQUIRE(run_plensim(s.tmp, "run " + s.args + cache + " --out " + quoted(s.tmp / "c")).status == 0);
    const nlohmann::json a = report_of(s.tmp / "a"), b = report_of(s.tmp / "b"), c = report_of(s.tmp / "c");
    CHECK(a["functional_results"] == "computed");
    CHECK(b["functional_results"] == "cache");
    CHECK(c["functional_results"] == "cache");
    CHECK(c["execution_cycles"] == a["execution_cycles"]);   // same design: same time
    CHECK(b["execution_cycles"] != a["execution_cycles"]);   // the re-simulated timing is b's own
    CHECK(c["depth"] == a["depth"]);                         // metrics, work counters, golden equality
    CHECK(b["depth"] == a["depth"]);
    CHECK(read_file(s.tmp / "c/depth.pfm") == read_file(s.tmp / "a/depth.pfm"));
}

TEST_CASE("A run whose transfers break an AXI rule says so on stderr and in report.txt", "[cli][run]") {
    // The design's 16-beat m_axi bursts on an HP port whose PL-side checker allows 4 beats: every
    // image and output burst is a violation, which the report must not leave unmentioned
    Small s("axi_violation");
    const auto r = run_plensim(s.tmp, "run " + s.args + " --set hp_port.pl_max_burst_beats=4 --out " + quoted(s.tmp / "out"));
    CHECK(r.status == 0);
    CHECK(r.err.find("plensim: warning: ") != std::string::npos);
    CHECK(r.err.find("AXI protocol violations in this run") != std::string::npos);
    const auto violations = report_of(s.tmp / "out")["transactions"]["protocol_violations"].get<std::uint64_t>();
    CHECK(violations > 0);
    CHECK(read_file(s.tmp / "out/report.txt").find("AXI protocol      " + std::to_string(violations) + " VIOLATIONS") !=
          std::string::npos);
}

TEST_CASE("An m_axi data width wider than the HP port's PL side is an input error naming both keys", "[cli][run]") {
    Small s("axi_width");
    const auto r = run_refused(s, "hp_port.data_width_bytes=8");
    CHECK(r.err.find("key 'plen_module.memory.data_width_bytes': 16 bytes is wider than the HP ports' PL side "
                     "(hp_port.data_width_bytes 8)") != std::string::npos);
}

TEST_CASE("An m_axi data width that is no AXI width is an input error", "[cli][run]") {
    Small s("axi_width3");
    const auto r = run_refused(s, "plen_module.memory.data_width_bytes=3");
    CHECK(r.err.find("expected 4, 8 or 16 (an m_axi data width of 32, 64 or 128 bit), got '3'") != std::string::npos);
    // 32 bytes is a power of two too, but no m_axi width: the same words, not a range [1, 16] that 1 would not pass
    const auto wide = run_refused(s, "plen_module.memory.data_width_bytes=32");
    CHECK(wide.err.find("expected 4, 8 or 16 (an m_axi data width of 32, 64 or 128 bit), got '32'") != std::string::npos);
    // a whole number beyond 32 bits: the same words, not the range of an int
    const auto huge = run_refused(s, "plen_module.memory.data_width_bytes=99999999999");
    CHECK(huge.err.find("expected 4, 8 or 16 (an m_axi data width of 32, 64 or 128 bit), got '99999999999'") != std::string::npos);
    // beyond 64 bits too
    const auto huger = run_refused(s, "plen_module.memory.data_width_bytes=99999999999999999999");
    CHECK(huger.err.find("expected 4, 8 or 16 (an m_axi data width of 32, 64 or 128 bit), got '99999999999999999999'") != std::string::npos);
}

TEST_CASE("A design key that does not exist is an input error naming it", "[cli][run]") {
    const auto r = run_refused(Small("badkey"), "plen_module.best_match.no_such_key=1");
    CHECK(r.err.find("plen_module.best_match.no_such_key") != std::string::npos);
}

TEST_CASE("An even census window set on the command line is an error naming the command line and the key", "[cli][run]") {
    // The window's range check passes 4; the rule "3, 5 or 7" must still point at where 4 came from.
    const auto r = run_refused(Small("evenwindow"), "plen_module.algorithm.census_window=4");
    CHECK(r.err.find("<command line>: key 'plen_module.algorithm.census_window': expected 3, 5 or 7, got 4") != std::string::npos);
}

TEST_CASE("A census window beyond 7 is refused with the three windows the model has", "[cli][run]") {
    // 9 is odd, so only the set {3, 5, 7} refuses it; the message must not offer a range "[3, 7]" with 4 and 6 in it.
    const auto r = run_refused(Small("window9"), "plen_module.algorithm.census_window=9");
    CHECK(r.err.find("<command line>: key 'plen_module.algorithm.census_window': expected 3, 5 or 7, got 9") != std::string::npos);
}

TEST_CASE("An unknown census neighbourhood in a design is an error naming the key and the choices", "[cli][run]") {
    const auto r = run_refused(Small("badneighbourhood"), "plen_module.algorithm.census_neighbourhood=lens");
    CHECK(r.err.find("plen_module.algorithm.census_neighbourhood") != std::string::npos);
    CHECK(r.err.find("micro_image") != std::string::npos);
}

TEST_CASE("A match threshold above the census code's bits is an error naming its key", "[cli][run]") {
    // 5x5 census: 24 bits, so a threshold of 30 can never be exceeded and is refused.
    const auto r = run_refused(Small("threshold"), "plen_module.algorithm.match_threshold_bits=30");
    CHECK(r.err.find("key 'plen_module.algorithm.match_threshold_bits': expected at most the 24 bits") != std::string::npos);
}

TEST_CASE("A run refused after its output directory was made leaves no directory behind", "[cli][run]") {
    // The VCD path is checked after `out/nested` is created; the refusal removes both levels.
    Small s("refused_late");
    const auto r = run_plensim(s.tmp, "run " + s.args + " --vcd /nonexistent-dir/run.vcd --out " +
                                          quoted(s.tmp / "out/nested"));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: /nonexistent-dir/run.vcd: cannot create the VCD file: No such file or directory\n");
    CHECK_FALSE(std::filesystem::exists(s.tmp / "out"));
}

TEST_CASE("A refused run into out/x/../y removes y and the x its path made", "[cli][run]") {
    Small s("refused_dotdot");
    const auto r = run_plensim(s.tmp, "run " + s.args + " --vcd /nonexistent-dir/run.vcd --out " + quoted(s.tmp / "out/x/../y"));
    CHECK(r.status == 2);
    CHECK_FALSE(std::filesystem::exists(s.tmp / "out"));
}

TEST_CASE("A run into an existing directory that is refused keeps the directory and its files", "[cli][run]") {
    Small s("refused_existing");
    std::filesystem::create_directories(s.tmp / "out");
    test::write_file(s.tmp / "out/notes.txt", "kept");
    const auto r = run_plensim(s.tmp, "run " + s.args + " --vcd /nonexistent-dir/run.vcd --out " + quoted(s.tmp / "out"));
    CHECK(r.status == 2);
    CHECK(read_file(s.tmp / "out/notes.txt") == "kept");
}

TEST_CASE("A design file that does not exist is an input error naming it", "[cli][run]") {
    Small s("nofile");
    const auto r = run_plensim(s.tmp, "run /nonexistent/design.yaml " + s.args + " --out " + quoted(s.tmp / "out"));
    CHECK(r.status == 2);
    CHECK(r.err.find("/nonexistent/design.yaml") != std::string::npos);
}

namespace {
// The names of a VCD's signals, in the order of their declarations ($var ... name $end).
std::vector<std::string> vcd_signal_names(const std::string& text) {
    std::vector<std::string> names;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
        std::istringstream words(line);
        std::string tag, kind, width, id, name;
        if (words >> tag >> kind >> width >> id >> name && tag == "$var") names.push_back(name);
    }
    return names;
}
}  // namespace

TEST_CASE("The VCD holds only the signals the --vcd-signals patterns match, and the timing stays as it is", "[cli][run][vcd]") {
    const Small s("vcd_signals");
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "all") + " --vcd " + quoted(s.tmp / "all.vcd")).status == 0);
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "some") + " --vcd " + quoted(s.tmp / "some.vcd") +
                                   " --vcd-signals '*.stalled,*.ap_done'")
                .status == 0);
    // The census, best-match and depth stages' stalled signals and ap_done (the VCD names the last
    // component of each, inside its scope), against 57 signals without a selection (a count of the
    // model's traced signals, measured: a signal added to a module's trace() changes it).
    const std::vector<std::string> some = vcd_signal_names(read_file(s.tmp / "some.vcd"));
    CHECK(some == std::vector<std::string>{"ap_done", "stalled", "stalled", "stalled"});
    CHECK(vcd_signal_names(read_file(s.tmp / "all.vcd")).size() == 57);
    CHECK(report_of(s.tmp / "some")["execution_cycles"] == report_of(s.tmp / "all")["execution_cycles"]);
}

TEST_CASE("A VCD of signals that stop changing early still spans the frame: it ends at the simulation's end", "[cli][run][vcd]") {
    const Small s("vcd_end_time");
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --report-only --out " + quoted(s.tmp / "out") + " --vcd " + quoted(s.tmp / "pre.vcd") +
                                   " --vcd-signals '*preprocessing.busy'")
                .status == 0);
    // Pre-processing is done within the frame's first tenth; the file's last timestamp is the end of
    // the simulation, after the frame's execution_cycles of 5000 ps each (at 200 MHz).
    const std::string vcd = read_file(s.tmp / "pre.vcd");
    const std::size_t last = vcd.rfind("\n#");
    REQUIRE(last != std::string::npos);
    const std::uint64_t end_ps = std::stoull(vcd.substr(last + 2));
    CHECK(end_ps >= report_of(s.tmp / "out")["execution_cycles"].get<std::uint64_t>() * 5000);
}

TEST_CASE("A --vcd-signals word is one list: spaces after its commas are dropped and a design file after it is the design", "[cli][run][vcd]") {
    const Small s("vcd_signals_word");
    const std::string design = quoted(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml");
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --vcd " + quoted(s.tmp / "w.vcd") + " --vcd-signals '*.stalled, *.ap_done' " +
                                   design + " --out " + quoted(s.tmp / "out"))
                .status == 0);
    CHECK(vcd_signal_names(read_file(s.tmp / "w.vcd")) == std::vector<std::string>{"ap_done", "stalled", "stalled", "stalled"});
}

TEST_CASE("A --vcd-signals pattern that matches no signal is refused before the run, naming the signals' scopes", "[cli][run][vcd]") {
    const Small s("vcd_signals_typo");
    const std::string err = refused_run(s, "--vcd " + quoted(s.tmp / "w.vcd") + " --vcd-signals 'plen.*,plen.bussy'");
    CHECK(err.find("plensim: error: --vcd-signals: 'plen.bussy' matches none of the model's 57 signals, which are plen.*, "
                   "plen.best_match.*,") == 0);
    CHECK(err.find("system.zcu102.ddr4_controller.* (shell patterns, e.g. 'plen.*' or '*.busy')\n") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(s.tmp / "w.vcd"));
}

TEST_CASE("A --vcd-signals pattern may name the signals under the VCD's top scope, as GTKWave shows them", "[cli][run][vcd]") {
    // SystemC's VCD writer puts every signal under the scope SystemC: a name copied from the viewer
    // (SystemC.plen.census.stalled) selects what plen.census.stalled does
    const Small s("vcd_signals_top_scope");
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --report-only --out " + quoted(s.tmp / "out") + " --vcd " + quoted(s.tmp / "w.vcd") +
                                   " --vcd-signals 'SystemC.*.stalled,*.ap_done'")
                .status == 0);
    CHECK(vcd_signal_names(read_file(s.tmp / "w.vcd")) == std::vector<std::string>{"ap_done", "stalled", "stalled", "stalled"});
}

TEST_CASE("An empty --vcd-signals pattern is refused before the run", "[cli][run][vcd]") {
    const Small s("vcd_signals_empty");
    const std::string expected = "plensim: error: --vcd-signals: an empty pattern (two commas in a row, one at an end, or only blanks); give "
                                 "comma-separated patterns such as 'plen.*,*.busy'\n";
    CHECK(refused_run(s, "--vcd " + quoted(s.tmp / "w.vcd") + " --vcd-signals ','") == expected);
    CHECK(refused_run(s, "--vcd " + quoted(s.tmp / "w.vcd") + " --vcd-signals 'plen.*,,*.busy'") == expected);
    CHECK(refused_run(s, "--vcd " + quoted(s.tmp / "w.vcd") + " --vcd-signals 'plen.*,'") == expected);
    CHECK(refused_run(s, "--vcd " + quoted(s.tmp / "w.vcd") + " --vcd-signals 'plen.*, ,*.busy'") == expected);
    CHECK_FALSE(std::filesystem::exists(s.tmp / "w.vcd"));
}

TEST_CASE("A --vcd-signals pattern whose [ no ] closes is refused as a bad pattern, not as one matching nothing", "[cli][run][vcd]") {
    const Small s("vcd_signals_open_set");
    CHECK(refused_run(s, "--vcd " + quoted(s.tmp / "w.vcd") + " --vcd-signals 'plen.['") ==
          "plensim: error: --vcd-signals: 'plen.[' opens a set with '[' that no ']' closes (write '\\[' for the character itself)\n");
    // a ']' first in the set is a member (fnmatch(3)), so '[]' alone still opens a set no ']' closes
    CHECK(refused_run(s, "--vcd " + quoted(s.tmp / "w.vcd") + " --vcd-signals '*.[]'").find("opens a set with '['") != std::string::npos);
}

TEST_CASE("A VCD signal selection without --vcd is refused: it would select nothing", "[cli][run][vcd]") {
    const Small s("vcd_signals_alone");
    CHECK(refused_run(s, "--vcd-signals 'plen.*'") == "plensim: error: --vcd-signals requires --vcd (see --help)\n");
}

TEST_CASE("An empty trace path is refused before the run, not taken for no trace", "[cli][run]") {
    const Small s("empty_trace_path");
    for (const std::string option : {"--vcd", "--trace-tx"})
        CHECK(refused_run(s, option + " ''") == "plensim: error: " + option + ": expected a file path, got an empty one (see --help)\n");
}

TEST_CASE("A transaction-trace limit without a transaction trace is refused: it would bound nothing", "[cli][run]") {
    const Small s("limit_without_trace");
    for (const std::string option : {"--trace-tx-limit", "--trace-tx-warn-bytes"})
        CHECK(refused_run(s, option + " 10") == "plensim: error: " + option + " requires --trace-tx (see --help)\n");
}

TEST_CASE("A VCD and a transaction trace on one path are refused before the run", "[cli][run]") {
    const Small s("samepath");
    const auto r = run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "out") + " --vcd " +
                                          quoted(s.tmp / "w.out") + " --trace-tx " + quoted(s.tmp / "w.out"));
    CHECK(r.status == 2);
    CHECK(r.err.find("--vcd and --trace-tx name the same file") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(s.tmp / "out"));
}

TEST_CASE("A trace path that is one of the run's own outputs is refused before the run", "[cli][run]") {
    const Small s("ownoutput");
    const auto r = run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "out") + " --vcd " +
                                          quoted(s.tmp / "out/report.json"));
    CHECK(r.status == 2);
    CHECK(r.err.find("is the run's own report.json") != std::string::npos);
}

TEST_CASE("A ground truth given without --image is checked against the embedded scene, and the error says so", "[cli][run]") {
    const Small s("truth_without_image");
    // The small scene's 160 x 128 truth against the embedded 512 x 512 R5-like frame
    const auto r = run_plensim(s.tmp, "run --truth " + quoted(s.tmp / "scene/truth.pfm") + " --out " + quoted(s.tmp / "out"));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + (s.tmp / "scene/truth.pfm") +
                       ": ground truth is 160x128, image is 512x512 (the embedded scene: no --image was given)\n");
    CHECK_FALSE(std::filesystem::exists(s.tmp / "out"));
}

TEST_CASE("A refused run leaves no functional cache directory it made, and keeps one that was there", "[cli][run][cache]") {
    const Small s("cache_refused");
    // buffer_slices 7 is no multiple of the final design's 23-slice banks: refused at elaboration
    refused_run(s, "--functional-cache " + quoted(s.tmp / "made") + " --set plen_module.best_match.buffer_slices=7");
    CHECK_FALSE(std::filesystem::exists(s.tmp / "made"));
    std::filesystem::create_directories(s.tmp / "kept");
    refused_run(s, "--functional-cache " + quoted(s.tmp / "kept") + " --set plen_module.best_match.buffer_slices=7");
    CHECK(std::filesystem::is_directory(s.tmp / "kept"));
}

TEST_CASE("A functional cache path that is a file is an input error", "[cli][run][cache]") {
    const Small s("cachefile");
    test::write_file(s.tmp / "afile", "not a directory\n");
    const auto r = run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "out") + " --functional-cache " +
                                          quoted(s.tmp / "afile"));
    CHECK(r.status == 2);
    CHECK(r.err.find("afile: is not a directory") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(s.tmp / "out"));
}

namespace {
// Combination runs for seconds; coreutils' timeout sends `signal` after 2 s, mid-simulation (env
// first restores the signal's default action, which a background job's SIGINT does not have, so
// that the run installs its handler). The run leaves no partial trace file and no output directory.
void check_run_ended_by(const std::string& signal) {
    const test::TempDir tmp("sig" + signal, "plensim_run_");
    const auto r = test::run_executable(tmp, "timeout", "-s " + signal + " 2 env --default-signal=" + signal + " " +
                                                            quoted(PLENSIM_EXE) + " run " +
                                                            quoted(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/06_combination.yaml") +
                                                            " --out " + quoted(tmp / "out/run") + " --vcd " + quoted(tmp / "w.vcd") +
                                                            " --trace-tx " + quoted(tmp / "t.json"));
    CHECK(r.status == 124);   // timeout's status: the command was signalled
    for (const auto& entry : std::filesystem::directory_iterator(tmp.path))
        CHECK(entry.path().filename().string().find("partial") == std::string::npos);
    CHECK_FALSE(std::filesystem::exists(tmp / "w.vcd"));
    CHECK_FALSE(std::filesystem::exists(tmp / "t.json"));
    CHECK_FALSE(std::filesystem::exists(tmp / "out"));
}
}  // namespace

TEST_CASE("A run ended by SIGTERM leaves no partial trace files and no empty output directory", "[cli][run]") {
    check_run_ended_by("TERM");
}

TEST_CASE("A run ended by Ctrl-C (SIGINT) leaves no partial trace files and no empty output directory", "[cli][run]") {
    check_run_ended_by("INT");
}

TEST_CASE("A run ended by SIGHUP (its terminal closed) leaves no partial trace files and no empty output directory", "[cli][run]") {
    check_run_ended_by("HUP");
}

TEST_CASE("A transaction trace that passes --trace-tx-warn-bytes gets one warning line and is still written",
          "[cli][run][trace]") {
    // The final design on the small scene writes about 0.2 MB of trace (docs/traces.md): 100 000
    // bytes are passed part way through the run.
    const Small s("tracewarn");
    const auto r = run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "out") + " --trace-tx " +
                                          quoted(s.tmp / "t.json") + " --trace-tx-warn-bytes 100000");
    CHECK(r.status == 0);
    CHECK(r.err.find("t.json: the transaction trace has passed") != std::string::npos);
    CHECK(r.err.find("--trace-tx-limit N keeps the first N events") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(std::filesystem::file_size(s.tmp / "t.json") > 100000);
}

TEST_CASE("A transaction trace below the warning size runs without a warning", "[cli][run][trace]") {
    const Small s("tracenowarn");
    const auto r = run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "out") + " --trace-tx " +
                                          quoted(s.tmp / "t.json"));
    CHECK(r.status == 0);
    CHECK(r.err.empty());   // 0.2 MB against the default 1 GiB
}

TEST_CASE("report.txt gives the AXI Timer's count at the timer's own clock", "[cli][run]") {
    // The timer clocked at 100 MHz counts half the cycles the PL's 200 MHz would, and the line says so.
    const Small s("timerclock");
    const auto r = run_plensim(s.tmp, "run " + s.args + " --set axi_timer.clock_mhz=100 --out " + quoted(s.tmp / "out"));
    REQUIRE(r.status == 0);
    const nlohmann::json report = report_of(s.tmp / "out");
    const auto cycles = report["execution_cycles"].get<std::uint64_t>();
    std::string expected = std::to_string(cycles);   // appended, not "(" + ...: GCC 12 -Wrestrict false positive
    expected.append(" cycles at 100 MHz, AXI Timer)");
    CHECK(read_file(s.tmp / "out/report.txt").find(expected) != std::string::npos);
    CHECK(report["execution_time_ms"].get<double>() == Approx(static_cast<double>(cycles) / 100e3));
}

TEST_CASE("report.json names the clock its execution_cycles count: the AXI Timer's, not the PL's", "[cli][run]") {
    const Small s("timerclock_json");
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --report-only --set axi_timer.clock_mhz=100 --out " + quoted(s.tmp / "out")).status == 0);
    const nlohmann::json report = report_of(s.tmp / "out");
    CHECK(report["clock_mhz"].get<double>() == 200.0);   // the PL's, as the design sets it
    CHECK(report["execution_cycles_clock_mhz"].get<double>() == 100.0);
    // 100 MHz: 1e5 timer cycles a millisecond
    CHECK(report["execution_time_ms"].get<double>() == Approx(report["execution_cycles"].get<double>() / 100e3));
}

TEST_CASE("run warns of a key the design sets without effect and records it in report.json design_notes", "[cli][run]") {
    const Small s("run_notes");
    // The final design pipelines the target loop, so HLS unrolls the candidate loop inside it fully
    // (the same note as plensim check's, test_cli_check.cpp); the run still runs, equal to the golden model.
    const auto r = run_plensim(s.tmp, "run " + s.args + " --set plen_module.best_match.candidate_loop.unroll_factor=4 --out " +
                                          quoted(s.tmp / "out"));
    REQUIRE(r.status == 0);
    const std::string note = "<command line>: key 'plen_module.best_match.candidate_loop.unroll_factor' has no effect: "
                             "HLS fully unrolls the candidate loop inside the pipelined target loop "
                             "(plen_module.best_match.target_loop.pipelined: true)";
    CHECK(r.err == "plensim: warning: " + note + "\n");
    const nlohmann::json report = report_of(s.tmp / "out");
    REQUIRE(report["design_notes"].size() == 1);
    CHECK(report["design_notes"][0].get<std::string>() == note);
    CHECK(report["depth"]["golden_equal"].get<bool>());
}

TEST_CASE("A design file that does not include the platform is refused in one line that says so", "[cli][run]") {
    const Small s("noplatform");
    test::write_file(s.tmp / "design.yaml", "plen_module:\n  name: no platform\n");
    const auto r = run_plensim(s.tmp, "run " + quoted(s.tmp / "design.yaml") + " --out " + quoted(s.tmp / "out"));
    CHECK(r.status == 2);
    CHECK(r.err.find("design.yaml: no platform (no clock, ddr4_controller or hp_port section): a design file includes the "
                     "platform files") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(s.tmp / "out"));
}

TEST_CASE("A run into a directory another plensim command is writing is refused, and the other command's files stay", "[cli][run]") {
    Small s("locked_out");
    const std::string out = s.tmp / "out";
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --out " + quoted(out)).status == 0);
    const std::string earlier_report = read_file(out + "/report.json");
    // This test holds the directory's lock as a second command would (flock(2) on the directory).
    const int fd = ::open(out.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    REQUIRE(fd >= 0);
    REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
    const auto r = run_plensim(s.tmp, "run " + s.args + " --set clock.pl_clock_mhz=100 --out " + quoted(out));
    ::close(fd);
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + out + ": another plensim command is writing this directory; wait for it to end or use another --out\n");
    CHECK(read_file(out + "/report.json") == earlier_report);
}

TEST_CASE("An --out that is a symbolic link to a missing directory is an error that says so, and the link stays", "[cli][run]") {
    Small s("dangling_out");
    const std::string link = s.tmp / "dl";
    std::filesystem::create_symlink("nowhere", link);
    const auto r = run_plensim(s.tmp, "run " + s.args + " --out " + quoted(link));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + link + ": cannot create the output directory: it is a symbolic link to 'nowhere', which does not exist\n");
    CHECK(std::filesystem::is_symlink(link));   // the user's link, not a directory the run made
}

TEST_CASE("An --out that is a symbolic link looping back to itself is an error that names the loop, and the links stay", "[cli][run]") {
    Small s("looping_out");
    const std::string a = s.tmp / "a";
    const std::string b = s.tmp / "b";
    std::filesystem::create_symlink("b", a);   // a -> b -> a
    std::filesystem::create_symlink("a", b);
    const auto r = run_plensim(s.tmp, "run " + s.args + " --out " + quoted(a));
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + a +
                       ": cannot create the output directory: it is a symbolic link to 'b', which leads into a loop of symbolic links\n");
    CHECK(std::filesystem::is_symlink(a));
    CHECK(std::filesystem::is_symlink(b));
}

TEST_CASE("A run of a resolved_config.yaml warns of the keys the original run warned of, and no others", "[cli][run]") {
    Small s("resolved_rerun");
    // The final design inherits keys that have no effect in it (candidate_trip_count from row 5,
    // in_flight_targets_at_stop from row 6): its run does not note them, as its file does not set
    // them. The --set unroll factor has no effect either (a pipelined target loop), and is noted.
    const std::string set = " --set plen_module.best_match.candidate_loop.unroll_factor=4";
    const auto first = run_plensim(s.tmp, "run " + s.args + set + " --out " + quoted(s.tmp / "first"));
    REQUIRE(first.status == 0);
    const std::string note = "plensim: warning: <command line>: key 'plen_module.best_match.candidate_loop.unroll_factor' has no "
                             "effect: HLS fully unrolls the candidate loop inside the pipelined target loop "
                             "(plen_module.best_match.target_loop.pipelined: true)\n";
    CHECK(first.err == note);
    // Every key is in the resolved file: until its comments were read as the keys' origins, this
    // run noted the two inherited keys as well.
    const auto again = run_plensim(s.tmp, "run " + quoted(s.tmp / "first/resolved_config.yaml") + " " + s.args + " --out " +
                                              quoted(s.tmp / "again"));
    REQUIRE(again.status == 0);
    CHECK(again.err == note);
    CHECK(report_of(s.tmp / "again")["execution_cycles"] == report_of(s.tmp / "first")["execution_cycles"]);
    CHECK(read_file(s.tmp / "again/resolved_config.yaml") == read_file(s.tmp / "first/resolved_config.yaml"));
}

TEST_CASE("A key added by hand to a resolved_config.yaml is the file's own: it is warned of where it has no effect", "[cli][run]") {
    Small s("resolved_hand_edit");
    REQUIRE(run_plensim(s.tmp, "run " + s.args + " --out " + quoted(s.tmp / "first")).status == 0);
    std::string text = read_file(s.tmp / "first/resolved_config.yaml");
    const std::string loop = "    candidate_loop:\n";
    REQUIRE(text.find(loop) != std::string::npos);
    text.insert(text.find(loop) + loop.size(), "      target_ii: 3\n");   // no comment: nobody else set it
    const std::string edited = s.tmp / "edited.yaml";
    test::write_file(edited, text);
    const std::size_t line = static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(text.find("target_ii: 3")), '\n')) + 1;
    const auto r = run_plensim(s.tmp, "check " + quoted(edited) + " " + s.args);
    REQUIRE(r.status == 0);
    CHECK(r.err == "plensim: warning: " + edited + ":" + std::to_string(line) +
                       ": key 'plen_module.best_match.candidate_loop.target_ii' has no effect: HLS fully unrolls the candidate loop "
                       "inside the pipelined target loop (plen_module.best_match.target_loop.pipelined: true)\n");
}

TEST_CASE("run takes the design file after a --set, each --set one KEY=VALUE", "[cli][run]") {
    // `run --set K=V DESIGN`: the design is the positional (a --set took every word after it before,
    // so the design was read as a second override and refused).
    Small s("set_then_design");
    const std::string baseline = quoted(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/baseline.yaml");
    const auto r = run_plensim(s.tmp, "run " + s.args + " --report-only --set plen_module.memory.max_outstanding=4 " + baseline +
                                          " --out " + quoted(s.tmp / "out"));
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    const nlohmann::json report = report_of(s.tmp / "out");
    CHECK(report["design"]["file"].get<std::string>().find("baseline.yaml") != std::string::npos);
    CHECK(report["memory"]["max_outstanding"] == 4);
}
