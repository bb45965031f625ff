#pragma once
// Validators for numeric command-line options that say what they expected. CLI::Range answers a
// word with "Value abc not in range 9 to 16" and lets NaN through (every comparison with it fails).
#include <CLI/CLI.hpp>

namespace plensim::app {

// A whole decimal number in [lo, hi]: "expected an integer in [9, 16], got 'abc'".
CLI::Validator integer_in(long long lo, long long hi);

// A finite number in [lo, hi]: "expected a number in [1, 8], got 'nan'".
CLI::Validator number_in(double lo, double hi);

// A file path that is not empty: "expected a file path, got an empty one".
CLI::Validator nonempty_path();

}  // namespace plensim::app
