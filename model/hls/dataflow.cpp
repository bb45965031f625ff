#include "model/hls/dataflow.h"

#include <algorithm>
#include <stdexcept>

#include "model/hls/loop.h"

namespace plensim::hls {
namespace {

void require(bool condition, const std::string& message) {
    if (!condition) throw std::invalid_argument("hls dataflow: " + message);
}

std::size_t index_of(const std::vector<DataflowProcess>& processes, const std::string& name) {
    for (std::size_t i = 0; i < processes.size(); ++i)
        if (processes[i].name == name) return i;
    throw std::invalid_argument("hls dataflow: unknown process '" + name + "'");
}

}  // namespace

int effective_depth(const DataflowChannel& channel) {
    require(channel.depth >= 0, "channel '" + channel.name + "' has negative depth");
    if (channel.depth > 0) return channel.depth;
    return channel.kind == ChannelKind::pipo ? kDefaultPipoBuffers : kDefaultFifoDepth;
}

std::int64_t channel_storage_bytes(const DataflowChannel& channel) {
    require(channel.bytes_per_entry >= 0, "channel '" + channel.name + "' has negative size");
    return effective_depth(channel) * channel.bytes_per_entry;
}

DataflowResult dataflow_region(const std::vector<DataflowProcess>& processes,
                               const std::vector<DataflowChannel>& channels) {
    require(!processes.empty(), "no processes");
    DataflowResult result;
    for (const auto& p : processes) {
        require(p.latency_cycles >= 0 && p.interval_cycles >= 0,
                "process '" + p.name + "' has negative cycles");
        const std::int64_t interval = p.interval_cycles > 0
                                          ? p.interval_cycles
                                          : function_interval_cycles(p.latency_cycles, false);
        if (interval > result.interval_cycles) {
            result.interval_cycles = interval;
            result.interval_process = p.name;
        }
    }

    const std::size_t n = processes.size();
    result.start_cycles.assign(n, 0);
    result.finish_cycles.assign(n, 0);
    // Channels go forward in program order, so one pass in that order settles every start.
    for (std::size_t c = 0; c < n; ++c) {
        std::int64_t start = 0;
        std::int64_t finish_floor = 0;
        for (const auto& ch : channels) {
            const std::size_t to = index_of(processes, ch.consumer);
            if (to != c) continue;
            const std::size_t from = index_of(processes, ch.producer);
            require(from < to, "channel '" + ch.name + "' does not go forward in program order");
            const auto& producer = processes[from];
            if (ch.kind == ChannelKind::pipo) {
                start = std::max(start, result.finish_cycles[from]);
            } else {
                const std::int64_t first = producer.first_output_cycles >= 0
                                               ? std::min(producer.first_output_cycles, producer.latency_cycles)
                                               : producer.latency_cycles;
                start = std::max(start, result.start_cycles[from] + first);
                finish_floor = std::max(finish_floor, result.finish_cycles[from] + 1);
            }
        }
        result.start_cycles[c] = start;
        result.finish_cycles[c] = std::max(start + processes[c].latency_cycles, finish_floor);
    }
    for (const auto& ch : channels) {
        index_of(processes, ch.producer);  // validates names of channels nobody consumes
        result.channel_storage_bytes += channel_storage_bytes(ch);
    }
    result.latency_cycles = *std::max_element(result.finish_cycles.begin(), result.finish_cycles.end());
    return result;
}

}  // namespace plensim::hls
