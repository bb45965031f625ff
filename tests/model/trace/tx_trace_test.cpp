// Transaction trace (model/trace/tx_trace.h, `plensim run --trace-tx`): Chrome/Perfetto JSON that
// agrees with the report and with the VCD. Each test case runs in its own process.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "kernels/errors.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"
#include "model/config/config.h"
#include "model/system/plen_system.h"
#include "model/trace/tx_trace.h"
#include "tests/support/vcd_reader.h"

using namespace plensim;
namespace fs = std::filesystem;
using test::read_vcd;
using test::vcd;

namespace {

std::string design(const std::string& name) { return std::string(PLENSIM_SOURCE_DIR) + "/configs/designs/" + name; }

system::frame_inputs small_scene() {
    const RenderedScene r = render_scene(builtin_scene("small"));
    return {r.raw, r.calibration, r.truth, {{"scene", "small"}}};
}

// A fresh, empty directory for one test's files.
fs::path scratch_dir(const std::string& tag) {
    const fs::path d = fs::temp_directory_path() / ("plensim_tx_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

nlohmann::json read_json(const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

std::uint64_t ps_of_us(double us) { return static_cast<std::uint64_t>(std::llround(us * 1e6)); }

// pid of a process name and tid of a (pid, thread name) from the "M" events.
struct track_names {
    std::map<std::string, int> pid;
    std::map<std::pair<int, std::string>, int> tid;
};

track_names names_of(const nlohmann::json& trace) {
    track_names n;
    for (const auto& e : trace["traceEvents"]) {
        if (e["ph"] != "M") continue;
        if (e["name"] == "process_name") n.pid[e["args"]["name"].get<std::string>()] = e["pid"].get<int>();
        if (e["name"] == "thread_name")
            n.tid[{e["pid"].get<int>(), e["args"]["name"].get<std::string>()}] = e["tid"].get<int>();
    }
    return n;
}


struct traced_run {
    system::frame_outputs out;
    nlohmann::json trace;
};

traced_run run_traced(const fs::path& dir, const std::string& vcd_path = "",
                      const std::string& design_file = design("final.yaml")) {
    const config::Config cfg = config::Config::load(design_file);
    const fs::path json = dir / "trace.json";
    traced_run r;
    r.out = system::run_frame(cfg, small_scene(), vcd_path, json.string());
    r.trace = read_json(json);
    return r;
}

}  // namespace

TEST_CASE("The transaction trace is trace-event JSON with named tracks and the report's transaction counts",
          "[trace]") {
    const fs::path dir = scratch_dir("counts");
    const traced_run r = run_traced(dir);
    // Nothing but the trace (no partial file left behind).
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}) == 1);
    REQUIRE(r.trace.contains("traceEvents"));
    REQUIRE(r.trace["traceEvents"].is_array());
    CHECK_FALSE(r.trace["otherData"]["truncated"].get<bool>());
    // Tracing does not move time: the pinned cycle count of test_end_to_end.cpp.
    CHECK(r.out.report["execution_cycles"].get<std::uint64_t>() == 406521);

    const track_names n = names_of(r.trace);
    REQUIRE(n.pid.count("Plen-Module"));
    REQUIRE(n.pid.count("DDR4"));
    const int plen = n.pid.at("Plen-Module");
    for (const char* s : {"preprocessing", "census", "best_match", "depth_evaluation", "control"})
        CHECK(n.tid.count({plen, s}) == 1);
    CHECK(n.tid.count({n.pid.at("DDR4"), "bank 0"}) == 1);
    CHECK(n.tid.count({n.pid.at("S_AXI_HP0_FPD"), "read"}) == 1);

