// plensim check: the elaboration's figures without a simulation, through the real executable.
#include <catch2/catch.hpp>

#include "tests/support/cli_process.h"

#include <nlohmann/json.hpp>

using namespace plensim;
using test::quoted;
using test::read_file;
using test::run_plensim;

TEST_CASE("plensim check prints the final design's BRAM_18K and loop schedule on the embedded scene", "[cli][check]") {
    // 1647 BRAM_18K = census buffer 1472 + validity LUT 160 + image stripe 8 + line buffer 6 + match
    // channel 1 (docs/paper.md, Memory_Opt.); the target loop at II 1 (docs/plen-module.md).
    const test::TempDir tmp("check", "plensim_check_");
    const std::filesystem::path work = tmp.path / "work";   // the command's working directory
    std::filesystem::create_directories(work);
    const test::RunResult r = run_plensim(tmp, "check", work.string());
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("BRAM_18K          1647 of 1824\n") != std::string::npos);
    CHECK(r.out.find("census_buffer           1472 BRAM_18K,  736 banks") != std::string::npos);
    CHECK(r.out.find("match_channel              1 BRAM_18K,    1 bank,      2 ports per cycle\n") != std::string::npos);   // one bank, singular
    // the R5-like scene's targets reach 81 slices: one more to fill, rounded up to the 23-slice banks, is 92
    CHECK(r.out.find("census buffer C0  92 slices (the targets reach 81), cyclic banks 23 slices x 32 positions\n") != std::string::npos);
    CHECK(r.err.empty());   // no design note: the final design sets no key without effect
    CHECK(r.out.find("BS2bc target loop      depth    4, II=1") != std::string::npos);
    // the final design's target loop keeps its fixed trip count (docs/plen-module.md)
    CHECK(r.out.find("early termination predicated: all 18 targets per searched pixel, flag overlapped\n") != std::string::npos);
    // the HLS-style estimate a run of the final design reports (README, docs/paper.md: 6.82e6)
    CHECK(r.out.find("HLS-style estimate 6817428 cycles = 34.087 ms at 200 MHz") != std::string::npos);
    CHECK(std::filesystem::is_empty(work));   // nothing written
}

TEST_CASE("plensim check prints the memory interface the design resolves to, a --set override included", "[cli][check]") {
    const test::TempDir tmp("check_memory", "plensim_check_");
    // The final design (08_memory_opt.yaml): column scan (`auto` in final.yaml: the buffers fit),
    // codes in the BRAM buffer, the image in blocks of 32 columns through HP0 and HP3 (Fig. 15b);
    // m_axi at the UG1399 defaults but for the 4 outstanding set here.
    const test::RunResult r = run_plensim(tmp, "check --set plen_module.memory.max_outstanding=4");
    REQUIRE(r.status == 0);
    CHECK(r.out.find("memory            column scan (auto), census codes in bram; image in blocks of 32 columns from HP0, HP3, "
                     "output on HP0; m_axi 16 B wide, bursts of 16 beats, 4 outstanding\n") != std::string::npos);
    const test::RunResult j = run_plensim(tmp, "check --set plen_module.memory.max_outstanding=4 --json");
    REQUIRE(j.status == 0);
    const nlohmann::json memory = nlohmann::json::parse(j.out)["memory"];
    CHECK(memory["max_outstanding"] == 4);
    CHECK(memory["image_hp_ports"] == nlohmann::json::array({0, 3}));
}

TEST_CASE("plensim check --json gives no stripe width for an image stored row by row", "[cli][check]") {
    const test::TempDir tmp("check_memory_rows", "plensim_check_");
    // Combination (06_combination.yaml) keeps the image row by row (Fig. 15a), so block_columns,
    // which only column blocks use (Fig. 15b), is null there; the final design's stripes are 32 wide.
    const std::string design = std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/06_combination.yaml";
    const test::RunResult rows = run_plensim(tmp, "check " + quoted(design) + " --json");
    REQUIRE(rows.status == 0);
    const nlohmann::json memory = nlohmann::json::parse(rows.out)["memory"];
    CHECK(memory["image_layout"] == "row_major");
    CHECK(memory["block_columns"].is_null());
    const test::RunResult blocks = run_plensim(tmp, "check --json");
    REQUIRE(blocks.status == 0);
    CHECK(nlohmann::json::parse(blocks.out)["memory"]["block_columns"] == 32);
}

