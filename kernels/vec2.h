#pragma once
#include <cmath>

namespace plensim {

struct Vec2 {
    double x = 0.0;
    double y = 0.0;
    constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
    constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
    constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
    [[nodiscard]] constexpr double dot(Vec2 o) const { return x * o.x + y * o.y; }
    [[nodiscard]] double norm() const { return std::hypot(x, y); }
    bool operator==(const Vec2&) const = default;
};

}  // namespace plensim
