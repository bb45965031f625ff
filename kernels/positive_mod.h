#pragma once
// v mod m in [0, m) for any sign of v (C++'s % keeps the sign of v), m > 0.

namespace plensim {

constexpr int positive_mod(int v, int m) { return ((v % m) + m) % m; }

}  // namespace plensim
