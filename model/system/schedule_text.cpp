#include "model/system/schedule_text.h"

#include <cstdint>
#include <cstdio>

#include "model/plen/plen_design.h"

namespace plensim::system {

namespace {

std::string loop_line(const char* name, const nlohmann::json& loop) {
    char line[256];
    if (loop.contains("targets_in_flight_at_stop"))   // their reads are out when the search stops
        std::snprintf(line, sizeof line, "  %-22s depth %4lld, %s; %lld targets in flight at a stop (%s)\n", name,
                      static_cast<long long>(loop["depth_cycles"].get<std::int64_t>()), loop["ii_reason"].get<std::string>().c_str(),
                      static_cast<long long>(loop["targets_in_flight_at_stop"].get<std::int64_t>()),
                      loop.value("in_flight_targets_at_stop", "flushed").c_str());
    else if (loop["pipelined"].get<bool>())
        std::snprintf(line, sizeof line, "  %-22s depth %4lld, %s\n", name, static_cast<long long>(loop["depth_cycles"].get<std::int64_t>()),
                      loop["ii_reason"].get<std::string>().c_str());
    else if (loop.contains("skipped_iteration_cycles"))   // a state machine: the depth is its longest path
        std::snprintf(line, sizeof line, "  %-22s depth %4lld, not pipelined (%lld with no candidate in the target)\n", name,
                      static_cast<long long>(loop["depth_cycles"].get<std::int64_t>()),
                      static_cast<long long>(loop["skipped_iteration_cycles"].get<std::int64_t>()));
    else
        std::snprintf(line, sizeof line, "  %-22s depth %4lld, not pipelined\n", name,
                      static_cast<long long>(loop["depth_cycles"].get<std::int64_t>()));
    return line;
}

}  // namespace

std::string schedule_table(const nlohmann::json& s) {
    std::string t = "loops (HLS schedule)\n";
    char line[256];
    t += loop_line("BS1pp lens loop", s["lens_loop"]);
    t += loop_line("BS2pp pixel loop", s["pixel_classify_loop"]);
    t += loop_line("BS1ct census loop", s["census_loop"]);
    {
        const nlohmann::json& pixel_loop = s["best_match_pixel_loop"];
        std::snprintf(line, sizeof line, "  %-22s depth %4lld, not pipelined (holds the target loop); entry and exit %lld cycles on each of %lld %s\n",
                      "BS1bc pixel loop", static_cast<long long>(pixel_loop["depth_cycles"].get<std::int64_t>()),
                      static_cast<long long>(pixel_loop["entry_exit_cycles"].get<std::int64_t>()),
                      static_cast<long long>(pixel_loop["executions"].get<std::int64_t>()),
                      pixel_loop["executed_per"] == "lens" ? "lenses" : "slices");
        t += line;
    }
    t += loop_line("BS2bc target loop", s["target_loop"]);
    // Inside a pipelined target loop HLS unrolls the candidate loop fully: there is no loop to describe.
    const bool unrolled = s["target_loop"]["pipelined"].get<bool>();
    if (unrolled)
        std::snprintf(line, sizeof line, "  %-22s unrolled into the pipelined target loop: %d candidates an iteration\n",
                      "BS3bc candidate loop", s["candidates_per_target"].get<int>());
    t += unrolled ? std::string(line) : loop_line("BS3bc candidate loop", s["candidate_loop"]);
    t += loop_line("depth loop", s["depth_loop"]);
    const bool spans = s["candidate_loop"].value("trip_count", "") == plen::candidate_trip_count_name(plen::CandidateTripCount::target_span);
    if (unrolled)
        std::snprintf(line, sizeof line, "  hamming %d cycles; M = %d candidates a target, all in one iteration\n",
                      s["hamming_cycles"].get<int>(), s["candidates_per_target"].get<int>());
    else
        std::snprintf(line, sizeof line, "  hamming %d cycles; candidate trip %s%d of M = %d%s\n", s["hamming_cycles"].get<int>(),
                      spans ? "up to " : "", s["candidate_trip"].get<int>(), s["candidates_per_target"].get<int>(),
                      spans ? " (the candidates inside the target)" : "");
    t += line;
    const bool predicated = s["early_termination"].get<std::string>() == plen::early_termination_name(plen::EarlyTermination::predicated);
    std::snprintf(line, sizeof line, "  early termination %s: %s %d targets per searched pixel, flag %s\n",
                  s["early_termination"].get<std::string>().c_str(), predicated ? "all" : "up to", s["plan_targets"].get<int>(),
                  s["early_termination_flag"].get<std::string>().c_str());
    t += line;
    return t;
}

}  // namespace plensim::system