    std::map<int, std::uint64_t> slices_per_pid;
    std::uint64_t ddr_bytes = 0;
    std::map<std::string, int> instants;
    for (const auto& e : r.trace["traceEvents"]) {
        REQUIRE(e.contains("ph"));
        REQUIRE(e["pid"].is_number_integer());
        if (e["ph"] == "X") {
            CHECK(e["ts"].is_number());
            CHECK(e["dur"].get<double>() >= 0.0);
            ++slices_per_pid[e["pid"].get<int>()];
            if (e["pid"] == n.pid.at("DDR4")) {
                ddr_bytes += e["args"]["bytes"].get<std::uint64_t>();
                const std::string outcome = e["args"]["outcome"];
                CHECK((outcome == "hit" || outcome == "miss" || outcome == "conflict"));
            }
        } else if (e["ph"] == "i") {
            ++instants[e["name"].get<std::string>()];
        }
    }
    for (std::size_t p = 0; p < 4; ++p) {
        const auto& h = r.out.report["hp_ports"][p];
        const std::uint64_t expected = h["read_transactions"].get<std::uint64_t>() + h["write_transactions"].get<std::uint64_t>();
        const std::string port = "S_AXI_HP" + std::to_string(p) + "_FPD";
        const std::uint64_t got = n.pid.count(port) ? slices_per_pid[n.pid.at(port)] : 0;
        INFO(port);
        CHECK(got == expected);
    }
    CHECK(r.out.report["hp_ports"][0]["read_transactions"].get<std::uint64_t>() > 0);
    CHECK(ddr_bytes == r.out.report["ddr"]["bytes_read"].get<std::uint64_t>() +
                           r.out.report["ddr"]["bytes_written"].get<std::uint64_t>());
    CHECK(instants["ap_start"] == 1);
    CHECK(instants["ap_done"] == 1);
    CHECK(instants["interrupt"] == 1);
    fs::remove_all(dir);
}

TEST_CASE("The VCD and the transaction trace show the same events at the same times", "[trace]") {
    const fs::path dir = scratch_dir("vcd");
    const traced_run r = run_traced(dir, (dir / "run.vcd").string());
    const vcd v = read_vcd(dir / "run.vcd");
    REQUIRE(v.timescale_ps == 1);
    const track_names n = names_of(r.trace);
    const int plen = n.pid.at("Plen-Module");
    const int control = n.tid.at({plen, "control"}), census = n.tid.at({plen, "census"});
    const int hp0 = n.pid.at("S_AXI_HP0_FPD");

    std::map<std::string, std::uint64_t> instant_ps;
    std::uint64_t first_hp0_read_ps = UINT64_MAX, census_start_ps = UINT64_MAX, census_end_ps = 0;
    for (const auto& e : r.trace["traceEvents"]) {
        if (e["ph"] == "i" && e["tid"] == control) instant_ps[e["name"].get<std::string>()] = ps_of_us(e["ts"].get<double>());
        if (e["ph"] != "X") continue;
        const std::uint64_t ts = ps_of_us(e["ts"].get<double>());
        if (e["pid"] == hp0 && e["name"] == "read") first_hp0_read_ps = std::min(first_hp0_read_ps, ts);
        if (e["tid"] == census && ts < census_start_ps) {
            census_start_ps = ts;
            census_end_ps = ts + ps_of_us(e["dur"].get<double>());
        }
    }
    CHECK(instant_ps.at("ap_start") == v.first_change("plen.ap_start", "1"));
    CHECK(instant_ps.at("ap_done") == v.first_change("plen.ap_done", "1"));
    CHECK(instant_ps.at("interrupt") == v.first_change("plen.interrupt", "1"));
    CHECK(first_hp0_read_ps == v.first_change_from_zero("S_AXI_HP0_FPD.rd_outstanding"));
    // The census stage's first busy interval: its rising and its falling edge.
    const std::string busy = v.id("plen.census.busy");
    std::uint64_t rise = 0, fall = 0;
    for (const auto& [t, value] : v.changes.at(busy)) {
        if (t > 0 && value == "1" && rise == 0) rise = t;
        else if (rise != 0 && value == "0") {
            fall = t;
            break;
        }
    }
    CHECK(census_start_ps == rise);
    CHECK(census_end_ps == fall);
    fs::remove_all(dir);
}

TEST_CASE("The census stage's stalled and blocked slices in the trace cover exactly the VCD's intervals", "[trace]") {
    const fs::path dir = scratch_dir("stalled");
    const traced_run r = run_traced(dir, (dir / "run.vcd").string());
    const vcd v = read_vcd(dir / "run.vcd");
    const track_names n = names_of(r.trace);
    for (const char* kind : {"stalled", "blocked"}) {
        INFO(kind);
        const int track = n.tid.at({n.pid.at("Plen-Module"), std::string("census ") + kind});
        std::uint64_t trace_ps = 0, slices = 0;
        for (const auto& e : r.trace["traceEvents"])
            if (e["ph"] == "X" && e["tid"] == track) {
                CHECK(e["name"] == kind);
                trace_ps += ps_of_us(e["dur"].get<double>());
                ++slices;
            }
        const vcd::high_time high = v.high(std::string("plen.census.") + kind);
        REQUIRE(slices > 0);
        CHECK(trace_ps == high.total_ps);
        CHECK(slices <= high.intervals);   // intervals that touch in one time step merge into one slice
    }
    fs::remove_all(dir);
}

