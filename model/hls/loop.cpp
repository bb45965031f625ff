#include "model/hls/loop.h"

#include <algorithm>
#include <stdexcept>

namespace plensim::hls {
namespace {

void require(bool condition, const std::string& message) {
    if (!condition) throw std::invalid_argument("hls: " + message);
}

struct Walker {
    const LoopNest& nest;
    std::vector<std::int64_t> executions;  // executions so far, per loop level
    std::int64_t ii = 1;
    LoopNestLatency result;

    // Latency of one execution of loop `level`.
    std::int64_t run(std::size_t level) {
        const Loop& loop = nest.loops[level];
        const std::int64_t trip = unrolled_trip(loop.trip.at(executions[level]++), loop.unroll_factor);
        const bool innermost = level + 1 == nest.loops.size();
        if (innermost) {
            result.inner_iterations += trip;
            return loop.pipelined ? pipelined_loop_latency(trip, loop.iteration_latency_cycles, ii)
                                  : sequential_loop_latency(trip, loop.iteration_latency_cycles);
        }
        // Unrolling an outer loop copies its body, inner loop included, U times; the copies of the
        // inner loop run one after the other unless merged (UG1399 "Merging Loops"), so the unrolled
        // iteration runs the inner loop once per original iteration it holds.
        const std::int64_t original_trip = loop.trip.at(executions[level] - 1);
        std::int64_t cycles = 0;
        for (std::int64_t i = 0; i < trip; ++i) {
            cycles += loop.iteration_latency_cycles;
            const std::int64_t copies = std::min<std::int64_t>(loop.unroll_factor, original_trip - i * loop.unroll_factor);
            for (std::int64_t k = 0; k < copies; ++k) {
                // Entering and leaving the inner loop on every execution (UG1399).
                cycles += run(level + 1) + nest.entry_exit_cycles;
                result.transition_cycles += nest.entry_exit_cycles;
            }
        }
        return cycles;
    }
};

}  // namespace

std::int64_t TripCount::at(std::int64_t execution) const {
    if (const auto* fixed = std::get_if<std::int64_t>(&value_)) return *fixed;
    require(execution >= 0, "negative loop execution index");
    if (const auto* list = std::get_if<std::vector<std::int64_t>>(&value_)) {
        require(execution < static_cast<std::int64_t>(list->size()),
                "data-dependent trip counts: no entry for execution " + std::to_string(execution) +
                    " (have " + std::to_string(list->size()) + ")");
        return (*list)[static_cast<std::size_t>(execution)];
    }
    return std::get<Callback>(value_)(execution);
}

std::int64_t unrolled_trip(std::int64_t trip, int unroll_factor) {
    require(trip >= 0, "negative trip count");
    require(unroll_factor >= 1, "unroll factor must be >= 1");
    return (trip + unroll_factor - 1) / unroll_factor;
}

std::int64_t pipelined_loop_latency(std::int64_t trip, std::int64_t depth_cycles, std::int64_t ii) {
    require(trip >= 0 && depth_cycles >= 0, "negative trip count or depth");
    require(ii >= 1, "II must be >= 1");
    if (trip == 0) return 0;  // the loop body never enters the pipeline
    return depth_cycles + ii * (trip - 1);
}

std::int64_t sequential_loop_latency(std::int64_t trip, std::int64_t iteration_latency_cycles) {
    require(trip >= 0 && iteration_latency_cycles >= 0, "negative trip count or latency");
    return trip * iteration_latency_cycles;
}

std::int64_t function_interval_cycles(std::int64_t latency_cycles, bool pipelined, std::int64_t ii) {
    require(latency_cycles >= 0, "negative latency");
    if (pipelined) {
        require(ii >= 1, "II must be >= 1");
        return ii;
    }
    return latency_cycles + 1;
}

bool flattens(const LoopNest& nest) {
    if (nest.flatten == Flatten::off || nest.shape == NestShape::imperfect) return false;
    if (nest.loops.size() < 2 || !nest.loops.back().pipelined) return false;
    // An outer loop unrolled holds several copies of the inner loop: not a perfect nest.
    for (std::size_t i = 0; i + 1 < nest.loops.size(); ++i)
        if (nest.loops[i].unroll_factor > 1) return false;
    // Perfect: all bounds constant; semi-perfect: only the outermost bound may vary (UG1399).
    const std::size_t first_static = nest.shape == NestShape::perfect ? 0 : 1;
    for (std::size_t i = first_static; i < nest.loops.size(); ++i)
        if (!nest.loops[i].trip.is_static()) return false;
    return true;
}

LoopNestLatency loop_nest_latency(const LoopNest& nest) {
    require(!nest.loops.empty(), "empty loop nest");
    require(nest.entry_exit_cycles >= 0, "negative loop entry/exit cycles");
    for (std::size_t i = 0; i + 1 < nest.loops.size(); ++i)
        require(!nest.loops[i].pipelined,
                "outer loop '" + nest.loops[i].name +
                    "' is pipelined; HLS then fully unrolls the inner loops, so describe the "
                    "unrolled body as the innermost loop");
    const Loop& inner = nest.loops.back();
    LoopNestLatency result;
    std::int64_t ii = 1;
    if (inner.pipelined) {
        result.ii = derive_ii(inner.ii);
        ii = result.ii.ii;
    }

    if (flattens(nest)) {
        // One pipelined loop over the product of the trip counts (UG1399 "loop_flatten").
        std::int64_t total = 1;
        for (const Loop& loop : nest.loops) {
            require(&loop == &inner || loop.iteration_latency_cycles == 0,
                    "loop '" + loop.name + "' has body cycles, so the nest is imperfect");
            total *= unrolled_trip(loop.trip.at(0), loop.unroll_factor);
        }
        result.flattened = true;
        result.inner_iterations = total;
        result.latency_cycles = pipelined_loop_latency(total, inner.iteration_latency_cycles, ii);
        return result;
    }

    Walker walker{nest, std::vector<std::int64_t>(nest.loops.size(), 0), ii, result};
    const std::int64_t latency = walker.run(0);
    result = walker.result;
    result.latency_cycles = latency;
    return result;
}

}  // namespace plensim::hls
