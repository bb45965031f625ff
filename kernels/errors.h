#pragma once
// Errors raised for bad user input (files, configs). The message is one line and
// names the file (and line where there is one) and what is wrong.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace plensim {

class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// An InputError whose message already names where the bad value came from ("file:line: key ...");
// a caller that would prefix the file it read passes it on unchanged.
class LocatedInputError : public InputError {
public:
    using InputError::InputError;
};

// "file:line: message" or "file: message" when line <= 0.
inline std::string located(const std::string& file, int line, const std::string& message) {
    return line > 0 ? file + ":" + std::to_string(line) + ": " + message : file + ": " + message;
}

// A number for a message: 6 significant digits (23.2136, 1e+300, 1e-300), not std::to_string's
// fixed 6 decimals (a 300-digit number, or 0.000000).
inline std::string message_number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return std::string(buf);
}

// The items with `separator` between them, for a message's list ("file, name, paper_ms").
template <typename Range>
std::string joined(const Range& items, std::string_view separator = ", ") {
    std::string text;
    bool first = true;
    for (const auto& item : items) {
        if (!first) text += separator;
        text += item;
        first = false;
    }
    return text;
}

}  // namespace plensim
