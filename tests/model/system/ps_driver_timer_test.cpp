// The driver's 64-bit read of the cascaded AXI Timer (model/system/ps_driver.h): a count over 2^32
// cycles is measured whole, and a carry between the 32-bit reads does not corrupt it.
#include <catch2/catch.hpp>

#include <cstdint>

#include "model/platform/axi_timer.h"
#include "model/system/ps_driver.h"

using namespace plensim;

namespace {

constexpr std::uint64_t kTimerBase = 0xA0000000;

// A running cascaded counter that advances `cycles_per_read` between two register reads (one
// AXI-Lite round trip), sampled at each read.
struct RunningCounter {
    std::uint64_t value;
    std::uint64_t cycles_per_read;
    std::uint64_t first_addr = 0;   // the register the driver read first
    int reads = 0;
    std::uint32_t read(std::uint64_t addr) {
        if (reads++ == 0) first_addr = addr;
        const std::uint64_t now = value;
        value += cycles_per_read;
        namespace tmr = platform::axi_timer_reg;
        return addr == kTimerBase + tmr::tcr0 ? static_cast<std::uint32_t>(now) : static_cast<std::uint32_t>(now >> 32);
    }
};

std::uint64_t read_count(RunningCounter& c) {
    return system::read_cascaded_count([&c](std::uint64_t a) { return c.read(a); }, kTimerBase);
}

}  // namespace

TEST_CASE("The driver reads a count above 2^32 cycles whole: 7.2e9 cycles, 36 s at 200 MHz", "[system][timer]") {
    RunningCounter c{7200933608u, 60};
    CHECK(read_count(c) == 7200933608u);   // the low word's sample, the first read
}

TEST_CASE("A carry between the low and the high word read gives the count at the low word's read", "[system][timer]") {
    // Low word 0xFFFFFFF0 at the first read; 60 cycles later it has wrapped and the high word is 2.
    RunningCounter c{(std::uint64_t{1} << 32) + 0xFFFFFFF0u, 60};
    CHECK(read_count(c) == (std::uint64_t{1} << 32) + 0xFFFFFFF0u);
    CHECK(c.first_addr == kTimerBase + platform::axi_timer_reg::tcr0);   // the count is the low word's sample
}

TEST_CASE("A carry after the high word read also gives the count at the low word's read", "[system][timer]") {
    // Low word 0xFFFFFFB0: no wrap by the high word read (+60), a wrap by the second low read (+120).
    RunningCounter c{(std::uint64_t{3} << 32) + 0xFFFFFFB0u, 60};
    CHECK(read_count(c) == (std::uint64_t{3} << 32) + 0xFFFFFFB0u);
}
