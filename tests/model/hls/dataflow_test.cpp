// Dataflow region timing (facts §8; XD261, UG1399 config_dataflow).
#include <catch2/catch.hpp>

#include "model/hls/dataflow.h"

using namespace plensim::hls;

TEST_CASE("dataflow interval is the largest process interval", "[hls]") {
    // XD261: steady-state TI = max(TI of processes) = 300.
    const auto r = dataflow_region({{"load", 100, 101}, {"match", 300, 300}, {"store", 50, 51}},
                                   {{"a", "load", "match"}, {"b", "match", "store"}});
    CHECK(r.interval_cycles == 300);
    CHECK(r.interval_process == "match");
}

TEST_CASE("non-pipelined process interval defaults to latency + 1", "[hls]") {
    const auto r = dataflow_region({{"p", 100, 0}}, {});
    CHECK(r.interval_cycles == 101);
}

TEST_CASE("pipo chain latency is the sum of process latencies", "[hls]") {
    // PIPO: consumer starts after the producer swaps buffers. 100 + 300 + 50 = 450.
    const auto r = dataflow_region({{"load", 100, 101}, {"match", 300, 300}, {"store", 50, 51}},
                                   {{"a", "load", "match"}, {"b", "match", "store"}});
    CHECK(r.latency_cycles == 450);
    CHECK(r.start_cycles[2] == 400);
}

TEST_CASE("fifo channel overlaps producer and consumer", "[hls]") {
    // FIFO: consumer starts at the first token (10), finishes at max(10 + 100, 100 + 1) = 110.
    DataflowChannel ch{"s", "prod", "cons", ChannelKind::fifo};
    const auto r = dataflow_region({{"prod", 100, 100, 10}, {"cons", 100, 100}}, {ch});
    CHECK(r.start_cycles[1] == 10);
    CHECK(r.latency_cycles == 110);
}

TEST_CASE("fifo consumer cannot finish before the producer's last token", "[hls]") {
    // consumer 20 cycles, starts at 5: max(5 + 20, 100 + 1) = 101.
    DataflowChannel ch{"s", "prod", "cons", ChannelKind::fifo};
    CHECK(dataflow_region({{"prod", 100, 100, 5}, {"cons", 20, 20}}, {ch}).latency_cycles == 101);
}

TEST_CASE("pipo default is two buffers, fifo default depth two", "[hls]") {
    // UG1399: default channel pingpong (2x the memory); default FIFO depth 2.
    DataflowChannel pipo{"img", "a", "b", ChannelKind::pipo, 0, 4096};
    DataflowChannel fifo{"s", "a", "b", ChannelKind::fifo, 0, 4};
    CHECK(channel_storage_bytes(pipo) == 8192);
    CHECK(channel_storage_bytes(fifo) == 8);
    DataflowChannel deep{"d", "a", "b", ChannelKind::fifo, 16, 4};
    CHECK(channel_storage_bytes(deep) == 64);
}

TEST_CASE("backward dataflow channel is rejected", "[hls]") {
    CHECK_THROWS_AS(dataflow_region({{"a", 1, 1}, {"b", 1, 1}}, {{"x", "b", "a"}}), std::invalid_argument);
    CHECK_THROWS_AS(dataflow_region({{"a", 1, 1}}, {{"x", "a", "nobody"}}), std::invalid_argument);
}
