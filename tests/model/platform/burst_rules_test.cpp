#include <catch2/catch.hpp>

#include "tlm/axi_extension.h"
#include "tlm/burst_rules.h"

namespace axi = plensim::axi;
using plensim::axi::burst;
using plensim::axi::crosses_boundary;
using plensim::axi::slice_burst;
using plensim::axi::split_pl_request;

TEST_CASE("split_pl_request cuts a request at the 4 KB boundary", "[platform][axi]") {
  // 0x0F00 + 0x400 B spans 0x0F00..0x12FF: 256 B up to 0x1000, then 768 B (16 B beats).
  const auto b = split_pl_request(0x0F00, 0x400, 16);
  REQUIRE(b.size() == 2);
  CHECK(b[0] == burst{0x0F00, 16, 16, 256});
  CHECK(b[1] == burst{0x1000, 48, 16, 768});
  for (const auto& x : b) CHECK_FALSE(crosses_boundary(x.addr, x.bytes));
}

TEST_CASE("split_pl_request caps bursts at 256 beats", "[platform][axi]") {
  // 8 B beats: 256 beats = 2 KB, so 4 KB from 0 is two bursts of 256 beats (AXI4 limit).
  const auto b = split_pl_request(0, 4096, 8);
  REQUIRE(b.size() == 2);
  CHECK(b[0] == burst{0, 256, 8, 2048});
  CHECK(b[1] == burst{2048, 256, 8, 2048});
}

TEST_CASE("split_pl_request ends a burst in the last 4 KB below 2^64 and refuses a request that wraps", "[platform][axi]") {
  // The 4 KB boundary after 0xFFFF_FFFF_FFFF_F000 is 2^64 itself: 0xF00 bytes are one burst.
  const auto b = split_pl_request(0xFFFFFFFFFFFFF000ull, 0xF00, 16);
  REQUIRE(b.size() == 1);
  CHECK(b[0] == burst{0xFFFFFFFFFFFFF000ull, 240, 16, 0xF00});
  CHECK_THROWS_AS(split_pl_request(0xFFFFFFFFFFFFFF00ull, 0x200, 16), std::invalid_argument);
}

TEST_CASE("split_pl_request of the 512x512 image gives 64 bursts of 256 beats", "[platform][axi]") {
  // facts §4: 262,144 B at 16 B/beat = 16,384 beats = 64 x 256 beats (4 KB each).
  const auto b = split_pl_request(0x10000000, 512 * 512, 16);
  REQUIRE(b.size() == 64);
  for (const auto& x : b) CHECK(x.beats == 256);
}

TEST_CASE("slice_burst cuts a 256-beat burst into 16 AXI3 bursts of 16 beats", "[platform][axi]") {
  // facts §0/§4: PS bursts <= 16 beats; 256 / 16 = 16 slices of 256 B.
  const auto s = slice_burst(burst{0x2000, 256, 16, 4096}, 16);
  REQUIRE(s.size() == 16);
  for (std::size_t i = 0; i < s.size(); ++i) CHECK(s[i] == burst{0x2000 + 256 * i, 16, 16, 256});
}

TEST_CASE("slice_burst keeps a partial last slice", "[platform][axi]") {
  // 20 beats = 16 + 4.
  const auto s = slice_burst(burst{0, 20, 16, 320}, 16);
  REQUIRE(s.size() == 2);
  CHECK(s[0] == burst{0, 16, 16, 256});
  CHECK(s[1] == burst{256, 4, 16, 64});
}

TEST_CASE("image load is 1024 BL16 bursts inside the PS", "[platform][axi]") {
  // facts §4: 16,384 beats = 1,024 BL16 bursts of 256 B.
  std::size_t n = 0;
  for (const auto& b : split_pl_request(0, 512 * 512, 16)) n += slice_burst(b, 16).size();
  CHECK(n == 1024);
}

TEST_CASE("crosses_boundary detects a 4 KB crossing", "[platform][axi]") {
  CHECK(crosses_boundary(0x0FF0, 32));   // 0x0FF0..0x100F
  CHECK_FALSE(crosses_boundary(0x0FF0, 16));  // ends at 0x0FFF
}

TEST_CASE("The INCR descriptor of an unaligned burst counts the beats its bytes touch", "[platform][axi]") {
  // 0x1008 + 64 B on a 16-byte bus: beats 0x1000, 0x1010, 0x1020, 0x1030 and 0x1040, so AxLEN + 1 = 5,
  // one more than 64 / 16.
  const auto pieces = axi::split_pl_request(0x1008, 64, 16);
  REQUIRE(pieces.size() == 1);
  CHECK(axi::beats_touched(0x1008, 64, 16) == 5);
  CHECK(axi::make_incr(pieces[0]).burst_len_beats == 5);
  CHECK(axi::make_incr(pieces[0]).beat_size_bytes == 16);
  CHECK(axi::beats_touched(0x1008, 0, 16) == 0);
}
