#pragma once
// Writing JSON that never fails on a file name: a Linux path is bytes, not always UTF-8.
#include <string>

#include <nlohmann/json.hpp>

namespace plensim {

// The JSON text of `j`; a byte that is not UTF-8 (a file name may hold one; config and sweep
// text is checked when read) becomes U+FFFD instead of failing the write of a report.
inline std::string json_text(const nlohmann::json& j, int indent = -1) {
    return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}
inline std::string json_text(const nlohmann::ordered_json& j, int indent = -1) {
    return j.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace plensim
