// Where the APU driver puts a frame's buffers in PS DDR (model/system/ps_driver.h).
#include <catch2/catch.hpp>

#include "model/system/ps_driver.h"

using plensim::system::frame_buffer_layout;
using plensim::system::lay_out_frame_buffers;

namespace {
constexpr std::uint64_t kSlotBytes = 0x1000000;   // the platform's ps_driver.frame_buffer_alignment_bytes, 16 MiB
}  // namespace

TEST_CASE("A 512 x 512 frame's buffers sit at the driver's 0x10, 0x11 and 0x12 x 2^24", "[driver][ddr]") {
    // image 256 KiB, depth map 1 MiB, census codes 1 MiB: each fits its 16 MiB slot
    const frame_buffer_layout b = lay_out_frame_buffers(0x10000000, kSlotBytes, 512 * 512, 4);
    CHECK(b.image_addr == 0x10000000);
    CHECK(b.depth_addr == 0x11000000);
    CHECK(b.census_scratch_addr == 0x12000000);
    CHECK(b.end_addr == 0x12000000 + 512 * 512 * 4);
}

TEST_CASE("A 2048 x 2048 frame still fits the default slots: its depth map fills exactly 16 MiB", "[driver][ddr]") {
    const frame_buffer_layout b = lay_out_frame_buffers(0x10000000, kSlotBytes, 2048 * 2048, 4);
    CHECK(b.depth_addr == 0x11000000);
    CHECK(b.census_scratch_addr == 0x12000000);
}

TEST_CASE("A frame of more than 2^24 pixels moves the depth map past its image instead of overlapping it", "[driver][ddr]") {
    // 4200 x 4100 = 17 220 000 pixels: the image needs two 16 MiB slots (0x10..0x12), the depth map
    // 68 880 000 bytes = five (0x12..0x17), then the census codes.
    const std::uint64_t pixels = 4200 * 4100;
    const frame_buffer_layout b = lay_out_frame_buffers(0x10000000, kSlotBytes, pixels, 4);
    CHECK(b.depth_addr == 0x12000000);
    CHECK(b.census_scratch_addr == 0x17000000);
    CHECK(b.end_addr == 0x17000000 + pixels * 4);
    CHECK(b.image_addr + pixels <= b.depth_addr);
    CHECK(b.depth_addr + pixels * sizeof(float) <= b.census_scratch_addr);
}

TEST_CASE("Wide census codes (7 x 7 window, 8 bytes) size the census scratch", "[driver][ddr]") {
    const frame_buffer_layout b = lay_out_frame_buffers(0x10000000, kSlotBytes, 1000 * 1000, 8);
    CHECK(b.end_addr - b.census_scratch_addr == 8'000'000);
}

TEST_CASE("A smaller alignment packs the buffers closer: 1 MiB slots put a 512 x 512 frame's at 0x100, 0x101 and 0x102 x 2^20", "[driver][ddr]") {
    // image 256 KiB in one 1 MiB slot, depth map 1 MiB exactly one slot, then the census codes
    const frame_buffer_layout b = lay_out_frame_buffers(0x10000000, 0x100000, 512 * 512, 4);
    CHECK(b.depth_addr == 0x10100000);
    CHECK(b.census_scratch_addr == 0x10200000);
}
