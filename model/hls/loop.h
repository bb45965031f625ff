#pragma once
// Loop-nest latency as Vitis/Vivado HLS schedules it (facts §8):
//  * pipelined loop:      Lat = depth + II x (trip - 1)            (UG1393 "Identify Loops...")
//  * unrolled by U:       trip' = ceil(trip / U)                   (UG1399 "pragma HLS unroll")
//  * non-pipelined loop:  Lat = sum over iterations of the body latency
//  * nested loops not flattened: +1 entry and +1 exit cycle per inner-loop execution
//    (LoopNest::entry_exit_cycles)
//    (UG1399 "Flattening Nested Loops to Improve Latency": 100 outer iterations -> 200 cycles)
//  * perfect / semi-perfect nests whose innermost loop is pipelined flatten automatically
//    into one pipelined loop over the product of the trip counts.
//  * a function (or a loop) that is not pipelined starts again only after it finished:
//    II = latency + 1 (UG1399 "Analyzing RTL Simulations").
#include <cstdint>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "model/hls/ii.h"

namespace plensim::hls {

// Trip count of one loop. Static, or data dependent: the k-th execution of the loop (k counts
// executions in program order, 0-based, over all iterations of the enclosing loops) runs
// per_execution[k] / callback(k) iterations. This is what cosim measures; `loop_tripcount`
// only feeds the report (UG1399 "pragma HLS loop_tripcount").
class TripCount {
public:
    using Callback = std::function<std::int64_t(std::int64_t execution)>;
    TripCount(std::int64_t fixed = 1) : value_(fixed) {}  // NOLINT: implicit from an integer
    TripCount(std::vector<std::int64_t> per_execution) : value_(std::move(per_execution)) {}
    TripCount(Callback callback) : value_(std::move(callback)) {}

    bool is_static() const { return std::holds_alternative<std::int64_t>(value_); }
    // Trip count of execution k; throws std::invalid_argument when k is past the vector or < 0.
    std::int64_t at(std::int64_t execution) const;

private:
    std::variant<std::int64_t, std::vector<std::int64_t>, Callback> value_;
};

struct Loop {
    std::string name;
    TripCount trip = 1;
    bool pipelined = false;
    // II derivation inputs (target_ii = 0: derive, HLS targets 1). Used only when pipelined.
    IIConstraints ii;
    // Innermost loop: latency of one (unrolled) iteration, i.e. the pipeline depth.
    // Outer loop: cycles its own body spends beside the inner loop (0 for a perfect nest).
    std::int64_t iteration_latency_cycles = 0;
    int unroll_factor = 1;  // 1 = rolled; U copies of the body, trip' = ceil(trip / U)
};

enum class NestShape { perfect, semi_perfect, imperfect };  // UG1399 "Imperfect Nested Loops"
enum class Flatten { automatic, off };                      // off = `pragma HLS loop_flatten off`

struct LoopNest {
    std::vector<Loop> loops;  // outer to inner; only the innermost may be pipelined
    NestShape shape = NestShape::perfect;
    Flatten flatten = Flatten::automatic;
    // Cycles to enter and leave an inner loop that is not flattened, per execution: facts §8's
    // +1 and +1 (hls_operators.yaml `loop_entry_exit_cycles`, which a caller passes on).
    std::int64_t entry_exit_cycles = 2;
};

struct LoopNestLatency {
    std::int64_t latency_cycles = 0;
    bool flattened = false;
    std::int64_t transition_cycles = 0;     // entry/exit cycles of non-flattened inner loops
    std::int64_t inner_iterations = 0;      // iterations of the innermost loop (after unrolling)
    IIResult ii;                            // of the innermost loop when pipelined
};

// Building blocks (throw std::invalid_argument on negative counts, II < 1, unroll < 1).
std::int64_t unrolled_trip(std::int64_t trip, int unroll_factor);
std::int64_t pipelined_loop_latency(std::int64_t trip, std::int64_t depth_cycles, std::int64_t ii);
std::int64_t sequential_loop_latency(std::int64_t trip, std::int64_t iteration_latency_cycles);
// Interval between starts of a function or region: II when pipelined, latency + 1 when not.
std::int64_t function_interval_cycles(std::int64_t latency_cycles, bool pipelined, std::int64_t ii = 1);

// Whether HLS flattens this nest: automatic + not imperfect + innermost pipelined + more than
// one loop + inner trip counts static (semi-perfect allows only the outermost bound to vary).
bool flattens(const LoopNest& nest);

// Latency of one execution of the nest. Throws std::invalid_argument for an empty nest, an outer
// loop marked pipelined (pipelining an outer loop fully unrolls the inner ones, UG1399 — describe
// the unrolled body as the innermost loop instead), or a perfect/semi-perfect nest whose outer
// loop has body cycles.
LoopNestLatency loop_nest_latency(const LoopNest& nest);

}  // namespace plensim::hls
