#pragma once
// `pragma HLS dataflow` region timing (facts §8; XD261 "Investigations Based on TI and
// Processes"; UG1399 "Configuring Dataflow Memory Channels", config_dataflow):
//  * steady-state interval = max over processes of their interval (TI)
//  * one-frame latency follows the channels: a PIPO (ping-pong) consumer starts when its producer
//    has finished the frame and swapped buffers; a FIFO consumer starts when the first token is
//    written and cannot finish before the producer's last token.
//  * channel storage: PIPO default 2 buffers (so 2x the memory), FIFO default depth 2.
// Forward channels only (HLS dataflow is single-producer single-consumer, no feedback); FIFO
// back-pressure stalls (a too-shallow FIFO) are not modelled here — the SystemC model sees them.
#include <cstdint>
#include <string>
#include <vector>

namespace plensim::hls {

struct DataflowProcess {
    std::string name;
    std::int64_t latency_cycles = 0;
    std::int64_t interval_cycles = 0;  // 0 = not pipelined: latency + 1 (UG1399)
    // Cycles from start until the first token is written to an outgoing FIFO; < 0 = unknown,
    // taken as the full latency (i.e. no overlap).
    std::int64_t first_output_cycles = -1;
};

enum class ChannelKind { fifo, pipo };

struct DataflowChannel {
    std::string name;
    std::string producer;
    std::string consumer;
    ChannelKind kind = ChannelKind::pipo;  // default for arrays not accessed in order (UG1399)
    int depth = 0;                          // 0 = HLS default: 2 buffers (PIPO) / 2 entries (FIFO)
    std::int64_t bytes_per_entry = 0;       // PIPO: one buffer; FIFO: one token
};

inline constexpr int kDefaultPipoBuffers = 2;  // UG1399 config_dataflow -default_channel pingpong
inline constexpr int kDefaultFifoDepth = 2;    // UG1399 config_dataflow -fifo_depth

struct DataflowResult {
    std::int64_t interval_cycles = 0;
    std::string interval_process;               // the slowest process
    std::int64_t latency_cycles = 0;            // one frame, first start to last finish
    std::vector<std::int64_t> start_cycles;     // per process, same order as given
    std::vector<std::int64_t> finish_cycles;
    std::int64_t channel_storage_bytes = 0;     // sum of depth x bytes_per_entry
};

int effective_depth(const DataflowChannel& channel);
std::int64_t channel_storage_bytes(const DataflowChannel& channel);

// Processes in program order; channels name them. Throws std::invalid_argument for an unknown
// process name, a channel that goes backwards or to itself, or negative cycle counts.
DataflowResult dataflow_region(const std::vector<DataflowProcess>& processes,
                               const std::vector<DataflowChannel>& channels);

}  // namespace plensim::hls
