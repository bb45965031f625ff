#include "kernels/best_match.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <thread>

namespace plensim {

SearchPlan make_search_plan(const LensLattice& lattice, const MlaGeometry& geometry, const AlgorithmParams& params) {
    SearchPlan plan;
    // Eq. 15: M = d_L - b_mu candidate disparities, rounded to the nearest integer (at least 1).
    plan.candidates_per_target =
        std::max(1, static_cast<int>(std::lround(geometry.diameter_px - geometry.lens_border_px)));
    const std::vector<Target> targets = make_targets(params.l_max);
    int last_group = -1;
    for (const Target& t : targets) {
        TargetPlan tp;
        tp.target = t;
        tp.baseline_px = t.distance_lenses * geometry.diameter_px;   // Eq. 10: b = l_n d_L
        const Vec2 baseline = lattice.to_image_offset(t.offset);     // D_t: reference centre -> target centre
        const Vec2 unit = baseline * (1.0 / baseline.norm());
        for (int k = 1; k <= plan.candidates_per_target; ++k) {
            // The match of P lies at P + D_t - k u_t (Eqs. 6-8 for two lenses); one pixel step per candidate,
            // rounded to a whole pixel offset shared by every reference pixel.
            const Vec2 exact = baseline - unit * static_cast<double>(k);
            Candidate c;
            c.dx = static_cast<int>(std::lround(exact.x));
            c.dy = static_cast<int>(std::lround(exact.y));
            c.disparity_px = (baseline - Vec2{static_cast<double>(c.dx), static_cast<double>(c.dy)}).dot(unit);
            plan.max_offset_px = std::max({plan.max_offset_px, std::abs(c.dx), std::abs(c.dy)});
            tp.candidates.push_back(c);
        }
        if (t.distance_group != last_group) {
            plan.group_first_target.push_back(static_cast<int>(plan.targets.size()));
            last_group = t.distance_group;
        }
        plan.targets.push_back(std::move(tp));
    }
    plan.group_first_target.push_back(static_cast<int>(plan.targets.size()));
    return plan;
}

namespace {

int group_count(const SearchPlan& plan) { return static_cast<int>(plan.group_first_target.size()) - 1; }

bool group_always_searched(const SearchPlan& plan, int group, const AlgorithmParams& params) {
    const TargetPlan& first = plan.targets[static_cast<std::size_t>(plan.group_first_target[static_cast<std::size_t>(group)])];
    return first.target.distance_lenses <= params.always_searched_max_distance;
}

// Padded copies of the census codes and of the "valid lens" key so that every candidate
// offset can be applied without bounds checks, and the target lens of each (lens, target).
// Code is uint32_t for windows up to 5x5 (24 bits) so that every lane of the search is 32 bits wide.
template <typename Code>
struct SearchData {
    int pad = 0;
    int padded_width = 0;
    std::vector<Code> census;
    std::vector<std::int32_t> key;        // lens index of a valid pixel, -1 otherwise
    std::vector<std::int32_t> target_lens;   // [lens * n_targets + t], -2 when absent