TEST_CASE("plensim check --json gives the figures a run reports, with the same values", "[cli][check]") {
    const test::TempDir tmp("check_json", "plensim_check_");
    const std::string design = std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/06_combination.yaml";
    const test::RunResult c = run_plensim(tmp, "check " + quoted(design) + " --json");
    REQUIRE(c.status == 0);
    const nlohmann::json checked = nlohmann::json::parse(c.out);
    const test::RunResult r = run_plensim(tmp, "run " + quoted(design) + " --out " + quoted(tmp / "run") + " --report-only");
    REQUIRE(r.status == 0);
    const nlohmann::json ran = nlohmann::json::parse(read_file(tmp / "run/report.json"));
    for (const char* key : {"bram18k", "bram18k_available", "bram_buffers", "validity_lut", "dsp48e2", "dsp48e2_available",
                            "dsp48e2_stages", "schedule", "design", "input", "hls_estimate_cycles"}) {
        INFO(key);
        CHECK(checked.at(key) == ran.at(key));
    }
    // Combination's target loop is bound by its one m_axi port: 22 reads per target (docs/paper.md).
    CHECK(checked["schedule"]["target_loop"]["ii"] == 22);
    CHECK_FALSE(checked.contains("execution_cycles"));   // nothing simulated
}

TEST_CASE("plensim check blames an HP port width that no port has on the platform key, not on the m_axi width", "[cli][check]") {
    const test::TempDir tmp("check_hp_width", "plensim_check_");
    const test::RunResult r = run_plensim(tmp, "check --set hp_port.data_width_bytes=0");
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: <command line>: key 'hp_port.data_width_bytes': expected one of 4, 8, 16 (32/64/128 bit, UG1085), "
                   "got '0'\n");
}

TEST_CASE("The census buffer of a frame narrower than its targets' reach holds the whole frame, no more", "[cli][check]") {
    const test::TempDir tmp("check_reach_frame", "plensim_check_");
    // 48 px lenses on a 160 x 150 frame: the targets reach about four pitches along the column
    // scan, more than the 160 columns there are. C0 only needs the frame's 160 slices: 161, the next
    // multiple of the 23 banks along the scan (final design); the run stays equal to the golden model.
    test::write_file(tmp / "scene.yaml", "name: wide_lens\nwidth_px: 160\nheight_px: 150\nseed: 5\ncamera:\n  diameter_px: 48\n"
                                         "  lens_border_px: 1.0\nsurfaces:\n  - name: background\n    virtual_depth: 2.6\n");
    REQUIRE(run_plensim(tmp, "render " + quoted(tmp / "scene.yaml") + " --out " + quoted(tmp / "r")).status == 0);
    const std::string frame = " --image " + quoted(tmp / "r/raw.png") + " --calib " + quoted(tmp / "r/calibration.xml");
    const test::RunResult c = run_plensim(tmp, "check" + frame + " --json");
    REQUIRE(c.status == 0);
    CHECK(nlohmann::json::parse(c.out)["census_buffer_slices"] == 161);
    const test::RunResult r = run_plensim(tmp, "run" + frame + " --report-only --out " + quoted(tmp / "run"));
    REQUIRE(r.status == 0);
    CHECK(nlohmann::json::parse(read_file(tmp / "run/report.json"))["depth"]["golden_equal"] == true);
}

