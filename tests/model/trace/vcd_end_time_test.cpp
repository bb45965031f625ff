// append_vcd_end_time: the VCD's last timestamp becomes the simulation's end, once, on a line of its own.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "model/trace/vcd_sink.h"

using plensim::trace::append_vcd_end_time;

namespace {

// A file holding `text` in a directory of its own; its text after append_vcd_end_time(end_ps).
struct vcd_file {
    std::filesystem::path path = std::filesystem::temp_directory_path() / ("plensim_vcd_end_" + std::to_string(::getpid()) + ".vcd");
    explicit vcd_file(const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
    ~vcd_file() {
        std::error_code ec;
        std::filesystem::remove(path, ec);
    }
    vcd_file(const vcd_file&) = delete;
    vcd_file& operator=(const vcd_file&) = delete;
    std::string appended(std::uint64_t end_ps) const {
        REQUIRE(append_vcd_end_time(path.string(), end_ps));
        std::ostringstream s;
        s << std::ifstream(path, std::ios::binary).rdbuf();
        return s.str();
    }
};

const std::string kHeader = "$timescale 1 ps $end\n$var wire 1 a busy $end\n$enddefinitions $end\n";

}  // namespace

TEST_CASE("A VCD whose last change is before the end gets the end's timestamp", "[vcd_end]") {
    const vcd_file f(kHeader + "#0\n1a\n#100\n0a\n");
    CHECK(f.appended(2500) == kHeader + "#0\n1a\n#100\n0a\n#2500\n");
}

TEST_CASE("A VCD that already ends at or after the end is left as it is", "[vcd_end]") {
    const vcd_file f(kHeader + "#0\n1a\n#3000\n");
    CHECK(f.appended(2500) == kHeader + "#0\n1a\n#3000\n");
}

TEST_CASE("A VCD without a final newline gets the timestamp on a line of its own", "[vcd_end]") {
    const vcd_file f(kHeader + "#0\n1a");
    CHECK(f.appended(2500) == kHeader + "#0\n1a\n#2500\n");
}

TEST_CASE("A VCD whose last time step holds more than 64 KiB of changes is not given its timestamp twice", "[vcd_end]") {
    // 20000 changes of 5 bytes after "#2500": the timestamp lies 100 kB before the end
    std::string changes;
    for (int i = 0; i < 20000; ++i) changes += i % 2 ? "0a\n\n" : "1a\n\n";
    const vcd_file f(kHeader + "#2500\n" + changes);
    CHECK(f.appended(2500) == kHeader + "#2500\n" + changes);
}

TEST_CASE("A VCD without any timestamp gets the end's", "[vcd_end]") {
    const vcd_file f(kHeader);
    CHECK(f.appended(7) == kHeader + "#7\n");
}
