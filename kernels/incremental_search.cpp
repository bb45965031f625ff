#include "kernels/incremental_search.h"

#include <bit>

namespace plensim {

IncrementalSearch::IncrementalSearch(const MlaGeometry& g, const SearchPlan& plan, const AlgorithmParams& params)
    : plan_(plan), params_(params), pad_(plan.max_offset_px + 1),
      padded_width_(static_cast<std::size_t>(g.width + 2 * (plan.max_offset_px + 1))) {
    const std::size_t n = padded_width_ * static_cast<std::size_t>(g.height + 2 * pad_);
    census_.assign(n, 0);
    key_.assign(n, -1);
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x)
            if (g.valid.at(x, y)) key_[at(x, y)] = g.lens_of_pixel.at(x, y);
    const std::size_t nt = plan.targets.size();
    target_lens_.assign(g.lenses.size() * nt, -2);
    for (std::size_t l = 0; l < g.lenses.size(); ++l)
        for (std::size_t t = 0; t < nt; ++t) {
            const LatticeCoord o = plan.targets[t].target.offset;
            const int idx = g.lens_index({g.lenses[l].lattice.a + o.a, g.lenses[l].lattice.b + o.b});
            target_lens_[l * nt + t] = idx >= 0 ? idx : -2;
        }
    const std::size_t m = static_cast<std::size_t>(plan.candidates_per_target);
    offsets_.assign(nt * m, 0);
    for (std::size_t t = 0; t < nt; ++t)
        for (std::size_t k = 0; k < plan.targets[t].candidates.size(); ++k) {
            const Candidate& c = plan.targets[t].candidates[k];
            offsets_[t * m + k] = static_cast<std::ptrdiff_t>(c.dy) * static_cast<std::ptrdiff_t>(padded_width_) + c.dx;
        }
    for (std::size_t grp = 0; grp + 1 < plan.group_first_target.size(); ++grp)
        group_always_.push_back(plan.targets[static_cast<std::size_t>(plan.group_first_target[grp])].target.distance_lenses <=
                                params.always_searched_max_distance);
}

void IncrementalSearch::search(int x, int y, BestMatch& match, PixelWork& work) const {
    match = BestMatch{};
    work = PixelWork{};
    const std::size_t p = at(x, y);
    const std::int32_t lens = key_[p];
    if (lens < 0) return;   // not a valid pixel (Eq. 12): not searched
    const CensusCode code = census_[p];
    const std::size_t nt = plan_.targets.size(), m = static_cast<std::size_t>(plan_.candidates_per_target);
    const int groups = static_cast<int>(group_always_.size());
    bool matched_prev = true;
    for (int grp = 0; grp < groups; ++grp) {
        // Section 5.2: longer baselines only if the previous (shorter) distance found a match.
        if (!group_always_[static_cast<std::size_t>(grp)] && !matched_prev) break;
        ++work.groups_visited;
        bool matched = false;
        for (int t = plan_.group_first_target[static_cast<std::size_t>(grp)];
             t < plan_.group_first_target[static_cast<std::size_t>(grp) + 1]; ++t) {
            ++work.targets_visited;
            const std::int32_t target_lens = target_lens_[static_cast<std::size_t>(lens) * nt + static_cast<std::size_t>(t)];
            if (target_lens < 0) continue;
            ++work.targets_present;
            int best_cost = 255, best_k = -1;
            const std::ptrdiff_t* off = &offsets_[static_cast<std::size_t>(t) * m];
            const std::size_t candidates = plan_.targets[static_cast<std::size_t>(t)].candidates.size();
            for (std::size_t k = 0; k < candidates; ++k) {
                const std::size_t q = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p) + off[k]);
                if (key_[q] != target_lens) continue;
                ++work.candidates_compared;
                const int cost = std::popcount(code ^ census_[q]);
                if (cost < best_cost) {
                    best_cost = cost;
                    best_k = static_cast<int>(k);
                }
            }
            if (best_cost <= params_.match_threshold_bits) {
                matched = true;
                if (best_cost < match.cost)
                    match = BestMatch{static_cast<std::int16_t>(t), static_cast<std::int16_t>(best_k),
                                      static_cast<std::uint8_t>(best_cost)};
            }
        }
        matched_prev = matched;
    }
    work.stop = work.groups_visited < groups ? StopReason::no_match_at_shorter : StopReason::all_targets_searched;
}

}  // namespace plensim
