// How sizes read in warnings and errors (apps/runtime/memory_budget.h memory_size_text).
#include <catch2/catch.hpp>

#include "apps/runtime/memory_budget.h"

using plensim::runtime::memory_size_text;

TEST_CASE("A size below a kibibyte is given in bytes, not as 0 kiB", "[runtime]") {
    // --trace-tx-warn-bytes 1 warned that the trace had "passed 0 kiB"
    CHECK(memory_size_text(1) == "1 byte");
    CHECK(memory_size_text(1023) == "1023 bytes");
}

TEST_CASE("Sizes from a kibibyte up are given in kiB, MiB and GiB", "[runtime]") {
    CHECK(memory_size_text(1024) == "1 kiB");
    CHECK(memory_size_text(3u << 20) == "3 MiB");
    CHECK(memory_size_text(std::uint64_t{3} << 29) == "1.5 GiB");
}