TEST_CASE("A design file whose name is not UTF-8 is reported with U+FFFD in its place, not refused", "[cli][check]") {
    const test::TempDir tmp("check_latin1_name", "plensim_check_");
    // A Latin-1 file name (0xE9, e acute) is a valid Linux path; JSON text must be UTF-8.
    const std::string design = tmp / "caf\xE9.yaml";
    test::write_file(design, "include: " + quoted(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/final.yaml") + "\n");
    const test::RunResult r = run_plensim(tmp, "check " + quoted(design) + " --json");
    REQUIRE(r.status == 0);
    CHECK(nlohmann::json::parse(r.out)["design"]["file"] == tmp / "caf\xEF\xBF\xBD.yaml");
}

TEST_CASE("plensim check of a design whose default C0 is too small for the camera names the design and the default", "[cli][check]") {
    // only the platform files: the census buffer keeps its default 92 slices, and the embedded
    // R5-like camera's targets reach 93 along the default scan axis
    const test::TempDir tmp("check_default_c0", "plensim_check_");
    const std::string platform = std::string(PLENSIM_SOURCE_DIR) + "/configs/platform/";
    const std::string design = tmp / "plat_only.yaml";
    test::write_file(design, "include: ['" + platform + "zcu102.yaml', '" + platform + "hls_operators.yaml']\n");
    const test::RunResult r = run_plensim(tmp, "check " + design);
    CHECK(r.status == 2);
    CHECK(r.err == "plensim: error: " + design + ": key 'plen_module.best_match.buffer_slices': 92 (the default) cannot hold the 93 "
                   "slices the targets of this camera reach along the scan axis (C0 must be at least 93; buffer_slices: auto sizes it "
                   "for the camera)\n");
}

TEST_CASE("plensim check of a design that does not fit the device is the run's one-line error, exit 2", "[cli][check]") {
    const test::TempDir tmp("check_misfit", "plensim_check_");
    // (final.yaml's fallback to `auto` banking off: with it the buffer is banked to fit)
    const test::RunResult r =
        run_plensim(tmp, "check --set plen_module.algorithm.census_window=7 --set plen_module.best_match.buffer_partition_fallback_auto=false");
    CHECK(r.status == 2);
    CHECK(r.err.find("the design's buffers need") != std::string::npos);
    CHECK(r.err.find("the device has 1824") != std::string::npos);
    CHECK(r.err.find("(2 per RAMB36 of bram.ramb36_count at ") != std::string::npos);   // where the device's count is set
    CHECK(r.err.find("zcu102.yaml:") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.out.empty());
}

TEST_CASE("An error about a key with control characters (a binary file's bytes) shows them as hex escapes, one line", "[cli][check]") {
    const test::TempDir tmp("check_binary_key", "plensim_check_");
    // an ESC sequence that would turn the terminal red, and a carriage return
    test::write_file(tmp / "d.yaml", std::string("include: ") + PLENSIM_SOURCE_DIR + "/configs/designs/final.yaml\n"
                                     "plen_module:\n  \"x\\e[31my\\rz\": 1\n");
    const test::RunResult r = run_plensim(tmp, "check " + quoted(tmp / "d.yaml"));
    CHECK(r.status == 2);
    CHECK(r.err.find("unknown key 'plen_module.x\\x1B[31my z'") != std::string::npos);
    CHECK(r.err.find('\x1b') == std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
}

TEST_CASE("plensim check takes more census-buffer banks along a slice than it has positions as one bank a position, and says so", "[cli][check]") {
    // The small scene (160 x 128) scanned by columns: a slice has 128 positions, so 200 banks along
    // it would leave 72 without a word, which is the slice completely partitioned (docs/plen-module.md).
    const test::TempDir tmp("check_positions_factor", "plensim_check_");
    REQUIRE(run_plensim(tmp, "render small --out " + quoted(tmp / "small")).status == 0);
    const test::RunResult r = run_plensim(tmp, "check --image " + quoted(tmp / "small/raw.png") + " --calib " +
                                                   quoted(tmp / "small/calibration.xml") +
                                                   " --set plen_module.best_match.buffer_partition_slices_factor=1"
                                                   " --set plen_module.best_match.buffer_partition_positions_factor=200 --json");
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    const nlohmann::json part = nlohmann::json::parse(r.out)["census_buffer_partition"];
    CHECK(part["positions_factor"] == 128);
    CHECK(part["positions_factor_given"] == 200);
    CHECK(part["positions_factor_given_at"] == "<command line>");
}

TEST_CASE("plensim check refuses a cyclic or block line-buffer partition, which would need a factor", "[cli][check]") {
    const test::TempDir tmp("check_line_buffer", "plensim_check_");
    for (const char* type : {"cyclic", "block"}) {
        const test::RunResult r = run_plensim(tmp, std::string("check --set plen_module.census.line_buffer_partition=") + type);
        CHECK(r.status == 2);
        CHECK(r.err.find("key 'plen_module.census.line_buffer_partition': expected one of 'none', 'complete', got '" +
                         std::string(type) + "'") != std::string::npos);
    }
}

namespace {
// `plensim check` of a Table 3 row's design file: its stdout, after checking it succeeded.
std::string check_paper_row(const std::string& row_file) {
    const test::TempDir tmp("check_row", "plensim_check_");
    const test::RunResult r = run_plensim(tmp, "check " + quoted(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/" + row_file));
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    return r.out;
}
}  // namespace

TEST_CASE("plensim check names the census buffer's busiest bank as what binds a partitioned buffer's II", "[cli][check]") {
    // The final design with 8 banks across the positions (each of 23 slice banks): a target's 22
    // reads spread over the banks, 3 of them in the busiest, which has 2 ports: II ceil(3 / 2) = 2
    const test::TempDir tmp("check_busiest", "plensim_check_");
    const test::RunResult r = run_plensim(tmp, "check --set plen_module.best_match.buffer_partition_positions_factor=8");
    REQUIRE(r.status == 0);
    CHECK(r.out.find("II=2 (memory ports: census_buffer (busiest bank), 3 accesses/iteration over 2 ports)\n") != std::string::npos);
}

TEST_CASE("plensim check shows the one cycle a rolled candidate loop over DDR takes with nothing to read", "[cli][check]") {
    // Table 3 row 1: 64 scheduled m_axi cycles + the sequential Hamming and compare (4) for a
    // candidate inside its target, the membership test (hls_operators.compare_cycles, 1) for one outside
    CHECK(check_paper_row("01_bs1pp_bs2pp_bs1ct.yaml")
              .find("BS3bc candidate loop   depth   68, not pipelined (1 with no candidate in the target)\n") != std::string::npos);
}

TEST_CASE("plensim check shows a candidate loop that runs over the target's span", "[cli][check]") {
    // Table 3 row 3 (candidate_trip_count: target_span, inherited from row 1): at most M = 22
    // iterations, those from the first to the last candidate inside the target (Section 5.3)
    CHECK(check_paper_row("03_bs3bc_temporal.yaml")
              .find("  hamming 4 cycles; candidate trip up to 22 of M = 22 (the candidates inside the target)\n") != std::string::npos);
}

TEST_CASE("plensim check shows a candidate loop inside a pipelined target loop as unrolled, not as a loop", "[cli][check]") {
    // Table 3 row 6: HLS fully unrolls the loops inside a pipelined loop (UG1399), 22 reads an iteration
    const std::string out = check_paper_row("06_combination.yaml");
    CHECK(out.find("BS3bc candidate loop   unrolled into the pipelined target loop: 22 candidates an iteration\n") != std::string::npos);
    CHECK(out.find("; M = 22 candidates a target, all in one iteration\n") != std::string::npos);
    CHECK(out.find("candidate trip") == std::string::npos);
}

TEST_CASE("plensim check shows the targets an overlapped target loop over DDR has in flight at a stop", "[cli][check]") {
    // Table 3 row 6: depth 21 + 64 + 4 = 89 at the port's II 22, so ceil(89 / 22) - 1 = 4 targets
    // have started when the stopping target's flag is known (docs/plen-module.md)
    CHECK(check_paper_row("06_combination.yaml")
              .find("BS2bc target loop      depth   89, II=22 (memory ports: m_axi_census, 22 accesses/iteration over 1 port); "
                    "4 targets in flight at a stop (flushed)\n") != std::string::npos);
}

TEST_CASE("plensim check warns that an early-termination distance of 2 cannot halve a one-cycle recurrence", "[cli][check]") {
    // Combination, overlapped flag: the recurrence is the flag's compare, hls_operators.compare_cycles
    // 1, and ceil(1 / 2) = 1; the II stays the port's 22 (docs/design-keys.md)
    const test::TempDir tmp("check_distance", "plensim_check_");
    const test::RunResult r = run_plensim(tmp, "check " + quoted(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/06_combination.yaml") +
                                                   " --set plen_module.best_match.early_termination_distance=2");
    REQUIRE(r.status == 0);
    CHECK(r.err == "plensim: warning: <command line>: key 'plen_module.best_match.early_termination_distance' has no effect: the "
                   "recurrence it divides takes 1 cycle (hls_operators.compare_cycles), whose bound on the target loop's II is 1 at any "
                   "distance\n");
    CHECK(r.out.find("II=22 (memory ports") != std::string::npos);
}

TEST_CASE("plensim check gives no distance warning for a distance an included file sets", "[cli][check]") {
    // the included file's choice, as the other "has no effect" notes treat it (docs/design-keys.md)
    const test::TempDir tmp("check_distance_inherited", "plensim_check_");
    test::write_file(tmp / "inc.yaml", "include: " + std::string(PLENSIM_SOURCE_DIR) +
                                           "/configs/paper/06_combination.yaml\nplen_module:\n  best_match:\n    early_termination_distance: 2\n");
    test::write_file(tmp / "top.yaml", "include: inc.yaml\n");
    const test::RunResult r = run_plensim(tmp, "check " + quoted(tmp / "top.yaml"));
    REQUIRE(r.status == 0);
    CHECK(r.err.find("early_termination_distance") == std::string::npos);
}

TEST_CASE("plensim check gives no distance warning where the strict flag's recurrence is the whole iteration", "[cli][check]") {
    // strict: the 89-cycle iteration over distance 2 bounds the II at 45 (docs/paper.md row 2's 89)
    const test::TempDir tmp("check_distance_strict", "plensim_check_");
    const test::RunResult r = run_plensim(tmp, "check " + quoted(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/06_combination.yaml") +
                                                   " --set plen_module.best_match.early_termination_flag=strict"
                                                   " --set plen_module.best_match.early_termination_distance=2");
    REQUIRE(r.status == 0);
    CHECK(r.err.find("early_termination_distance") == std::string::npos);
    CHECK(r.out.find("II=45 (recurrence: early-termination flag before the next target (strict), 89 cycles over distance 2)") != std::string::npos);
}

TEST_CASE("plensim check warns of a key the design sets without effect, one line each, and still prints the figures", "[cli][check]") {
    const test::TempDir tmp("check_notes", "plensim_check_");
    // The final design pipelines the target loop, so HLS unrolls the candidate loop inside it fully.
    const test::RunResult r = run_plensim(tmp, "check --set plen_module.best_match.candidate_loop.unroll_factor=4");
    REQUIRE(r.status == 0);
    CHECK(r.err == "plensim: warning: <command line>: key 'plen_module.best_match.candidate_loop.unroll_factor' has no effect: "
                   "HLS fully unrolls the candidate loop inside the pipelined target loop "
                   "(plen_module.best_match.target_loop.pipelined: true)\n");
    CHECK(r.out.find("HLS-style estimate 6817428 cycles") != std::string::npos);   // the same design as without the key
}

TEST_CASE("plensim check warns when the design's fixed point cannot hold the depths of the camera's lens types", "[cli][check]") {
    const test::TempDir tmp("check_fixed_narrow", "plensim_check_");
    // The final design's Q8.8 holds 255.996; Q6.8 holds 63.9961, below lens type 2's depth_max of
    // 100 on the embedded R5-like scene (the search's chance matches reach 162.2, beyond every range).
    const test::RunResult r = run_plensim(tmp, "check --set plen_module.algorithm.fixed_integer_bits=6");
    REQUIRE(r.status == 0);
    CHECK(r.err == "plensim: warning: <command line>: key 'plen_module.algorithm.fixed_integer_bits': Q6.8 holds virtual depths "
                   "up to 63.9961, this camera's search and lens types reach 100; larger ones saturate\n");
}

TEST_CASE("plensim check warns that a candidate unroll factor above M unrolls the loop fully, and schedules it as M", "[cli][check]") {
    const test::TempDir tmp("check_unroll_above_m", "plensim_check_");
    const std::string row3 = quoted(std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/03_bs3bc_temporal.yaml");
    // The embedded R5-like scene has M = round(d_L - b_mu) = 22 candidates a target (Eq. 15).
    const test::RunResult above = run_plensim(tmp, "check " + row3 + " --set plen_module.best_match.candidate_loop.unroll_factor=40");
    const test::RunResult at_m = run_plensim(tmp, "check " + row3 + " --set plen_module.best_match.candidate_loop.unroll_factor=22");
    REQUIRE(above.status == 0);
    REQUIRE(at_m.status == 0);
    CHECK(above.err == "plensim: warning: <command line>: key 'plen_module.best_match.candidate_loop.unroll_factor' is 40, more than "
                       "this camera's 22 candidates a target (M, Eq. 15): the loop is unrolled fully (factor 22)\n");
    CHECK(at_m.err.empty());   // a factor of M is a full unroll as written: nothing to say
    CHECK(above.out == at_m.out);
}

TEST_CASE("plensim check warns that a target unroll factor above the targets a pixel unrolls the loop fully", "[cli][check]") {
    const test::TempDir tmp("check_target_unroll_above", "plensim_check_");
    // The embedded R5-like scene's plan has 18 targets a pixel (docs/paper.md, "18 targets").
    const test::RunResult r = run_plensim(tmp, "check --set plen_module.best_match.target_loop.unroll_factor=30");
    const test::RunResult at_n = run_plensim(tmp, "check --set plen_module.best_match.target_loop.unroll_factor=18");
    REQUIRE(r.status == 0);
    REQUIRE(at_n.status == 0);
    CHECK(r.err == "plensim: warning: <command line>: key 'plen_module.best_match.target_loop.unroll_factor' is 30, more than "
                   "this camera's 18 targets a pixel: the loop is unrolled fully (factor 18)\n");
    CHECK(at_n.err.empty());
    CHECK(r.out == at_n.out);   // scheduled as the full unroll
}

TEST_CASE("plensim check shows the search's pixel loop rolled, with its entry and exit on every slice", "[cli][check]") {
    // The final design on the embedded 512 x 512 scene, scanned by columns: the pixel loop holds the
    // target loop, so it is not pipelined; its longest iteration is a pixel searching all 18
    // targets, 26 cycles (the reference fetch 3: BRAM 2 + compare 1; the target loop's entry and
    // exit 2; 18 targets at II 1 of depth 4: 4 + 17), and it is entered on each of the 512 column slices.
    const test::TempDir tmp("check_pixel_loop", "plensim_check_");
    const test::RunResult r = run_plensim(tmp, "check");
    REQUIRE(r.status == 0);
    CHECK(r.out.find("  BS1bc pixel loop       depth   26, not pipelined (holds the target loop); entry and exit 2 cycles on "
                     "each of 512 slices\n") != std::string::npos);
    const test::RunResult j = run_plensim(tmp, "check --json");
    REQUIRE(j.status == 0);
    const nlohmann::json loop = nlohmann::json::parse(j.out)["schedule"]["best_match_pixel_loop"];
    CHECK(loop["pipelined"] == false);
    CHECK(loop["depth_cycles"] == 26);
    CHECK(loop["executions"] == 512);
    CHECK(loop["executed_per"] == "slice");
}

TEST_CASE("plensim check counts a per-lens buffer's pixel loop once a lens", "[cli][check]") {
    // The embedded scene has 620 lenses (test_paper_rows.cpp: the lens grid's 619 + depth 12).
    const test::TempDir tmp("check_pixel_loop_lens", "plensim_check_");
    const test::RunResult r =
        run_plensim(tmp, "check " + quoted(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/baseline.yaml") +
                             " --json --set plen_module.best_match.census_storage=lens_buffer");
    REQUIRE(r.status == 0);
    const nlohmann::json loop = nlohmann::json::parse(r.out)["schedule"]["best_match_pixel_loop"];
    CHECK(loop["executions"] == 620);
    CHECK(loop["executed_per"] == "lens");
}

TEST_CASE("plensim check takes one KEY=VALUE a --set, so the design file may follow it", "[cli][check]") {
    // `--set K=V design.yaml`: the design is the positional, not a second override (nor an error
    // "expected key=value, got 'design.yaml'"); a second override needs its own --set.
    const test::TempDir tmp("check_set_then_design", "plensim_check_");
    const std::string baseline = quoted(std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/baseline.yaml");
    const test::RunResult r = run_plensim(tmp, "check --set plen_module.memory.max_outstanding=4 " + baseline);
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    CHECK(r.out.rfind("design            baseline", 0) == 0);
    CHECK(r.out.find("4 outstanding") != std::string::npos);
    const test::RunResult two = run_plensim(tmp, "check --set plen_module.memory.max_outstanding=4 hls.maxi_latency_cycles=0 " + baseline);
    CHECK(two.status == 2);
    // the second word became the design, so the design is the one left over; the line says why
    CHECK(two.err.find("(a --set takes one KEY=VALUE: give each override its own --set)") != std::string::npos);
}