    SearchData(const Plane<CensusCode>& ct, const MlaGeometry& g, const SearchPlan& plan) {
        pad = plan.max_offset_px + 1;
        padded_width = g.width + 2 * pad;
        const std::size_t n = static_cast<std::size_t>(padded_width) * (g.height + 2 * pad);
        census.assign(n, 0);
        key.assign(n, -1);
        for (int y = 0; y < g.height; ++y)
            for (int x = 0; x < g.width; ++x) {
                const std::size_t p = at(x, y);
                census[p] = static_cast<Code>(ct.at(x, y));
                key[p] = g.valid.at(x, y) ? g.lens_of_pixel.at(x, y) : -1;
            }
        const std::size_t nt = plan.targets.size();
        target_lens.assign(g.lenses.size() * nt, -2);
        for (std::size_t l = 0; l < g.lenses.size(); ++l)
            for (std::size_t t = 0; t < nt; ++t) {
                const LatticeCoord o = plan.targets[t].target.offset;
                const LatticeCoord c{g.lenses[l].lattice.a + o.a, g.lenses[l].lattice.b + o.b};
                const int idx = g.lens_index(c);
                target_lens[l * nt + t] = idx >= 0 ? idx : -2;
            }
    }
    [[nodiscard]] std::size_t at(int x, int y) const {
        return static_cast<std::size_t>(y + pad) * padded_width + (x + pad);
    }
};

template <typename Code>
void search_rows(const SearchData<Code>& d, const MlaGeometry& g, const SearchPlan& plan, const AlgorithmParams& params,
                 int y_begin, int y_end, BestMatchResult& out) {
    const int w = g.width;
    const std::size_t nt = plan.targets.size();
    const int groups = group_count(plan);
    const int threshold = params.match_threshold_bits;
    std::vector<std::uint8_t> active(w), matched_prev(w), matched_now(w);
    std::vector<std::int32_t> target_cost(w), target_candidate(w), target_lens_row(w), compared(w);
    for (int y = y_begin; y < y_end; ++y) {
        const std::size_t row = d.at(0, y);
        const Code* ct = &d.census[row];
        const std::int32_t* key = &d.key[row];
        BestMatch* best = &out.matches.data[out.matches.index(0, y)];
        PixelWork* work = &out.work.data[out.work.index(0, y)];
        for (int x = 0; x < w; ++x) {
            best[x] = BestMatch{};
            work[x] = PixelWork{};
            matched_prev[x] = 1;
            compared[x] = 0;
        }
        for (int grp = 0; grp < groups; ++grp) {
            const bool always = group_always_searched(plan, grp, params);
            int x_begin = w, x_end = 0;   // span of active pixels in this row
            for (int x = 0; x < w; ++x) {
                // Section 5.2: longer baselines only if the previous (shorter) distance found a match.
                const std::uint8_t a = (key[x] >= 0) & (always ? 1 : (matched_prev[x] & (grp == 0 || active[x])));
                active[x] = a;
                matched_now[x] = 0;
                if (a) {
                    x_begin = std::min(x_begin, x);
                    x_end = x + 1;
                }
            }
            if (x_begin >= x_end) break;
            for (int t = plan.group_first_target[static_cast<std::size_t>(grp)];
                 t < plan.group_first_target[static_cast<std::size_t>(grp) + 1]; ++t) {
                for (int x = x_begin; x < x_end; ++x) {
                    target_lens_row[x] = active[x] ? d.target_lens[static_cast<std::size_t>(key[x]) * nt + t] : -2;
                    target_cost[x] = 255;
                    target_candidate[x] = -1;
                }
                const TargetPlan& tp = plan.targets[static_cast<std::size_t>(t)];
                for (std::size_t k = 0; k < tp.candidates.size(); ++k) {
                    const std::ptrdiff_t off =
                        static_cast<std::ptrdiff_t>(tp.candidates[k].dy) * d.padded_width + tp.candidates[k].dx;
                    const Code* cq = ct + off;
                    const std::int32_t* kq = key + off;
                    const std::int32_t kk = static_cast<std::int32_t>(k);
                    std::int32_t* __restrict cost_row = target_cost.data();
                    std::int32_t* __restrict cand_row = target_candidate.data();
                    std::int32_t* __restrict compared_row = compared.data();
                    const std::int32_t* __restrict lens_row = target_lens_row.data();
                    for (int x = x_begin; x < x_end; ++x) {
                        const std::int32_t cost = std::popcount(static_cast<Code>(ct[x] ^ cq[x]));
                        const std::int32_t ok = kq[x] == lens_row[x];
                        const bool better = ok & (cost < cost_row[x]);
                        cost_row[x] = better ? cost : cost_row[x];
                        cand_row[x] = better ? kk : cand_row[x];
                        compared_row[x] += ok;
                    }
                }
                for (int x = x_begin; x < x_end; ++x) {
                    if (!active[x]) continue;
                    ++work[x].targets_visited;
                    work[x].targets_present = static_cast<std::uint8_t>(work[x].targets_present + (target_lens_row[x] >= 0));
                    if (target_cost[x] <= threshold) {
                        matched_now[x] = 1;
                        // Best across pairs: lowest cost, ties to the shorter baseline (searched first).
                        if (target_cost[x] < best[x].cost) {
                            best[x].cost = static_cast<std::uint8_t>(target_cost[x]);
                            best[x].target = static_cast<std::int16_t>(t);
                            best[x].candidate = static_cast<std::int16_t>(target_candidate[x]);
                        }
                    }
                }
            }
            for (int x = 0; x < w; ++x) {
                work[x].groups_visited = static_cast<std::uint8_t>(work[x].groups_visited + active[x]);
                matched_prev[x] = matched_now[x];
            }
        }
        for (int x = 0; x < w; ++x) {
            work[x].candidates_compared = static_cast<std::uint16_t>(compared[x]);
            if (key[x] < 0) work[x].stop = StopReason::invalid_pixel;
            else work[x].stop = work[x].groups_visited < groups ? StopReason::no_match_at_shorter
                                                                : StopReason::all_targets_searched;
        }
    }
}

}  // namespace

namespace {

template <typename Code>
void search_all(const Plane<CensusCode>& census, const MlaGeometry& geometry, const SearchPlan& plan,
                const AlgorithmParams& params, int y_begin, int y_end, BestMatchResult& out) {
    const SearchData<Code> data(census, geometry, plan);
    const int rows = y_end - y_begin;
    const int threads = std::clamp(params.threads, 1, std::max(1, rows));
    if (threads == 1) {
        search_rows(data, geometry, plan, params, y_begin, y_end, out);
        return;
    }
    // Rows are independent, so any split gives bit-identical results.
    std::vector<std::thread> pool;
    for (int i = 0; i < threads; ++i) {
        const int y0 = y_begin + rows * i / threads;
        const int y1 = y_begin + rows * (i + 1) / threads;
        pool.emplace_back([&, y0, y1] { search_rows(data, geometry, plan, params, y0, y1, out); });
    }
    for (std::thread& t : pool) t.join();
}

}  // namespace

void best_match_rows(const Plane<CensusCode>& census, const MlaGeometry& geometry, const SearchPlan& plan,
                     const AlgorithmParams& params, int y_begin, int y_end, BestMatchResult& out) {
    if (census_bits(params.census_window) <= 32) search_all<std::uint32_t>(census, geometry, plan, params, y_begin, y_end, out);
    else search_all<std::uint64_t>(census, geometry, plan, params, y_begin, y_end, out);
}

BestMatchResult best_match(const Plane<CensusCode>& census, const MlaGeometry& geometry, const SearchPlan& plan,
                           const AlgorithmParams& params) {
    BestMatchResult out{Plane<BestMatch>(geometry.width, geometry.height), Plane<PixelWork>(geometry.width, geometry.height)};
    best_match_rows(census, geometry, plan, params, 0, geometry.height, out);
    return out;
}

void best_match_pixel_reference(const Plane<CensusCode>& census, const MlaGeometry& g, const SearchPlan& plan,
                                const AlgorithmParams& params, int x, int y, BestMatch& match, PixelWork& work) {
    match = BestMatch{};
    work = PixelWork{};
    if (!g.valid.at(x, y)) return;
    const MicroLens& ref = g.lenses[static_cast<std::size_t>(g.lens_of_pixel.at(x, y))];
    const CensusCode code = census.at(x, y);
    const int groups = group_count(plan);
    bool matched_prev = true;
    for (int grp = 0; grp < groups; ++grp) {
        if (!group_always_searched(plan, grp, params) && !matched_prev) break;
        ++work.groups_visited;
        bool matched = false;
        for (int t = plan.group_first_target[static_cast<std::size_t>(grp)];
             t < plan.group_first_target[static_cast<std::size_t>(grp) + 1]; ++t) {
            const TargetPlan& tp = plan.targets[static_cast<std::size_t>(t)];
            ++work.targets_visited;
            const int target_lens = g.lens_index({ref.lattice.a + tp.target.offset.a, ref.lattice.b + tp.target.offset.b});
            if (target_lens < 0) continue;
            ++work.targets_present;
            int best_cost = 255, best_k = -1;
            for (std::size_t k = 0; k < tp.candidates.size(); ++k) {
                const int qx = x + tp.candidates[k].dx, qy = y + tp.candidates[k].dy;
                if (!g.valid.contains(qx, qy) || !g.valid.at(qx, qy) || g.lens_of_pixel.at(qx, qy) != target_lens) continue;
                ++work.candidates_compared;
                const int cost = hamming_distance(code, census.at(qx, qy));
                if (cost < best_cost) {
                    best_cost = cost;
                    best_k = static_cast<int>(k);
                }
            }
            if (best_cost <= params.match_threshold_bits) {
                matched = true;
                if (best_cost < match.cost) {
                    match = BestMatch{static_cast<std::int16_t>(t), static_cast<std::int16_t>(best_k),
                                      static_cast<std::uint8_t>(best_cost)};
                }
            }
        }
        matched_prev = matched;
    }
    work.stop = work.groups_visited < groups ? StopReason::no_match_at_shorter : StopReason::all_targets_searched;
}

}  // namespace plensim
