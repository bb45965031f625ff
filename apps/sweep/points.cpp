#include "apps/sweep/points.h"

#include <map>
#include <regex>

#include "kernels/errors.h"

namespace plensim::sweep {

PointSpace::PointSpace(const SweepSpec& spec) : axes_(spec.axes), zip_(spec.mode == CombineMode::zip) {
    if (axes_.empty()) return;
    const int line = axes_.front().line;
    const auto too_many = [&] { return InputError(located(spec.file, line, "more than 10^7 points; split the sweep")); };
    if (zip_) {
        // The sweep file's parser checked that the lengths agree; a sweep.json that merge reads back
        // (edited, or damaged) may not.
        size_ = axes_.front().values.size();
        for (const Axis& a : axes_)
            if (a.values.size() != size_)
                throw InputError(located(spec.file, a.line, "zip axis '" + a.key + "' has " + std::to_string(a.values.size()) +
                                                                " values, the first axis " + std::to_string(size_) +
                                                                ": zipped axes need one value each per point"));
    } else {
        size_ = 1;
        for (const Axis& a : axes_) {
            if (a.values.empty()) {
                size_ = 0;
                break;
            }
            if (size_ > kMaxPoints / a.values.size()) throw too_many();   // before the product overflows
            size_ *= a.values.size();
        }
        stride_.assign(axes_.size(), 1);
        for (std::size_t a = axes_.size() - 1; a > 0; --a) stride_[a - 1] = stride_[a] * axes_[a].values.size();
    }
    if (size_ > kMaxPoints) throw too_many();

    // Two points with one set of assignments would be one result under two indices (and a merge
    // could never be complete). Named as expand() names them: the first such point in index order
    // and the point it repeats.
    std::size_t first = 0, again = 0;
    bool found = false;
    if (zip_) {
        std::map<std::string, std::size_t> first_index_of;
        for (std::size_t i = 0; i < size_ && !found; ++i) {
            const auto [it, fresh] = first_index_of.emplace(at(i).id, i);
            if (!fresh) first = it->second, again = i, found = true;
        }
    } else if (size_ > 0) {
        // A cartesian point repeats another exactly when an axis lists a value twice; the first
        // repeat has the other axes at their first values.
        for (std::size_t a = 0; a < axes_.size(); ++a) {
            std::map<std::string, std::size_t> position_of;
            for (std::size_t q = 0; q < axes_[a].values.size(); ++q) {
                const auto [it, fresh] = position_of.emplace(axes_[a].values[q], q);
                if (fresh) continue;
                if (!found || q * stride_[a] < again) first = it->second * stride_[a], again = q * stride_[a], found = true;
                break;
            }
        }
    }
    if (found) {
        std::string what;
        for (const auto& [k, v] : at(again).assignments) what += (what.empty() ? "" : ", ") + k + "=" + v;
        throw InputError(located(spec.file, line,
                                 "points " + std::to_string(first) + " and " + std::to_string(again) + " are the same point (" +
                                     what + "): " + same_point_cause(spec.mode)));
    }
}

Point PointSpace::at(std::size_t index) const {
    Point p;
    p.index = index;
    p.assignments.reserve(axes_.size());
    for (std::size_t a = 0; a < axes_.size(); ++a) {
        const std::size_t value = zip_ ? index : index / stride_[a] % axes_[a].values.size();
        p.assignments.emplace_back(axes_[a].key, axes_[a].values.at(value));
    }
    p.id = point_id(p.assignments);
    return p;
}

std::size_t PointSpace::first_index_with(std::size_t axis, std::size_t value) const {
    return zip_ ? value : value * stride_.at(axis);
}

bool PointSpace::is_point(std::size_t index, const std::string& id) const { return index < size_ && at(index).id == id; }

std::optional<std::size_t> PointSpace::index_of(const std::string& id) const {
    for (std::size_t i = 0; i < size_; ++i)
        if (at(i).id == id) return i;
    return std::nullopt;
}

std::pair<int, int> parse_shard_of_points(const std::string& text) {
    static const std::regex re(R"(^([0-9]{1,8})/([0-9]{1,8})$)");
    std::smatch m;
    if (std::regex_match(text, m, re)) {
        const long k = std::stol(m[1]), n = std::stol(m[2]);
        if (n >= 1 && k < n && static_cast<std::size_t>(n) <= kMaxPoints) return {static_cast<int>(k), static_cast<int>(n)};
    }
    throw InputError("--shard: expected K/N with 0 <= K < N <= " + std::to_string(kMaxPoints) + " (the most points a sweep has), got '" +
                     text + "'");
}

std::size_t points_in_shard(std::size_t points, std::pair<int, int> shard) {
    const auto k = static_cast<std::size_t>(shard.first), n = static_cast<std::size_t>(shard.second);
    return k < points ? (points - 1 - k) / n + 1 : 0;
}

}  // namespace plensim::sweep
