#pragma once
// The points of a sweep computed from their index (docs/sweeps.md, "How large a sweep"): a point
// is never stored for the whole sweep, so memory and start-up grow with the points a shard
// runs, not with the sweep's size. The same points, ids and errors as sweep::expand().
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apps/sweep/spec.h"

namespace plensim::sweep {

// Most points a sweep may have (and most shards it may be split into).
inline constexpr std::size_t kMaxPoints = 10'000'000;

class PointSpace {
public:
    // InputError at the sweep file's first axis for more than kMaxPoints points, and for two
    // points with the same assignments (an axis that lists a value twice).
    explicit PointSpace(const SweepSpec& spec);

    std::size_t size() const { return size_; }
    // Point `index` (< size()): cartesian with the first axis slowest, or zip.
    Point at(std::size_t index) const;
    // The first point whose value of axis `axis` is its value `value`.
    std::size_t first_index_with(std::size_t axis, std::size_t value) const;
    // Whether `id` is the id of point `index` (false for an index beyond the sweep).
    bool is_point(std::size_t index, const std::string& id) const;
    // The index of the point with this id, by going through every point (for an error message).
    std::optional<std::size_t> index_of(const std::string& id) const;

private:
    std::vector<Axis> axes_;
    bool zip_ = false;
    std::size_t size_ = 0;
    std::vector<std::size_t> stride_;   // cartesian: points between two values of an axis
};

// "K/N" -> {K, N}; InputError unless 0 <= K < N <= kMaxPoints.
std::pair<int, int> parse_shard_of_points(const std::string& text);
// How many of `points` points (indices 0 .. points-1) a shard holds.
std::size_t points_in_shard(std::size_t points, std::pair<int, int> shard);

}  // namespace plensim::sweep