TEST_CASE("Without --trace-tx no trace file is written", "[trace]") {
    const fs::path dir = scratch_dir("off");
    const fs::path before = fs::current_path();
    fs::current_path(dir);
    const config::Config cfg = config::Config::load(design("final.yaml"));
    const system::frame_outputs out = system::run_frame(cfg, small_scene());
    fs::current_path(before);
    CHECK(out.golden_equal);
    CHECK(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST_CASE("A run that fails writes no trace and leaves no partial file", "[trace]") {
    // The failure must come after the recorder has opened its partial file: a VCD in a directory
    // that does not exist is refused after the transaction recorder is made (plen_system.cpp,
    // run_frame), so only the recorder's own clean-up can leave `dir` empty.
    const fs::path dir = scratch_dir("fail");
    const config::Config cfg = config::Config::load(design("final.yaml"));
    const std::string vcd = (dir / "missing" / "run.vcd").string();
    CHECK_THROWS_WITH(system::run_frame(cfg, small_scene(), vcd, (dir / "trace.json").string()),
                      Catch::Matchers::StartsWith(vcd + ": cannot create the VCD file"));
    CHECK(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST_CASE("A recorder destroyed without commit removes its partial file", "[trace]") {
    const fs::path dir = scratch_dir("abandon");
    {
        trace::tx_recorder rec((dir / "t.json").string());
        const auto t = rec.add_track("group", "row");
        rec.slice(t, "x", sc_core::sc_time(1, sc_core::SC_NS), sc_core::sc_time(2, sc_core::SC_NS));
        CHECK(fs::exists(rec.partial_path()));
    }
    CHECK(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST_CASE("An unwritable trace path is an input error naming it", "[trace]") {
    const config::Config cfg = config::Config::load(design("final.yaml"));
    CHECK_THROWS_AS(system::run_frame(cfg, small_scene(), "", "/nonexistent-dir/trace.json"), InputError);
    CHECK_THROWS_WITH(system::run_frame(cfg, small_scene(), "", "/nonexistent-dir/trace.json"),
                      Catch::Contains("/nonexistent-dir/trace.json: cannot create the transaction trace file"));
}

TEST_CASE("A trace path that is a directory is an input error", "[trace]") {
    const fs::path dir = scratch_dir("trace_is_dir");
    const config::Config cfg = config::Config::load(design("final.yaml"));
    CHECK_THROWS_WITH(system::run_frame(cfg, small_scene(), "", dir.string()),
                      Catch::Contains(dir.string() + ": is a directory, not a transaction trace file"));
    CHECK(fs::is_empty(dir));
    fs::remove_all(dir);
}

TEST_CASE("An unwritable VCD path is an input error naming it", "[trace][vcd]") {
    // SystemC itself would only find out when the simulation starts, and report an internal error.
    const config::Config cfg = config::Config::load(design("final.yaml"));
    CHECK_THROWS_WITH(system::run_frame(cfg, small_scene(), "/nonexistent-dir/run.vcd"),
                      Catch::Contains("/nonexistent-dir/run.vcd: cannot create the VCD file"));
}

TEST_CASE("A VCD path that is a directory is an input error, and no partial file is left", "[trace][vcd]") {
    const fs::path dir = scratch_dir("vcd_is_dir");
    const config::Config cfg = config::Config::load(design("final.yaml"));
    CHECK_THROWS_WITH(system::run_frame(cfg, small_scene(), dir.string()), Catch::Contains(dir.string() + ": is a directory, not a VCD file"));
    CHECK(fs::is_empty(dir));
    CHECK_FALSE(fs::exists(dir.string() + ".partial." + std::to_string(::getpid()) + ".vcd"));
    fs::remove_all(dir);
}

TEST_CASE("Recorder: overlapping slices go to lanes, levels merge across a time step, the limit is reported",
          "[trace]") {
    const fs::path dir = scratch_dir("recorder");
    const fs::path path = dir / "t.json";
    using sc_core::sc_time;
    using sc_core::SC_NS;
    {
        trace::tx_recorder rec(path.string(), 4);
        const auto a = rec.add_track("port", "read");
        const auto b = rec.add_track("stage \"x\"", "busy");
        rec.slice(a, "read", sc_time(0, SC_NS), sc_time(10, SC_NS), {trace::tx_arg::hex("address", 0xff),
                                                                      trace::tx_arg::ns("latency_ns", sc_time(937, sc_core::SC_PS))});
        rec.slice(a, "read", sc_time(5, SC_NS), sc_time(15, SC_NS));    // overlaps: second lane
        rec.slice(a, "read", sc_time(10, SC_NS), sc_time(20, SC_NS));   // fits after the first
        rec.level(b, true, sc_time(1, SC_NS));
        rec.level(b, false, sc_time(3, SC_NS));
        rec.level(b, true, sc_time(3, SC_NS));   // same time step: one slice 1..4 ns
        rec.level(b, false, sc_time(4, SC_NS));
        rec.instant(b, "late", sc_time(50, SC_NS));   // of the 5 events the one that starts last: dropped
        rec.commit(sc_time(30, SC_NS));
        CHECK(rec.events_written() == 4);
        CHECK(rec.events_dropped() == 1);
    }
    const nlohmann::json j = read_json(path);
    CHECK(j["otherData"]["truncated"].get<bool>());
    CHECK(j["otherData"]["events_dropped"].get<int>() == 1);
    const track_names n = names_of(j);
    const int port = n.pid.at("port");
    const int lane1 = n.tid.at({port, "read"}), lane2 = n.tid.at({port, "read #2"});
    std::vector<nlohmann::json> x;
    for (const auto& e : j["traceEvents"])
        if (e["ph"] == "X") x.push_back(e);
    // Under a limit the kept events are written in order of their start: read 0, busy 1, read 5, read 10.
    REQUIRE(x.size() == 4);
    CHECK(x[0]["tid"] == lane1);
    CHECK(x[0]["args"]["address"] == "0xff");
    CHECK(x[0]["args"]["latency_ns"].get<double>() == Approx(0.937));
    CHECK(ps_of_us(x[1]["ts"].get<double>()) == 1000);
    CHECK(ps_of_us(x[1]["dur"].get<double>()) == 3000);
    CHECK(x[2]["tid"] == lane2);
    CHECK(x[3]["tid"] == lane1);
    CHECK(n.pid.count("stage \"x\"") == 1);   // names are escaped
    fs::remove_all(dir);
}

TEST_CASE("Recorder: under a limit the events that start first are kept, whatever order they were recorded in", "[trace]") {
    // A module books transactions ahead of simulated time: the slice at 100 ns is recorded first,
    // then two that start earlier. With room for 2 the file holds 0 ns and 10 ns, not 100 ns.
    const fs::path dir = scratch_dir("recorder_prefix");
    const fs::path path = dir / "t.json";
    using sc_core::sc_time;
    using sc_core::SC_NS;
    {
        trace::tx_recorder rec(path.string(), 2);
        const auto a = rec.add_track("port", "read");
        const auto b = rec.add_track("port", "write");
        rec.slice(a, "read", sc_time(100, SC_NS), sc_time(110, SC_NS));
        rec.slice(b, "write", sc_time(0, SC_NS), sc_time(5, SC_NS));
        rec.slice(a, "read", sc_time(10, SC_NS), sc_time(20, SC_NS));
        rec.commit(sc_time(200, SC_NS));
        CHECK(rec.events_written() == 2);
        CHECK(rec.events_dropped() == 1);
    }
    const nlohmann::json j = read_json(path);
    std::vector<std::uint64_t> starts;
    for (const auto& e : j["traceEvents"])
        if (e["ph"] == "X") starts.push_back(ps_of_us(e["ts"].get<double>()));
    CHECK(starts == std::vector<std::uint64_t>{0, 10'000});
    fs::remove_all(dir);
}

namespace {

// A recorder of `dir`/t.json with an event limit (0 = none) and a growth warning at `bytes`, whose
// warnings are collected in `told`, and one track of reads.
struct growth_recorder {
    std::vector<trace::trace_growth> told;
    trace::tx_recorder rec;
    trace::tx_recorder::track reads;
    growth_recorder(const fs::path& dir, std::uint64_t event_limit, std::uint64_t bytes)
        : rec((dir / "t.json").string(), event_limit, {bytes, [this](const trace::trace_growth& g) { told.push_back(g); }}),
          reads(rec.add_track("port", "read")) {}
    // Read number i: 5 ns long, 10 ns after the one before.
    void read(int i) { rec.slice(reads, "read", sc_core::sc_time(10 * i, sc_core::SC_NS), sc_core::sc_time(10 * i + 5, sc_core::SC_NS)); }
    void commit() { rec.commit(sc_core::sc_time(1, sc_core::SC_US)); }
};

}  // namespace

TEST_CASE("Recorder: a growth warning is given once, when the file passes its size", "[trace]") {
    const fs::path dir = scratch_dir("recorder_growth");
    {
        // 200 bytes: the file's 40-byte head, then 71 bytes for the first slice and 73 for each next
        // (",\n" before it) make 111, 184, 257: the third slice passes 200.
        growth_recorder g(dir, 0, 200);
        std::uint64_t bytes_before_warning = 0, events_at_warning = 0;
        for (int i = 0; i < 10; ++i) {
            const std::uint64_t before = g.rec.bytes_written();
            g.read(i);
            if (g.told.size() == 1 && events_at_warning == 0) {
                bytes_before_warning = before;
                events_at_warning = g.rec.events_written();
            }
        }
        g.commit();
        REQUIRE(g.told.size() == 1);
        CHECK(bytes_before_warning < 200);   // the event before did not pass the size
        CHECK(g.told[0].bytes >= 200);
        CHECK(g.told[0].events == events_at_warning);
        CHECK(g.told[0].events == 3);
        CHECK_FALSE(g.told[0].held_in_memory);
    }
    fs::remove_all(dir);
}

TEST_CASE("Recorder: under an event limit the growth warning counts the events held in memory", "[trace]") {
    const fs::path dir = scratch_dir("recorder_growth_limit");
    {
        // Each kept event costs at least sizeof(event) (two strings and the times, over 64 bytes):
        // five of them pass 320 bytes, while nothing but the head has reached the file.
        growth_recorder g(dir, 100, 320);
        for (int i = 0; i < 5; ++i) g.read(i);
        REQUIRE(g.told.size() == 1);
        CHECK(g.told[0].held_in_memory);
        CHECK(g.told[0].events <= 5);
        CHECK(g.told[0].bytes >= 320);
        CHECK(g.rec.bytes_written() < 320);
        g.commit();
    }
    fs::remove_all(dir);
}

TEST_CASE("Recorder: a growth warning of size 0 is never given", "[trace]") {
    const fs::path dir = scratch_dir("recorder_growth_off");
    {
        growth_recorder g(dir, 0, 0);
        for (int i = 0; i < 100; ++i) g.read(i);
        g.commit();
        CHECK(g.told.empty());
    }
    fs::remove_all(dir);
}

TEST_CASE("A pipelined target loop with the census codes in DDR issues its reads one a PL cycle, never two at once",
          "[trace]") {
    // Combination: the target loop pipelined at II 22 on the one m_axi port, its 22 candidate reads
    // in the port's cycles 0-21 (UG1399: one address a cycle). A PL cycle at 200 MHz is 5 ns, so
    // no two census reads (single 4-byte beats) go out less than 5 ns apart.
    const fs::path dir = scratch_dir("slots");
    const traced_run r = run_traced(dir, "", std::string(PLENSIM_SOURCE_DIR) + "/configs/paper/06_combination.yaml");
    const track_names n = names_of(r.trace);
    const int hp0 = n.pid.at("S_AXI_HP0_FPD");
    std::vector<double> issue_ns;
    for (const auto& e : r.trace["traceEvents"])
        if (e["ph"] == "X" && e["pid"] == hp0 && e["args"]["bytes"].get<std::uint64_t>() <= 8 &&
            e["name"].get<std::string>().find("read") != std::string::npos)
            issue_ns.push_back(e["args"]["issue_ns"].get<double>());
    REQUIRE(issue_ns.size() > 10000);
    std::sort(issue_ns.begin(), issue_ns.end());
    double closest_ns = 1e300;
    for (std::size_t i = 1; i < issue_ns.size(); ++i) closest_ns = std::min(closest_ns, issue_ns[i] - issue_ns[i - 1]);
    CHECK(closest_ns == Approx(5.0).margin(1e-6));
    fs::remove_all(dir);
}
