// YAML configuration: includes, overrides, typed access, errors, resolved dump and hash.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "kernels/errors.h"
#include "model/config/config.h"

using plensim::InputError;
using namespace plensim::config;
namespace fs = std::filesystem;

namespace {

// A fresh directory per test case, removed at the end.
class TempDir {
public:
    TempDir() {
        std::string pattern = (fs::temp_directory_path() / "plensim-config-XXXXXX").string();
        if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
        path_ = pattern;
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    fs::path write(const std::string& name, const std::string& text) const {
        const fs::path file = path_ / name;
        fs::create_directories(file.parent_path());
        std::ofstream(file) << text;
        return file;
    }
    const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

std::string error_of(const std::function<void()>& action) {
    try {
        action();
    } catch (const InputError& e) {
        return e.what();
    }
    return "<no error>";
}

}  // namespace

TEST_CASE("config: include merges and the including file overrides", "[config]") {
    TempDir dir;
    dir.write("platform/base.yaml",
              "ddr4_controller:\n"
              "  cl_cycles: 15\n"
              "  trcd_cycles: 15\n"
              "clock:\n"
              "  pl_mhz: 200\n");
    const fs::path design = dir.write("design.yaml",
                                      "include: platform/base.yaml\n"
                                      "ddr4_controller:\n"
                                      "  cl_cycles: 16\n");
    const Config cfg = Config::load(design);
    CHECK(cfg.get<int>("ddr4_controller.cl_cycles") == 16);   // overridden
    CHECK(cfg.get<int>("ddr4_controller.trcd_cycles") == 15); // kept from the include
    CHECK(cfg.get_mhz("clock.pl_mhz") == 200.0);
    CHECK(cfg.origin("ddr4_controller.cl_cycles").to_string() == design.string() + ":3");
    CHECK(cfg.origin("ddr4_controller.trcd_cycles").line == 3);
    CHECK(cfg.origin("ddr4_controller.trcd_cycles").file == (dir.path() / "platform/base.yaml").string());
}

TEST_CASE("config: a quoted value the file ends inside is an error at its line, not the rest of the file", "[config]") {
    // yaml-cpp read `name: "abc` to the end of the file as one value: the keys after it were lost.
    CHECK_THROWS_WITH(Config::parse("plen_module:\n  name: \"abc\n  channel_depth_slices: 0\n", "q.yaml"),
                      "q.yaml:2: a quoted value whose closing \" is missing (it would run to the end of the file)");
    CHECK_THROWS_WITH(Config::parse("a: 'it''s\nb: 1\n", "q.yaml"),
                      "q.yaml:1: a quoted value whose closing ' is missing (it would run to the end of the file)");
    // Escaped and doubled quotes inside a closed value are the value's own.
    CHECK(Config::parse("a: \"say \\\"hi\\\"\"\nb: 'it''s'\n", "q.yaml").get<std::string>("b") == "it's");
}

TEST_CASE("config: later includes override earlier ones", "[config]") {
    TempDir dir;
    dir.write("a.yaml", "x:\n  v: 1\n  w: 1\n");
    dir.write("b.yaml", "x:\n  v: 2\n");
    const Config cfg = Config::load(dir.write("top.yaml", "include: [a.yaml, b.yaml]\n"));
    CHECK(cfg.get<int>("x.v") == 2);
    CHECK(cfg.get<int>("x.w") == 1);
}

TEST_CASE("config: a second include key is a duplicate key, not a file left unread", "[config]") {
    TempDir dir;
    dir.write("a.yaml", "x:\n  n: 1\n");
    dir.write("b.yaml", "x:\n  n: 2\n");
    const fs::path top = dir.write("top.yaml", "include: a.yaml\ninclude: b.yaml\n");
    CHECK(error_of([&] { Config::load(top); }) ==
          top.string() + ":2: duplicate key 'include' (first at line 1; give several files as one list, include: [a.yaml, b.yaml])");
}

TEST_CASE("config: files() lists the design, then its includes in the order they were read", "[config]") {
    TempDir dir;
    dir.write("a.yaml", "x:\n  n: 1\n");
    dir.write("c.yaml", "x:\n  m: 3\n");
    dir.write("b.yaml", "include: c.yaml\nx:\n  n: 2\n");
    const fs::path top = dir.write("top.yaml", "include: [a.yaml, b.yaml]\n");
    const Config cfg = Config::load(top);
    REQUIRE(cfg.files().size() == 4);
    CHECK(fs::path(cfg.files()[0]).filename() == "top.yaml");
    CHECK(fs::path(cfg.files()[1]).filename() == "a.yaml");
    CHECK(fs::path(cfg.files()[2]).filename() == "b.yaml");
    CHECK(fs::path(cfg.files()[3]).filename() == "c.yaml");
}

TEST_CASE("config: include cycle is an error", "[config]") {
    TempDir dir;
    dir.write("a.yaml", "include: b.yaml\n");
    dir.write("b.yaml", "include: a.yaml\n");
    CHECK_THAT(error_of([&] { Config::load(dir.path() / "a.yaml"); }),
               Catch::Contains("include cycle: a.yaml -> b.yaml -> a.yaml"));
}

TEST_CASE("config: missing include names the including file and line", "[config]") {
    TempDir dir;
    const fs::path top = dir.write("top.yaml", "x:\n  v: 1\ninclude: nowhere.yaml\n");
    CHECK_THAT(error_of([&] { Config::load(top); }), Catch::StartsWith(top.string() + ":3: cannot open"));
}

TEST_CASE("config: a missing relative include says where it was looked for: beside the including file", "[config]") {
    TempDir dir;
    const fs::path top = dir.write("top.yaml", "include: final.yaml\n");
    CHECK(error_of([&] { Config::load(top); }) ==
          top.string() + ":1: cannot open 'final.yaml': no such file (an include is relative to the file that includes it: " +
              (dir.path() / "final.yaml").string() + ")");
}

TEST_CASE("config: unknown key error names file and line", "[config]") {
    TempDir dir;
    const fs::path file = dir.write("cfg.yaml",
                                    "ddr4_controller:\n"
                                    "  cl_cycles: 15\n"
                                    "  cl_cylces: 16\n");
    const Config cfg = Config::load(file);
    CHECK(cfg.get<int>("ddr4_controller.cl_cycles") == 15);
    CHECK(error_of([&] { cfg.check_all_used(); }) ==
          file.string() + ":3: unknown key 'ddr4_controller.cl_cylces' (not read by the model; did you mean 'ddr4_controller.cl_cycles'?)");
}

TEST_CASE("config: a missing absolute include is only said to be missing", "[config]") {
    TempDir dir;
    const fs::path top = dir.write("top.yaml", "include: /nonexistent_plensim_dir/x.yaml\n");
    CHECK(error_of([&] { Config::load(top); }) == top.string() + ":1: cannot open '/nonexistent_plensim_dir/x.yaml': no such file");
}

TEST_CASE("config: an unknown key that ends a key the model reads is told its missing section", "[config]") {
    TempDir dir;
    const fs::path file = dir.write("cfg.yaml", "plen_module:\n  memory:\n    max_outstanding: 4\n");
    Config cfg = Config::load(file);
    cfg.set_assignment("memory.max_outstanding=2");
    CHECK(cfg.get_or<int>("plen_module.memory.max_outstanding", 16) == 4);
    CHECK(error_of([&] { cfg.check_all_used(); }) ==
          "<command line>: unknown key 'memory.max_outstanding' (not read by the model; did you mean "
          "'plen_module.memory.max_outstanding'?)");
}

TEST_CASE("config: an unknown key is matched against the keys read with a default too, within two edits", "[config]") {
    TempDir dir;
    const fs::path file = dir.write("cfg.yaml", "a:\n  chanel_depth: 4\n  zzz: 1\n");
    const Config cfg = Config::load(file);
    CHECK(cfg.get_or<int>("a.channel_depth", 2) == 2);   // absent: the default, but a key the model reads
    CHECK(cfg.get<int>("a.zzz") == 1);
    CHECK(error_of([&] { cfg.check_all_used(); }) ==
          file.string() + ":2: unknown key 'a.chanel_depth' (not read by the model; did you mean 'a.channel_depth'?)");
}

TEST_CASE("config: an unknown key with another unit than the key the model reads is told that key", "[config]") {
    TempDir dir;
    const fs::path file = dir.write("cfg.yaml", "d:\n  tras_ns: 32\n  tras_cycles: 34\n");
    const Config cfg = Config::load(file);
    CHECK(cfg.get_ns("d.tras_ns") == 32.0);
    CHECK(error_of([&] { cfg.check_all_used(); }) ==
          file.string() + ":3: unknown key 'd.tras_cycles' (not read by the model; did you mean 'd.tras_ns'?)");
}

TEST_CASE("config: an unknown key without the unit of the key the model reads is told that key", "[config]") {
    TempDir dir;
    const fs::path file = dir.write("cfg.yaml", "d:\n  clock: 250\n");
    const Config cfg = Config::load(file);
    CHECK(cfg.get_or<double>("d.clock_mhz", 200.0) == 200.0);
    CHECK(error_of([&] { cfg.check_all_used(); }) ==
          file.string() + ":2: unknown key 'd.clock' (not read by the model; did you mean 'd.clock_mhz'?)");
}

TEST_CASE("config: an unknown key that ends several keys the model reads lists them", "[config]") {
    TempDir dir;
    const fs::path file = dir.write("cfg.yaml", "a:\n  latency_cycles: 1\nb:\n  latency_cycles: 2\n");
    Config cfg = Config::load(file);
    cfg.set_assignment("latency_cycles=3");
    CHECK(cfg.get<int>("a.latency_cycles") == 1);
    CHECK(cfg.get<int>("b.latency_cycles") == 2);
    CHECK(error_of([&] { cfg.check_all_used(); }) ==
          "<command line>: unknown key 'latency_cycles' (not read by the model; did you mean one of 'a.latency_cycles', "
          "'b.latency_cycles'?)");
}

TEST_CASE("config: a key the model only asks about (has) is suggested for its misspelling", "[config]") {
    TempDir dir;
    const fs::path file = dir.write("cfg.yaml", "loop:\n  target_iii: 2\n");
    const Config cfg = Config::load(file);
    CHECK_FALSE(cfg.has("loop.target_ii"));   // optional: read only when set
    CHECK(error_of([&] { cfg.check_all_used(); }) ==
          file.string() + ":2: unknown key 'loop.target_iii' (not read by the model; did you mean 'loop.target_ii'?)");
}

TEST_CASE("config: an unknown key far from every key read is only called unknown", "[config]") {
    TempDir dir;
    const fs::path file = dir.write("cfg.yaml", "a:\n  b: 1\n  something_else: 2\n");
    const Config cfg = Config::load(file);
    CHECK(cfg.get<int>("a.b") == 1);
    CHECK(error_of([&] { cfg.check_all_used(); }) ==
          file.string() + ":3: unknown key 'a.something_else' (not read by the model; misspelled?)");
}

TEST_CASE("config: check_all_used passes when everything was read", "[config]") {
    const Config cfg = Config::parse("a:\n  b: 1\n  c: [1, 2]\n", "mem.yaml");
    cfg.get<int>("a.b");
    cfg.get<std::vector<int>>("a.c");
    CHECK_NOTHROW(cfg.check_all_used());
    CHECK(cfg.unused_keys().empty());
}

TEST_CASE("config: a whole number beyond its type names the range it must lie in", "[config]") {
    const Config cfg = Config::parse("a:\n  n: 99999999999999\n  m: -1\n", "p.yaml");
    // unsigned is 32 bits: 99999999999999 and -1 are whole numbers outside [0, 4294967295]
    CHECK(error_of([&] { cfg.get<unsigned>("a.n"); }) ==
          "p.yaml:2: key 'a.n': expected a non-negative integer in [0, 4294967295], got '99999999999999'");
    CHECK(error_of([&] { cfg.get<unsigned>("a.m"); }) == "p.yaml:3: key 'a.m': expected a non-negative integer in [0, 4294967295], got '-1'");
    // with a range of the key's own, that range (an open end is the type's bound)
    CHECK(error_of([&] { cfg.get<int>("a.n", between(1, 4096)); }) == "p.yaml:2: key 'a.n': expected an integer in [1, 4096], got '99999999999999'");
    CHECK(error_of([&] { cfg.get<unsigned>("a.n", at_least(1u)); }) ==
          "p.yaml:2: key 'a.n': expected an integer in [1, 4294967295], got '99999999999999'");
    // a negative number for an unsigned key with a range: the key's range, not the type's [0, ...]
    CHECK(error_of([&] { cfg.get<unsigned>("a.m", between(1u, 255u)); }) ==
          "p.yaml:3: key 'a.m': expected an integer in [1, 255], got '-1'");
}

TEST_CASE("config: wrong type is an error with file and line", "[config]") {
    const Config cfg = Config::parse("hp_port:\n  data_width_bits: wide\n", "p.yaml");
    CHECK(error_of([&] { cfg.get<int>("hp_port.data_width_bits"); }) ==
          "p.yaml:2: key 'hp_port.data_width_bits': expected an integer, got 'wide'");
    const Config list = Config::parse("a:\n  b: [1, 2]\n", "p.yaml");
    CHECK(error_of([&] { list.get<double>("a.b"); }) == "p.yaml:2: key 'a.b': expected a number, got a list");
}

TEST_CASE("config: out-of-range value is an error (II = 0)", "[config]") {
    const Config cfg = Config::parse("hls:\n  target_ii: 0\n", "d.yaml");
    CHECK(error_of([&] { cfg.get<int>("hls.target_ii", at_least(1)); }) ==
          "d.yaml:2: key 'hls.target_ii': expected an integer >= 1, got '0'");
    CHECK(error_of([&] { cfg.get<int>("hls.target_ii", between(1, 16)); }) ==
          "d.yaml:2: key 'hls.target_ii': expected an integer in [1, 16], got '0'");
}

TEST_CASE("config: missing key is an error naming the file", "[config]") {
    const Config cfg = Config::parse("a:\n  b: 1\n", "m.yaml");
    CHECK(error_of([&] { cfg.get<int>("a.c"); }) == "m.yaml:1: missing key 'a.c'");
    CHECK(error_of([&] { cfg.get<int>("z"); }) == "m.yaml: missing key 'z'");
}

TEST_CASE("config: get_or returns the fallback only when absent", "[config]") {
    const Config cfg = Config::parse("a:\n  b: 0\n", "m.yaml");
    CHECK(cfg.get_or("a.x", 7) == 7);
    CHECK(cfg.get_or("a.name", "none") == "none");
    CHECK(error_of([&] { cfg.get_or("a.b", 3, at_least(1)); }) ==
          "m.yaml:2: key 'a.b': expected an integer >= 1, got '0'");
}

TEST_CASE("config: enums from strings", "[config]") {
    enum class Kind { fifo, pipo };
    const Config cfg = Config::parse("c:\n  kind: pipo\n  bad: ping\n", "e.yaml");
    CHECK(cfg.get_enum<Kind>("c.kind", {{"fifo", Kind::fifo}, {"pipo", Kind::pipo}}) == Kind::pipo);
    CHECK(error_of([&] { cfg.get_enum<Kind>("c.bad", {{"fifo", Kind::fifo}, {"pipo", Kind::pipo}}); }) ==
          "e.yaml:3: key 'c.bad': expected one of 'fifo', 'pipo', got 'ping'");
}

TEST_CASE("config: quantity getters require the unit in the key name", "[config]") {
    const Config cfg = Config::parse("x:\n  lat_ns: 60\n  lat: 60\n  size_bytes: -1\n", "u.yaml");
    CHECK(cfg.get_ns("x.lat_ns") == 60.0);
    CHECK_THROWS_AS(cfg.get_ns("x.lat"), std::logic_error);
    CHECK(error_of([&] { cfg.get_bytes("x.size_bytes"); }) ==
          "u.yaml:4: key 'x.size_bytes': expected an integer >= 0, got '-1'");
}

TEST_CASE("config: a value cannot override a section", "[config]") {
    TempDir dir;
    dir.write("base.yaml", "bram:\n  ports: 2\n");
    const fs::path top = dir.write("top.yaml", "include: base.yaml\nbram: 4\n");
    CHECK_THAT(error_of([&] { Config::load(top); }),
               Catch::StartsWith(top.string() + ":2: key 'bram': cannot override a section with a value"));
}

TEST_CASE("config: duplicate keys and dotted keys are errors", "[config]") {
    CHECK(error_of([] { Config::parse("a:\n  b: 1\n  b: 2\n", "d.yaml"); }) ==
          "d.yaml:3: duplicate key 'a.b' (first at line 2)");
    CHECK_THAT(error_of([] { Config::parse("a.b: 1\n", "d.yaml"); }), Catch::StartsWith("d.yaml:1: key 'a.b'"));
}

TEST_CASE("config: an alias inside the node its anchor names is an error naming file and line, not a crash", "[config]") {
    // `sub: *a` repeats the mapping that holds it: a document without end
    CHECK(error_of([] { Config::parse("plen_module: &a\n  sub: *a\n", "a.yaml"); }) ==
          "a.yaml:1: a YAML alias stands inside the node its anchor names (a document without end)");
    Config cfg;
    CHECK(error_of([&] { cfg.set_assignment("plen_module.x=&a [*a]"); }) ==
          "<command line>: key 'plen_module.x': '&a [*a]': a YAML alias stands inside the node its anchor names (a document without end)");
    // an alias that repeats a node elsewhere is fine
    CHECK_NOTHROW(Config::parse("a: &v {n: 1}\nb: *v\n", "ok.yaml"));
}

namespace {
// "a0: &a0 {k0: 1}" and then `levels` mappings a_i of ten aliases of a_(i-1) each, one a line.
std::string aliases_of_aliases(int levels) {
    std::string text = "a0: &a0 {k0: 1}\n";
    for (int i = 1; i <= levels; ++i) {
        const std::string level = std::to_string(i), below = std::to_string(i - 1);
        text += std::string("a") + level + ": &a" + level + " {";
        for (int k = 0; k < 10; ++k) text += std::string(k ? ", k" : "k") + std::to_string(k) + ": *a" + below;
        text += "}\n";
    }
    return text;
}
}  // namespace

TEST_CASE("config: a document whose aliases expand to more than a million values is refused at the line that passes it", "[config]") {
    // Values as a reader meets them: a0 = its mapping, key and value = 3; a_i = 1 + 10 x (key + a_(i-1)):
    // 41, 421, 4211, 42111, 421111, 4211111. The file's top mapping holds 467905 after a5, so a6
    // (line 7) passes 1000000 at its third alias.
    CHECK(error_of([] { Config::parse(aliases_of_aliases(6), "laughs.yaml"); }) ==
          "laughs.yaml:7: the document holds more than 1000000 values, counting each use of an alias (*name) anew; an input of "
          "the model holds a few thousand");
    // a0 to a4 (1 + 4 + 42 + 422 + 4212 + 42112 = 46793 values) are read
    CHECK_NOTHROW(Config::parse(aliases_of_aliases(4), "fine.yaml"));
}

TEST_CASE("config: collections nested deeper than yaml-cpp reads are a syntax error that says so", "[config]") {
    const std::string deep = "x: " + std::string(500, '[') + std::string(500, ']') + "\n";
    CHECK(error_of([&] { Config::parse(deep, "deep.yaml"); }) ==
          "deep.yaml:1: YAML syntax error: collections nested deeper than the reader takes (about 500 levels)");
}

TEST_CASE("config: YAML syntax error names file and line", "[config]") {
    CHECK_THAT(error_of([] { Config::parse("a:\n  b: [1, 2\n", "s.yaml"); }), Catch::StartsWith("s.yaml:"));
}

TEST_CASE("config: resolved dump round-trips", "[config]") {
    TempDir dir;
    dir.write("base.yaml", "ddr4_controller:\n  cl_cycles: 15\n  name: 'DDR4-2133P'\n  list: [1, 2, 3]\n");
    const Config cfg = Config::load(dir.write("top.yaml", "include: base.yaml\nddr4_controller:\n  cl_cycles: 16\n"));
    const std::string dump = cfg.resolved_yaml();
    CHECK(dump.find("include") == std::string::npos);
    const Config again = Config::parse(dump, "resolved.yaml");
    CHECK(again.resolved_yaml() == dump);
    CHECK(again.hash() == cfg.hash());
    CHECK(again.get<int>("ddr4_controller.cl_cycles") == 16);
    CHECK(again.get<std::vector<int>>("ddr4_controller.list") == std::vector<int>{1, 2, 3});
    // The annotated dump only adds comments.
    const Config annotated = Config::parse(cfg.resolved_yaml(DumpOrigins::yes), "annotated.yaml");
    CHECK(annotated.resolved_yaml() == dump);
}

TEST_CASE("config: the resolved dump keeps block style after a list", "[config]") {
    // Lists are written [1, 2]; the sections after them stay one key per line.
    const Config cfg = Config::parse("a:\n  l: [1, 2]\nb:\n  c: 1\n  d: x\n", "l.yaml");
    CHECK(cfg.resolved_yaml() == "a:\n  l: [1, 2]\nb:\n  c: 1\n  d: x\n");
}

TEST_CASE("config: the annotated dump lists the defaults the model used, as comments", "[config]") {
    enum class Mode { fast, slow };
    const Config cfg = Config::parse("a:\n  b: 1\n", "d.yaml");
    CHECK(cfg.get<int>("a.b") == 1);
    CHECK(cfg.get_or<int>("a.c", 7) == 7);
    CHECK(cfg.get_or<double>("a.d", 1.75, at_least(0.0)) == 1.75);
    CHECK(cfg.get_enum_or<Mode>("a.e", Mode::slow, {{"fast", Mode::fast}, {"slow", Mode::slow}}) == Mode::slow);
    const std::string dump = cfg.resolved_yaml(DumpOrigins::yes);
    CHECK(dump == "# plensim resolved configuration of d.yaml\na:\n  b: 1  # d.yaml:2\n"
                  "# Defaults the model used for keys that no file or --set gives:\n"
                  "#   a.c: 7\n#   a.d: 1.75\n#   a.e: slow\n");
    // Only comments: the file loads as the same configuration, with no new keys.
    const Config again = Config::parse(dump, "resolved.yaml");
    CHECK(again.hash() == cfg.hash());
    CHECK_FALSE(again.has("a.c"));
}

TEST_CASE("config: a resolved file gives each value the origin it was resolved from, and its design", "[config]") {
    TempDir dir;
    dir.write("base.yaml", "a:\n  inherited: 1\n");
    Config cfg = Config::load(dir.write("top.yaml", "include: base.yaml\na:\n  own: 2\n"));
    cfg.set("a.given", "3");
    const std::string top = (dir.path() / "top.yaml").lexically_normal().string();
    const std::string base = (dir.path() / "base.yaml").lexically_normal().string();
    const Config resolved = Config::parse(cfg.resolved_yaml(DumpOrigins::yes), "out/resolved_config.yaml");
    // Errors still point into the file loaded: its lines 3, 4, 5 (after the header and "a:").
    CHECK(resolved.origin("a.inherited").to_string() == "out/resolved_config.yaml:3");
    // What the keys were resolved from: an included file, the design itself, the command line.
    CHECK(resolved.declared_origin("a.inherited").to_string() == base + ":2");
    CHECK(resolved.declared_origin("a.own").to_string() == top + ":3");
    CHECK(resolved.declared_origin("a.given").to_string() == "<command line>");
    CHECK(resolved.design_file() == top);
    CHECK(resolved.file() == "out/resolved_config.yaml");
    // Resolved again, it says the same (not "out/resolved_config.yaml:3").
    CHECK(resolved.resolved_yaml(DumpOrigins::yes) == cfg.resolved_yaml(DumpOrigins::yes));
}

TEST_CASE("config: a resolved file saved with Windows line ends keeps its origins and its design", "[config]") {
    const std::string text = "# plensim resolved configuration of d.yaml\r\na:\r\n  b: 1  # base.yaml:4\r\n  c: 2  # <command line>\r\n";
    const Config cfg = Config::parse(text, "r.yaml");
    CHECK(cfg.design_file() == "d.yaml");
    CHECK(cfg.declared_origin("a.b").to_string() == "base.yaml:4");
    CHECK(cfg.declared_origin("a.c").to_string() == "<command line>");
}

TEST_CASE("config: a resolved value's comment is found outside quotes, and a path may hold '  # '", "[config]") {
    const std::string text = "# plensim resolved configuration of d.yaml\n"
                             "a:\n  name: 'x  # y'  # p  # q/d.yaml:3\n  word: don't  # d.yaml:4\n";
    const Config cfg = Config::parse(text, "r.yaml");
    CHECK(cfg.get<std::string>("a.name") == "x  # y");
    CHECK(cfg.declared_origin("a.name").to_string() == "p  # q/d.yaml:3");
    CHECK(cfg.declared_origin("a.word").to_string() == "d.yaml:4");
}

TEST_CASE("config: a key added by hand to a resolved file, without a comment, is the file's own", "[config]") {
    const Config cfg = Config::parse("# plensim resolved configuration of d.yaml\na:\n  b: 1  # d.yaml:2\n  added: 3\n", "r.yaml");
    CHECK(cfg.declared_origin("a.added").to_string() == "r.yaml:4");
}

TEST_CASE("config: a hand comment in a resolved file that ends in :digits is no origin", "[config]") {
    // "see issue:12" names no design or YAML file: the value is the resolved file's own (line 4)
    const Config cfg = Config::parse("# plensim resolved configuration of d.yaml\na:\n  b: 1  # d.yaml:2\n  c: 3  # see issue:12\n"
                                     "  e: 4  # base.yml:7\n",
                                     "r.yaml");
    CHECK(cfg.declared_origin("a.c").to_string() == "r.yaml:4");
    CHECK(cfg.declared_origin("a.b").to_string() == "d.yaml:2");
    CHECK(cfg.declared_origin("a.e").to_string() == "base.yml:7");
}

TEST_CASE("config: a resolved file included by another keeps the included file as its values' origin", "[config]") {
    // Its "<command line>" comments were another run's --set, not this run's.
    TempDir dir;
    dir.write("resolved.yaml", "# plensim resolved configuration of d.yaml\na:\n  b: 1  # <command line>\n");
    const Config cfg = Config::load(dir.write("top.yaml", "include: resolved.yaml\n"));
    CHECK(cfg.declared_origin("a.b").to_string() == (dir.path() / "resolved.yaml").lexically_normal().string() + ":3");
    CHECK(cfg.design_file() == (dir.path() / "top.yaml").lexically_normal().string());
}

TEST_CASE("config: a --set value whose aliases expand beyond a million values says so", "[config]") {
    std::string value = "{a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]";
    for (int i = 1; i <= 6; ++i) {
        const std::string level = std::to_string(i), below = std::to_string(i - 1);
        value += std::string(", a") + level + ": &a" + level + " [";
        for (int k = 0; k < 10; ++k) value += std::string(k ? ", *a" : "*a") + below;
        value += "]";
    }
    value += "}";
    Config cfg;
    CHECK_THAT(error_of([&] { cfg.set("plen_module.x", value); }),
               Catch::StartsWith("<command line>: key 'plen_module.x': '{a0: &a0") &&
                   Catch::EndsWith("': the document holds more than 1000000 values, counting each use of an alias (*name) anew; "
                                   "an input of the model holds a few thousand"));
}

TEST_CASE("config: a file without the resolved header keeps its own origins, comments or not", "[config]") {
    const Config cfg = Config::parse("a:\n  b: 1  # other.yaml:7\n", "d.yaml");
    CHECK(cfg.declared_origin("a.b").to_string() == "d.yaml:2");
    CHECK(cfg.design_file() == "d.yaml");
}

TEST_CASE("config: hash is stable and changes when a value changes", "[config]") {
    const Config a = Config::parse("x:\n  v: 1\n  w: 2\n", "a.yaml");
    const Config same_other_order = Config::parse("x:\n  w: 2\n  v: 1\n", "b.yaml");
    const Config changed = Config::parse("x:\n  v: 1\n  w: 3\n", "c.yaml");
    CHECK(a.hash() == Config::parse("x:\n  v: 1\n  w: 2\n", "a.yaml").hash());
    CHECK(a.hash() == same_other_order.hash());
    CHECK(a.hash() != changed.hash());
    CHECK(a.hash_hex().size() == 16);
    // FNV-1a 64 reference values: "" -> cbf29ce484222325, "a" -> af63dc4c8601ec8c.
    CHECK(fnv1a64("") == 0xcbf29ce484222325ULL);
    CHECK(fnv1a64("a") == 0xaf63dc4c8601ec8cULL);
}

TEST_CASE("config: set() overrides with origin command line", "[config]") {
    Config cfg = Config::parse("hp_port:\n  clock_mhz: 200\n", "p.yaml");
    const auto before = cfg.hash();
    cfg.set("hp_port.clock_mhz", "250");
    cfg.set_assignment("hp_port.new_key=7");
    CHECK(cfg.get_mhz("hp_port.clock_mhz") == 250.0);
    CHECK(cfg.origin("hp_port.clock_mhz").file == kCommandLineOrigin);
    CHECK(cfg.hash() != before);
    CHECK(error_of([&] { cfg.check_all_used(); }) ==
          "<command line>: unknown key 'hp_port.new_key' (not read by the model; misspelled?)");
    cfg.set("hp_port.bad", "x");
    CHECK(error_of([&] { cfg.get<int>("hp_port.bad"); }) ==
          "<command line>: key 'hp_port.bad': expected an integer, got 'x'");
    CHECK_THROWS_AS(cfg.set("hp_port.clock_mhz.sub", "1"), InputError);
}

TEST_CASE("config: copies are independent", "[config]") {
    const Config a = Config::parse("x:\n  v: 1\n", "a.yaml");
    Config b = a;
    b.set("x.v", "2");
    CHECK(a.get<int>("x.v") == 1);
    CHECK(b.get<int>("x.v") == 2);
}

TEST_CASE("config: a second YAML document in a file is an error naming its line", "[config]") {
    const TempDir dir;
    const fs::path file = dir.write("two.yaml", "clock:\n  pl_clock_mhz: 200\n---\nclock:\n  pl_clock_mhz: 100\n");
    CHECK(error_of([&] { (void)Config::load(file); }) ==
          file.string() + ":4: a second YAML document ('---'): a config file holds one");
}

TEST_CASE("config: text parsed in memory is checked as a file is (a second document, a byte that is not UTF-8)", "[config]") {
    // Config::parse once used yaml-cpp's Load, which keeps the first document and drops the rest.
    CHECK(error_of([] { (void)Config::parse("a:\n  v: 1\n---\na:\n  v: 2\n", "t.yaml"); }) ==
          "t.yaml:4: a second YAML document ('---'): a config file holds one");
    CHECK(error_of([] { (void)Config::parse("a:\n  v: \xFF\n", "t.yaml"); }) == "t.yaml:2: byte 0xFF is not UTF-8 (YAML text is UTF-8)");
}

TEST_CASE("config: a list element that is not of the list's type is named with its place", "[config]") {
    // image_hp_ports: [4294967296] was refused as "expected a list of integers, got a list".
    const Config cfg = Config::parse("a:\n  ports: [0, 4294967296]\n  names: [x, [y]]\n", "z.yaml");
    CHECK(error_of([&] { (void)cfg.get<std::vector<int>>("a.ports"); }) ==
          "z.yaml:2: key 'a.ports': expected a list of integers, got '4294967296' as element 2");
    CHECK(error_of([&] { (void)cfg.get<std::vector<std::string>>("a.names"); }).rfind("z.yaml:3: key 'a.names': expected ", 0) == 0);
    CHECK(error_of([&] { (void)cfg.get<std::vector<std::string>>("a.names"); }).ends_with(", got a list as element 2"));
    const Config nulls = Config::parse("a:\n  ports: [0, ~]\n", "z.yaml");
    CHECK(error_of([&] { (void)nulls.get<std::vector<int>>("a.ports"); }) ==
          "z.yaml:2: key 'a.ports': expected a list of integers, got nothing as element 2");
}

TEST_CASE("config: an integer with a leading zero inside a list is refused, not read as octal", "[config]") {
    // hp_xpi_ports: [010, 4] would be read as [8, 4].
    const Config cfg = Config::parse("a:\n  ports: [010, 4]\n", "z.yaml");
    CHECK(error_of([&] { (void)cfg.get<std::vector<int>>("a.ports"); }) ==
          "z.yaml:2: key 'a.ports': expected a list of integers without leading zeros, got '010' (YAML would read it as octal)");
}

TEST_CASE("config: a FIFO given as a config file is refused without opening it (opening would wait for a writer)", "[config]") {
    const TempDir dir;
    const fs::path fifo = dir.path() / "pipe.yaml";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    const std::string error = error_of([&] { (void)Config::load(fifo); });
    CHECK(error.find(fifo.string() + "' is not a regular file (a device or FIFO), not a config file") != std::string::npos);
}

TEST_CASE("config: a byte that is not UTF-8 is an error naming the file and line", "[config]") {
    const TempDir dir;
    // A Latin-1 'e acute' (0xE9) in a name: report.json, which is UTF-8, could not hold it.
    const fs::path file = dir.write("latin1.yaml", "plen_module:\n  name: \"caf\xE9\"\n");
    CHECK(error_of([&] { (void)Config::load(file); }) == file.string() + ":2: byte 0xE9 is not UTF-8 (YAML text is UTF-8)");
}

TEST_CASE("config: a control character in a file is an error naming its line", "[config]") {
    const TempDir dir;
    const fs::path file = dir.write("nul.yaml", std::string("plen_module:\n  name: a\0b\n", 25));
    CHECK(error_of([&] { (void)Config::load(file); }) ==
          file.string() + ":2: control character 0x00 in the text (YAML holds printable characters, tabs and line ends)");
    // a C1 control, valid UTF-8 but not printable (YAML 1.2 §5.1 allows only NEL of them)
    const fs::path c1 = dir.write("c1.yaml", "plen_module:\n  name: a\xC2\x80" "b\n");
    CHECK(error_of([&] { (void)Config::load(c1); }) ==
          c1.string() + ":2: control character U+0080 in the text (YAML holds printable characters, tabs and line ends)");
    CHECK_NOTHROW(Config::load(dir.write("nel.yaml", "plen_module:\n  name: a\xC2\x85" "b\n")));
}

TEST_CASE("config: a tab that indents a line gets a hint beside yaml-cpp's syntax error", "[config]") {
    const TempDir dir;
    const fs::path file = dir.write("tab.yaml", "plen_module:\n\tname: x\n");
    CHECK_THAT(error_of([&] { (void)Config::load(file); }),
               Catch::StartsWith(file.string() + ":2: YAML syntax error: ") && Catch::EndsWith(" (a tab indents line 2: YAML indents with spaces)"));
}

TEST_CASE("config: an override whose value is not UTF-8 or holds a second YAML document is refused", "[config]") {
    Config cfg = Config::parse("a:\n  name: x\n", "x.yaml");
    CHECK(error_of([&] { cfg.set_assignment("a.name=\xFF"); }) == "<command line>: --set a.name=...: byte 0xFF is not UTF-8 (YAML text is UTF-8)");
    // yaml-cpp's Load would keep 'p' and drop the rest.
    CHECK(error_of([&] { cfg.set_assignment("a.name=p\n---\nq"); }) ==
          "<command line>: key 'a.name': 'p\n---\nq' holds a second YAML document ('---'); a value is one");
}

TEST_CASE("config: a directory given as a config file is an error saying so", "[config]") {
    const TempDir dir;
    const std::string error = error_of([&] { (void)Config::load(dir.path()); });
    CHECK(error.find(dir.path().string() + "' is a directory, not a config file") != std::string::npos);
}

TEST_CASE("config: an override key with an empty name between dots is an input error", "[config]") {
    Config cfg = Config::parse("a:\n  b: 1\n", "x.yaml");
    CHECK(error_of([&] { cfg.set_assignment("a..b=2"); }) == "<command line>: malformed key 'a..b' (a name between dots is empty)");
}

TEST_CASE("config: an integer with a leading zero is refused, not read as octal", "[config]") {
    const Config cfg = Config::parse("a:\n  n: 023\n", "z.yaml");
    CHECK(error_of([&] { (void)cfg.get<int>("a.n"); }) ==
          "z.yaml:2: key 'a.n': expected an integer without a leading zero (YAML would read it as octal), got '023'");
}

TEST_CASE("config: a number with a leading zero is refused as an integer is, not read as 23", "[config]") {
    // clock.pl_clock_mhz=023 ran at 23 MHz while an integer key refused the same spelling.
    const Config cfg = Config::parse("a:\n  f: 023\n  g: 0.5\n  h: -0.25\n", "z.yaml");
    CHECK(error_of([&] { (void)cfg.get<double>("a.f"); }) ==
          "z.yaml:2: key 'a.f': expected a number without a leading zero (as for integers, which YAML would read as octal), got '023'");
    CHECK(cfg.get<double>("a.g") == 0.5);
    CHECK(cfg.get<double>("a.h") == -0.25);
}

TEST_CASE("config: includes nested more than 100 files deep are an error at the include that passes the limit", "[config]") {
    // c0 includes c1, ... c99 includes c100: 101 files, one more than the limit (it was a stack
    // overflow at a few thousand); 100 files, c1 to c100, load
    TempDir dir;
    const auto name = [](int i) { return std::string("c").append(std::to_string(i)).append(".yaml"); };
    for (int i = 0; i < 100; ++i) dir.write(name(i), std::string("include: ").append(name(i + 1)).append("\n"));
    dir.write("c100.yaml", "x:\n  v: 1\n");
    CHECK(Config::load(dir.path() / "c1.yaml").files().size() == 100);
    CHECK(error_of([&] { Config::load(dir.path() / "c0.yaml"); }) ==
          (dir.path() / "c99.yaml").string() + ":1: includes nested more than 100 files deep (from c0.yaml)");
}

TEST_CASE("config: a file included along several paths is read once, with every include merged as written", "[config]") {
    // A ladder of 12 levels, each file including the next twice (two spellings of one file): 2^12
    // paths to the last file, which were each read (seconds at 12 levels, hours at 40)
    TempDir dir;
    const auto name = [](int i) { return std::string("d").append(std::to_string(i)).append(".yaml"); };
    for (int i = 0; i < 12; ++i)
        dir.write(name(i), std::string("include: [").append(name(i + 1)).append(", ./").append(name(i + 1)).append("]\nx:\n  level")
                               .append(std::to_string(i)).append(": ").append(std::to_string(i)).append("\n"));
    dir.write("d12.yaml", "x:\n  level0: 99\n  level12: 12\n");
    const Config cfg = Config::load(dir.path() / "d0.yaml");
    CHECK(cfg.files().size() == 13);
    CHECK(cfg.get<int>("x.level0") == 0);    // d0's own value over the one d12 gives
    CHECK(cfg.get<int>("x.level12") == 12);
}

TEST_CASE("config: a key without a value (null) is said to have none, not an empty text", "[config]") {
    TempDir dir;
    const fs::path top = dir.write("top.yaml", "x:\n  v: ~\n");
    const Config cfg = Config::load(top);
    CHECK(error_of([&] { (void)cfg.get<int>("x.v"); }) == top.string() + ":2: key 'x.v': expected an integer, got no value");
}

TEST_CASE("config: a file reached through a symbolic link in another directory reads its relative includes beside the link", "[config]") {
    // a/shared.yaml includes local.yaml; b/link.yaml links to it: through the link, local.yaml is
    // b/local.yaml (a review found the first spelling's tree reused, b/local.yaml never read)
    TempDir dir;
    fs::create_directories(dir.path() / "a");
    fs::create_directories(dir.path() / "b");
    dir.write("a/shared.yaml", "include: local.yaml\n");
    dir.write("a/local.yaml", "x:\n  from_a: 1\n");
    dir.write("b/local.yaml", "x:\n  from_b: 2\n");
    fs::create_symlink("../a/shared.yaml", dir.path() / "b/link.yaml");
    const fs::path top = dir.write("top.yaml", "include: [a/shared.yaml, b/link.yaml]\n");
    const Config cfg = Config::load(top);
    CHECK(cfg.get<int>("x.from_a") == 1);
    CHECK(cfg.get<int>("x.from_b") == 2);
}

TEST_CASE("config: the include depth counts a file read before at the depth it is included again", "[config]") {
    // top includes L0 (L0 ... L59, 60 files) and then M0 (M0 ... M49, whose last includes L0):
    // through M49 the chain reaches 1 + 50 + 60 = 111 files, past the limit, though L0 was read
    // before at a depth that fitted
    TempDir dir;
    const auto name = [](char chain, int i) { return std::string(1, chain).append(std::to_string(i)).append(".yaml"); };
    for (int i = 0; i < 59; ++i) dir.write(name('L', i), std::string("include: ").append(name('L', i + 1)).append("\n"));
    dir.write(name('L', 59), "x:\n  v: 1\n");
    for (int i = 0; i < 49; ++i) dir.write(name('M', i), std::string("include: ").append(name('M', i + 1)).append("\n"));
    dir.write(name('M', 49), "include: L0.yaml\n");
    const fs::path top = dir.write("top.yaml", "include: [L0.yaml, M0.yaml]\n");
    CHECK(error_of([&] { Config::load(top); }) ==
          (dir.path() / "M49.yaml").string() + ":1: includes nested more than 100 files deep (from top.yaml)");
}

TEST_CASE("config: a design that is a symbolic link to itself is said to be one, not a missing file", "[config]") {
    TempDir dir;
    fs::create_symlink("loop.yaml", dir.path() / "loop.yaml");
    CHECK(error_of([&] { Config::load(dir.path() / "loop.yaml"); }) ==
          "cannot open '" + (dir.path() / "loop.yaml").string() + "': a symbolic link that leads to no file (dangling, or a loop)");
}
