#pragma once
// The static HLS schedule as people read it: one line a loop (depth, II and what binds it), the
// Hamming and candidate trip, the early termination. Written from report.json's `schedule`
// section, so that report.txt and `plensim check` print one text for one design.
#include <string>

#include <nlohmann/json.hpp>

namespace plensim::system {

// `schedule` is report.json's (and `check --json`'s) "schedule" object.
std::string schedule_table(const nlohmann::json& schedule);

}  // namespace plensim::system
