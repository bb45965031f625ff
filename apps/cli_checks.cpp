#include "apps/cli_checks.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>

namespace plensim::app {
namespace {
std::string bracket(const std::string& lo, const std::string& hi) { return "[" + lo + ", " + hi + "]"; }

std::string shortest(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}
}  // namespace

CLI::Validator integer_in(long long lo, long long hi) {
    const std::string range = bracket(std::to_string(lo), std::to_string(hi));
    return CLI::Validator(
        [lo, hi, range](const std::string& v) {
            long long value = 0;
            const char* end = v.data() + v.size();
            const auto [stop, ec] = std::from_chars(v.data(), end, value);
            if (ec != std::errc() || stop != end || value < lo || value > hi)
                return "expected an integer in " + range + ", got '" + v + "'";
            return std::string();
        },
        "INT in " + range, "integer_in");
}

CLI::Validator number_in(double lo, double hi) {
    const std::string range = bracket(shortest(lo), shortest(hi));
    return CLI::Validator(
        [lo, hi, range](const std::string& v) {
            char* stop = nullptr;
            const double value = std::strtod(v.c_str(), &stop);
            if (v.empty() || stop != v.c_str() + v.size() || !std::isfinite(value) || value < lo || value > hi)
                return "expected a number in " + range + ", got '" + v + "'";
            return std::string();
        },
        "NUMBER in " + range, "number_in");
}

CLI::Validator nonempty_path() {
    return CLI::Validator([](const std::string& v) { return v.empty() ? std::string("expected a file path, got an empty one") : std::string(); },
                          "PATH", "nonempty_path");
}

}  // namespace plensim::app
