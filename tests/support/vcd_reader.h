#pragma once
// A minimal reader of SystemC's VCD files for tests: $scope/$upscope, $var, #<time>, scalar and
// vector value changes.
#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace plensim::test {

struct vcd {
    std::uint64_t timescale_ps = 0;
    std::map<std::string, std::string> id_of;                                     // full name -> id
    std::map<std::string, std::vector<std::pair<std::uint64_t, std::string>>> changes;   // id -> (time, value)

    // The id of the one variable whose dotted name ends with `suffix`.
    std::string id(const std::string& suffix) const {
        std::string found;
        for (const auto& [name, i] : id_of)
            if (name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
                REQUIRE(found.empty());
                found = i;
            }
        REQUIRE_FALSE(found.empty());
        return found;
    }
    // Time (in timescale units) of the first change after time 0 to a value other than `from`.
    std::uint64_t first_change(const std::string& suffix, const std::string& to) const {
        for (const auto& [t, v] : changes.at(id(suffix)))
            if (t > 0 && v == to) return t * timescale_ps;
        FAIL("no change of " << suffix << " to " << to);
        return 0;
    }
    std::uint64_t first_change_from_zero(const std::string& suffix) const {
        for (const auto& [t, v] : changes.at(id(suffix)))
            if (t > 0 && v.find('1') != std::string::npos) return t * timescale_ps;
        FAIL("no change of " << suffix);
        return 0;
    }
    // How long, in ps, and in how many intervals the 1-bit variable `suffix` is high.
    struct high_time {
        std::uint64_t total_ps = 0, intervals = 0;
    };
    high_time high(const std::string& suffix) const {
        high_time h;
        std::uint64_t rose = 0;
        bool is_high = false;
        for (const auto& [t, v] : changes.at(id(suffix))) {
            if (v == "1" && !is_high) is_high = true, rose = t;
            if (v == "0" && is_high) is_high = false, h.total_ps += (t - rose) * timescale_ps, ++h.intervals;
        }
        return h;
    }
};

inline vcd read_vcd(const std::filesystem::path& p) {
    vcd v;
    std::ifstream in(p);
    std::string tok;
    std::vector<std::string> scopes;
    std::uint64_t now = 0;
    bool definitions = true;
    while (in >> tok) {
        if (definitions) {
            if (tok == "$timescale") {
                std::string a, b;   // "1 ps"
                in >> a >> b;
                REQUIRE(b == "ps");
                v.timescale_ps = std::stoull(a);
            } else if (tok == "$scope") {
                std::string kind, name;
                in >> kind >> name;
                scopes.push_back(name);
            } else if (tok == "$upscope") {
                scopes.pop_back();
            } else if (tok == "$var") {
                std::string type, size, id, ref;
                in >> type >> size >> id >> ref;
                std::string full;
                for (const std::string& s : scopes) full += s + ".";
                v.id_of[full + ref] = id;
            } else if (tok == "$enddefinitions") {
                definitions = false;
            }
            continue;
        }
        if (tok[0] == '#') {
            now = std::stoull(tok.substr(1));
        } else if (tok[0] == 'b' || tok[0] == 'r') {
            std::string id;
            in >> id;
            v.changes[id].emplace_back(now, tok.substr(1));
        } else if (tok[0] == '0' || tok[0] == '1' || tok[0] == 'x' || tok[0] == 'z') {
            v.changes[tok.substr(1)].emplace_back(now, tok.substr(0, 1));
        }
    }
    return v;
}

}  // namespace plensim::test
