#include "kernels/best_match.h"

#include "kernels/aligned_allocator.h"
#include "kernels/positive_mod.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <thread>

#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VBMI__) && defined(__AVX512BITALG__)
#include <immintrin.h>
#define PLENSIM_BM_AVX512 1   // the packed compare loop in intrinsics (byte table for the cost/k byte)
#else
#define PLENSIM_BM_AVX512 0
#endif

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

// Lanes of one vector step of the search; runs of a reference lens are processed in chunks of this width.
constexpr int kChunk = 16;

// Padded copies of the census codes and of the "valid lens" key so that every candidate offset
// (plus a whole chunk) can be applied without bounds checks; the target lens of each (lens, target);
// and, per lens and image row, the x-extent of its valid pixels.
// Code is uint32_t for windows up to 5x5 (24 bits) so that every lane of the search is 32 bits wide.
template <typename Code>
struct SearchData {
    int pad_x = 0;
    int pad_y = 0;
    int padded_width = 0;
    // The two padded planes live in per-thread scratch reused from frame to frame: touching freshly
    // allocated pages costs more than the search on some machines (docs/performance.md).
    std::vector<Code>& census = scratch_census();
    std::vector<std::int32_t>& key = scratch_key();   // lens index of a valid pixel, -1 otherwise
    std::vector<std::int32_t> target_lens;   // [lens * n_targets + t], -2 when absent
    // Rows [row0, row0 + rows) of each lens hold its valid pixels; extent[first + r] = [x_begin, x_end)
    // of row row0 + r (empty: x_begin >= x_end). Outside the extent no pixel has the lens's key.
    std::vector<std::int32_t> lens_row0, lens_rows, lens_first;
    std::vector<std::array<std::int32_t, 2>> extent;

    SearchData(const Plane<CensusCode>& ct, const MlaGeometry& g, const SearchPlan& plan) {
        pad_x = plan.max_offset_px + kChunk + 1;
        pad_y = plan.max_offset_px + 1;
        padded_width = g.width + 2 * pad_x;
        const std::size_t n = static_cast<std::size_t>(padded_width) * (g.height + 2 * pad_y);
        census.assign(n, 0);
        key.assign(n, -1);
        const std::size_t nl = g.lenses.size();
        std::vector<std::int32_t> row1(nl, -1);
        lens_row0.assign(nl, g.height);
        for (int y = 0; y < g.height; ++y) {
            const std::size_t src = static_cast<std::size_t>(y) * g.width;
            const std::size_t dst = at(0, y);
            for (int x = 0; x < g.width; ++x) {
                census[dst + x] = static_cast<Code>(ct.data[src + x]);
                key[dst + x] = g.valid.data[src + x] ? g.lens_of_pixel.data[src + x] : -1;
            }
            for (int x = 0; x < g.width; ++x) {
                const std::int32_t l = key[dst + x];
                if (l < 0) continue;
                lens_row0[static_cast<std::size_t>(l)] = std::min(lens_row0[static_cast<std::size_t>(l)], y);
                row1[static_cast<std::size_t>(l)] = y;
            }
        }
        lens_rows.assign(nl, 0);
        lens_first.assign(nl, 0);
        std::size_t total = 0;
        for (std::size_t l = 0; l < nl; ++l) {
            lens_rows[l] = std::max(0, row1[l] - lens_row0[l] + 1);
            lens_first[l] = static_cast<std::int32_t>(total);
            total += static_cast<std::size_t>(lens_rows[l]);
        }
        extent.assign(total, {g.width, 0});
        for (int y = 0; y < g.height; ++y) {
            const std::int32_t* kr = &key[at(0, y)];
            for (int x = 0; x < g.width; ++x) {
                const std::int32_t l = kr[x];
                if (l < 0) continue;
                auto& e = extent[static_cast<std::size_t>(lens_first[static_cast<std::size_t>(l)] + y - lens_row0[static_cast<std::size_t>(l)])];
                e[0] = std::min(e[0], x);
                e[1] = x + 1;
            }
        }
        const std::size_t nt = plan.targets.size();
        target_lens.assign(nl * nt, -2);
        for (std::size_t l = 0; l < nl; ++l)
            for (std::size_t t = 0; t < nt; ++t) {
                const LatticeCoord o = plan.targets[t].target.offset;
                const LatticeCoord c{g.lenses[l].lattice.a + o.a, g.lenses[l].lattice.b + o.b};
                const int idx = g.lens_index(c);
                target_lens[l * nt + t] = idx >= 0 ? idx : -2;
            }
    }
    [[nodiscard]] std::size_t at(int x, int y) const {
        return static_cast<std::size_t>(y + pad_y) * padded_width + (x + pad_x);
    }
    static std::vector<Code>& scratch_census() {
        thread_local std::vector<Code> v;
        return v;
    }
    static std::vector<std::int32_t>& scratch_key() {
        thread_local std::vector<std::int32_t> v;
        return v;
    }
};

// One candidate of one chunk: its offset from the chunk's pixels and its index k (k < 0 ends a list).
struct ChunkCandidate {
    std::ptrdiff_t offset;
    std::int32_t k;
};

// Lane state of one run of reference pixels (structure of arrays, one lane per pixel, padded to
// whole chunks; padding lanes are never active).
struct RunState {
    std::vector<std::int32_t> active, matched_prev, matched_now, compared, groups, visited, present, cost, target, candidate;
    void resize(std::size_t n) {
        for (std::vector<std::int32_t>* v : {&active, &matched_prev, &matched_now, &compared, &groups, &visited, &present,
                                             &cost, &target, &candidate})
            v->resize(n);
    }
};

// Every listed candidate of one target over one chunk of kChunk reference pixels: a pure compare of
// contiguous arrays (the target lens is a constant), the per-lane best kept in registers across
// candidates, then folded into the run state of the active lanes. The list is terminated by k < 0
// (an uncounted loop, so only the lane loops are vectorised). Lanes beyond the run are computed too;
// they are not active, so nothing of them is kept.
template <typename Code>
void compare_chunk(const Code* __restrict ref, const std::int32_t* __restrict key, const ChunkCandidate* list,
                   std::int32_t target_lens, std::int32_t t, std::int32_t threshold, RunState& s, std::size_t lane) {
    std::int32_t cost[kChunk], best_k[kChunk], compared[kChunk];
    Code r[kChunk];
    for (int i = 0; i < kChunk; ++i) {
        cost[i] = 255;
        best_k[i] = -1;
        compared[i] = 0;
        r[i] = ref[i];
    }
    for (const ChunkCandidate* e = list; e->k >= 0; ++e) {
        const Code* cq = ref + e->offset;
        const std::int32_t* kq = key + e->offset;
        const std::int32_t k = e->k;
        for (int i = 0; i < kChunk; ++i) {
            const std::int32_t c = std::popcount(static_cast<Code>(r[i] ^ cq[i]));
            const std::int32_t ok = kq[i] == target_lens;
            const bool better = ok & (c < cost[i]);   // within a target the first (smallest k) minimum wins
            cost[i] = better ? c : cost[i];
            best_k[i] = better ? k : best_k[i];
            compared[i] += ok;
        }
    }
    std::int32_t* __restrict active = &s.active[lane];
    std::int32_t* __restrict s_compared = &s.compared[lane];
    std::int32_t* __restrict matched = &s.matched_now[lane];
    std::int32_t* __restrict s_cost = &s.cost[lane];
    std::int32_t* __restrict s_target = &s.target[lane];
    std::int32_t* __restrict s_candidate = &s.candidate[lane];
    for (int i = 0; i < kChunk; ++i) {
        const std::int32_t a = active[i];
        s_compared[i] += a ? compared[i] : 0;
        const bool m = a & (cost[i] <= threshold);
        matched[i] |= m;
        // Best across pairs: lowest cost, ties to the shorter baseline (searched first).
        const bool better = m & (cost[i] < s_cost[i]);
        s_cost[i] = better ? cost[i] : s_cost[i];
        s_target[i] = better ? t : s_target[i];
        s_candidate[i] = better ? best_k[i] : s_candidate[i];
    }
}

// The search in runs of pixels that share a reference lens: within a run the target lens of every
// target is a constant, and each candidate only has to be tried on the chunks of the run whose
// shifted pixels can land in the target lens's x-extent of the shifted row.
template <typename Code>
void search_rows(const SearchData<Code>& d, const MlaGeometry& g, const SearchPlan& plan, const AlgorithmParams& params,
                 int y_begin, int y_end, BestMatchResult& out) {
    const int w = g.width;
    const std::size_t nt = plan.targets.size();
    const int groups = group_count(plan);
    const std::int32_t threshold = params.match_threshold_bits;
    std::vector<std::uint8_t> always(static_cast<std::size_t>(groups));
    for (int grp = 0; grp < groups; ++grp) always[static_cast<std::size_t>(grp)] = group_always_searched(plan, grp, params);
    // Per-run lane state, sized for the longest possible run rounded up to whole chunks.
    const std::size_t lanes = static_cast<std::size_t>(w + kChunk);
    RunState s;
    s.resize(lanes);
    // Per chunk of a run, the candidates to try (and room for the terminator).
    std::size_t list_stride = 1;
    for (const TargetPlan& tp : plan.targets) list_stride = std::max(list_stride, tp.candidates.size() + 1);
    std::vector<ChunkCandidate> lists(lanes / kChunk * list_stride + list_stride);
    std::vector<int> list_size(lanes / kChunk + 1);
    for (int y = y_begin; y < y_end; ++y) {
        const std::size_t row = d.at(0, y);
        const Code* ct = &d.census[row];
        const std::int32_t* key = &d.key[row];
        BestMatch* best = &out.matches.data[out.matches.index(0, y)];
        PixelWork* work = &out.work.data[out.work.index(0, y)];
        int x0 = 0;
        while (x0 < w) {
            const std::int32_t lens = key[x0];
            if (lens < 0) {   // invalid pixel: not searched
                best[x0] = BestMatch{};
                work[x0] = PixelWork{};
                ++x0;
                continue;
            }
            int x1 = x0 + 1;
            while (x1 < w && key[x1] == lens) ++x1;
            const int n = x1 - x0;
            const int n_chunks = (n + kChunk - 1) / kChunk;
            const int n_lanes = n_chunks * kChunk;
            for (int i = 0; i < n_lanes; ++i) {
                const std::size_t iu = static_cast<std::size_t>(i);
                s.matched_prev[iu] = i < n;   // padding lanes never become active
                s.compared[iu] = 0;
                s.groups[iu] = 0;
                s.visited[iu] = 0;
                s.present[iu] = 0;
                s.cost[iu] = 255;
                s.target[iu] = -1;
                s.candidate[iu] = -1;
            }
            const std::int32_t* lens_targets = &d.target_lens[static_cast<std::size_t>(lens) * nt];
            for (int grp = 0; grp < groups; ++grp) {
                // Section 5.2: longer baselines only if the previous (shorter) distance found a match.
                const int t_begin = plan.group_first_target[static_cast<std::size_t>(grp)];
                const int t_end = plan.group_first_target[static_cast<std::size_t>(grp) + 1];
                std::int32_t n_present = 0;
                for (int t = t_begin; t < t_end; ++t) n_present += lens_targets[t] >= 0;
                const std::int32_t n_targets = t_end - t_begin;
                const std::int32_t all = always[static_cast<std::size_t>(grp)];
                int n_active = 0;
                for (int i = 0; i < n_lanes; ++i) {
                    const std::size_t iu = static_cast<std::size_t>(i);
                    const std::int32_t a = (all & (i < n)) | s.matched_prev[iu];
                    s.active[iu] = a;
                    s.matched_now[iu] = 0;
                    s.groups[iu] += a;
                    s.visited[iu] += a * n_targets;
                    s.present[iu] += a * n_present;
                    n_active += a;
                }
                if (n_active == 0) break;
                for (int t = t_begin; t < t_end; ++t) {
                    const std::int32_t tl = lens_targets[t];
                    if (tl < 0) continue;   // target lens outside the image: nothing compared, no match
                    for (int c = 0; c < n_chunks; ++c) list_size[static_cast<std::size_t>(c)] = 0;
                    const std::size_t tlu = static_cast<std::size_t>(tl);
                    const int t_row0 = d.lens_row0[tlu], t_rows = d.lens_rows[tlu];
                    const std::array<std::int32_t, 2>* t_extent = &d.extent[static_cast<std::size_t>(d.lens_first[tlu])];
                    const std::vector<Candidate>& cands = plan.targets[static_cast<std::size_t>(t)].candidates;
                    for (std::size_t k = 0; k < cands.size(); ++k) {
                        // Only chunks whose shifted pixels can land in the target lens's extent of the shifted row.
                        const int dx = cands[k].dx, dy = cands[k].dy;
                        const int r = y + dy - t_row0;
                        if (static_cast<unsigned>(r) >= static_cast<unsigned>(t_rows)) continue;
                        const int lo = std::max(x0, t_extent[r][0] - dx);
                        const int hi = std::min(x1, t_extent[r][1] - dx);
                        if (lo >= hi) continue;
                        const ChunkCandidate e{static_cast<std::ptrdiff_t>(dy) * d.padded_width + dx, static_cast<std::int32_t>(k)};
                        for (int c = (lo - x0) / kChunk; c * kChunk < hi - x0; ++c)
                            lists[static_cast<std::size_t>(c) * list_stride + static_cast<std::size_t>(list_size[static_cast<std::size_t>(c)]++)] = e;
                    }
                    for (int c = 0; c < n_chunks; ++c) {
                        const std::size_t cu = static_cast<std::size_t>(c);
                        if (list_size[cu] == 0) continue;   // nothing compared: cost 255, no match
                        lists[cu * list_stride + static_cast<std::size_t>(list_size[cu])] = ChunkCandidate{0, -1};
                        const int x = x0 + c * kChunk;
                        compare_chunk<Code>(ct + x, key + x, &lists[cu * list_stride], tl, t, threshold, s, cu * kChunk);
                    }
                }
                for (int i = 0; i < n_lanes; ++i) s.matched_prev[static_cast<std::size_t>(i)] = s.matched_now[static_cast<std::size_t>(i)];
            }
            for (int i = 0; i < n; ++i) {
                const std::size_t iu = static_cast<std::size_t>(i);
                BestMatch& b = best[x0 + i];
                b.target = static_cast<std::int16_t>(s.target[iu]);
                b.candidate = static_cast<std::int16_t>(s.candidate[iu]);
                b.cost = static_cast<std::uint8_t>(s.cost[iu]);
                PixelWork& pw = work[x0 + i];
                pw.targets_visited = static_cast<std::uint8_t>(s.visited[iu]);
                pw.targets_present = static_cast<std::uint8_t>(s.present[iu]);
                pw.candidates_compared = static_cast<std::uint16_t>(s.compared[iu]);
                pw.groups_visited = static_cast<std::uint8_t>(s.groups[iu]);
                pw.stop = s.groups[iu] < groups ? StopReason::no_match_at_shorter : StopReason::all_targets_searched;
            }
            x0 = x1;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Fast path (docs/performance.md, round 2): whole rows in 8-bit lanes. Census codes of up to 24 bits
// are split into three byte planes, and the lens of each pixel is replaced by an 8-bit label that is
// proven (per frame, below) to tell the target lens apart from every other lens a candidate can reach.
// Per (row, target, candidate) one contiguous loop over the row: no per-run or per-candidate
// bookkeeping. The per-target best is min((min(cost, thr + 1) << 5) | k), cost and first k in one byte.
// Thresholds > 6 or M > 32 keep cost and k in separate byte lanes. Inputs outside its limits (codes wider
// than 24 bits, label conflicts, ...) take the path above.
constexpr std::uint8_t kLabelInvalid = 255;   // invalid pixel (never a target lens)
constexpr std::uint8_t kLabelNone = 254;      // no target lens / inactive pixel (never a pixel's label)

constexpr int kLanes = 64;   // the row loops run over whole blocks of this many pixels

struct FastData {
    int width = 0, height = 0;
    int lanes = 0;         // width rounded up to whole blocks
    std::ptrdiff_t stride = 0;   // row stride of the planes; columns [-pad, lanes + pad) exist (pad: code 0, invalid)
    std::uint8_t* c0 = nullptr;   // census bits 0-7, 8-15, 16-23; [y * stride + x]
    std::uint8_t* c1 = nullptr;
    std::uint8_t* c2 = nullptr;
    const std::uint8_t* lab = nullptr;  // label of the pixel's lens, kLabelInvalid for invalid pixels
    std::vector<std::uint8_t> target_label;   // [lens * n_targets + t], kLabelNone when absent
    // Runs of valid pixels of one lens, row by row: runs [row_first_run[y], row_first_run[y + 1]).
    struct Run {
        std::int32_t x0, x1, lens;
    };
    std::vector<Run> runs;
    std::vector<std::int32_t> row_first_run;
    bool usable = false;
};

// Byte planes and labels of a frame: `store` holds the four planes (code bytes 0-7, 8-15, 16-23,
// label); it is resized to plane_elements(f) * 4 bytes plus 64 bytes of alignment slack. The codes are filled per row afterwards
// (fill_code_rows). f.usable tells whether the labels are proven exact for this geometry.
std::size_t plane_elements(const FastData& f) { return static_cast<std::size_t>(f.stride) * static_cast<std::size_t>(f.height); }

// starts[x] = 1 where a run of pixels with the same validity and lens begins (x = 0 always).
void mark_run_starts(const std::uint8_t* __restrict valid, const std::int32_t* __restrict lens, std::uint8_t* __restrict starts, int n) {
    starts[0] = 1;
    for (int x = 1; x < n; ++x) starts[x] = (valid[x] != valid[x - 1]) | (lens[x] != lens[x - 1]);
}

// The first x' >= x with starts[x'] set, eight bytes at a time.
int next_run_start(const std::uint8_t* starts, int x) {
    for (;; x += 8) {
        std::uint64_t word;
        std::memcpy(&word, starts + x, sizeof word);
        if (word == 0) continue;
        // The byte at the lowest address is the least significant one on little-endian machines.
        if constexpr (std::endian::native == std::endian::little) return x + std::countr_zero(word) / 8;
        else return x + std::countl_zero(word) / 8;
    }
}

FastData make_fast_geometry(const MlaGeometry& g, const SearchPlan& plan, const AlgorithmParams& params,
                            std::vector<std::uint32_t>& store) {
    FastData f;
    f.width = g.width;
    f.height = g.height;
    const std::size_t nt = plan.targets.size();
    const int m = plan.candidates_per_target;
    if (census_bits(params.census_window) > 24 || params.match_threshold_bits < 0 || params.match_threshold_bits > 250 ||
        m > 250 || nt > 250 || g.width <= 0 || g.height <= 0)
        return f;
    // Labels from lattice coordinates: equal labels are >= 15 lattice steps apart.
    constexpr int kP = 15;
    const std::size_t nl = g.lenses.size();
    std::vector<std::uint8_t> label(nl);
    for (std::size_t l = 0; l < nl; ++l)
        label[l] = static_cast<std::uint8_t>(positive_mod(g.lenses[l].lattice.a, kP) * kP + positive_mod(g.lenses[l].lattice.b, kP));
    // Four byte planes in one vector of 32-bit elements.
    f.lanes = (g.width + kLanes - 1) / kLanes * kLanes;
    // Pixel 0 of every row 64-byte aligned (left pad and row stride whole cache lines, the base aligned
    // in 64 bytes of slack): a candidate whose offset has dx = 0 then loads whole lines.
    const int pad = (plan.max_offset_px + 1 + kLanes - 1) / kLanes * kLanes;
    f.stride = (pad + f.lanes + plan.max_offset_px + 1 + kLanes - 1) / kLanes * kLanes;
    const std::size_t n = plane_elements(f);
    store.resize(n + kLanes / sizeof(std::uint32_t));
    std::uint8_t* base = reinterpret_cast<std::uint8_t*>(store.data());
    base += (kLanes - reinterpret_cast<std::uintptr_t>(base) % kLanes) % kLanes;
    std::fill(base, base + 3 * n, std::uint8_t{0});
    std::fill(base + 3 * n, base + 4 * n, kLabelInvalid);
    std::uint8_t* lb = base + 3 * n;
    // Bounding box of each lens's valid pixels.
    std::vector<std::array<int, 4>> box(nl, {g.width, g.height, -1, -1});   // x0, y0, x1, y1 (inclusive)
    f.row_first_run.assign(static_cast<std::size_t>(g.height) + 1, 0);
    // Run starts of a row; the 8 bytes past the row end stay set and stop the word scan.
    std::vector<std::uint8_t> starts(static_cast<std::size_t>(g.width) + 8, 1);
    for (int y = 0; y < g.height; ++y) {
        const std::size_t r = static_cast<std::size_t>(y) * g.width;
        const std::size_t o = static_cast<std::size_t>(y) * static_cast<std::size_t>(f.stride) + static_cast<std::size_t>(pad);
        f.row_first_run[static_cast<std::size_t>(y)] = static_cast<std::int32_t>(f.runs.size());
        mark_run_starts(&g.valid.data[r], &g.lens_of_pixel.data[r], starts.data(), g.width);
        for (int x0 = 0, x1 = 0; x0 < g.width; x0 = x1) {   // runs of one lens: label and bounding box once per run
            x1 = next_run_start(starts.data(), x0 + 1);
            if (!g.valid.data[r + static_cast<std::size_t>(x0)]) continue;   // stays kLabelInvalid
            const std::int32_t l = g.lens_of_pixel.data[r + static_cast<std::size_t>(x0)];
            const std::size_t lu = static_cast<std::size_t>(l);
            f.runs.push_back({x0, x1, l});
            std::fill(lb + o + x0, lb + o + x1, label[lu]);
            auto& b = box[lu];
            b[0] = std::min(b[0], x0);
            b[1] = std::min(b[1], y);
            b[2] = std::max(b[2], x1 - 1);
            b[3] = y;
        }
    }
    f.row_first_run[static_cast<std::size_t>(g.height)] = static_cast<std::int32_t>(f.runs.size());
    f.c0 = base + pad;
    f.c1 = base + n + pad;
    f.c2 = base + 2 * n + pad;
    f.lab = lb + pad;
    f.target_label.assign(nl * nt, kLabelNone);
    for (std::size_t l = 0; l < nl; ++l)
        for (std::size_t t = 0; t < nt; ++t) {
            const LatticeCoord o = plan.targets[t].target.offset;
            const int idx = g.lens_index({g.lenses[l].lattice.a + o.a, g.lenses[l].lattice.b + o.b});
            if (idx >= 0) f.target_label[l * nt + t] = label[static_cast<std::size_t>(idx)];
        }
    // Exactness of the labels: a pixel of lens l1 must never be mistaken for target lens l2 != l1 with the
    // same label. A candidate of a reference pixel of lens l moves it by at most max_offset_px in x and y,
    // so it is enough that no lens l with target l2 has l1's box within max_offset_px of its own box.
    // Lenses with l2's label sit at lattice coordinates l2 + kP (i, j); only those with max(|i|, |j|) <= k_far
    // can be that close: |c1 - c2| >= (sqrt(3) / 2) kP d max(|i|, |j|) on the hexagonal lattice, while a
    // conflict needs |c1 - c2| <= sqrt(2) (reach + 2 box_reach) + the longest baseline.
    const int reach = plan.max_offset_px;
    double box_reach = 0.0, longest_baseline = 0.0;
    for (std::size_t l = 0; l < nl; ++l) {
        if (box[l][2] < 0) continue;
        const Vec2 c = g.lenses[l].centre_px;
        box_reach = std::max({box_reach, c.x - box[l][0], box[l][2] - c.x, c.y - box[l][1], box[l][3] - c.y});
    }
    for (const TargetPlan& tp : plan.targets) longest_baseline = std::max(longest_baseline, tp.baseline_px);
    const double conflict_distance = std::sqrt(2.0) * (reach + 2.0 * box_reach + 2.0) + longest_baseline;
    // (The 2 px in conflict_distance cover rounding; k_far = 0, the usual case, needs no check at all.)
    const int k_far = static_cast<int>(conflict_distance / (0.5 * std::sqrt(3.0) * kP * g.diameter_px));
    for (std::size_t l2 = 0; k_far > 0 && l2 < nl; ++l2) {
        const LatticeCoord c2l = g.lenses[l2].lattice;
        for (std::size_t t = 0; t < nt; ++t) {
            const LatticeCoord o = plan.targets[t].target.offset;
            const int l = g.lens_index({c2l.a - o.a, c2l.b - o.b});
            if (l < 0) continue;
            const auto& bl = box[static_cast<std::size_t>(l)];
            if (bl[2] < 0) continue;
            for (int i = -k_far; i <= k_far; ++i)
                for (int j = -k_far; j <= k_far; ++j) {
                    if (i == 0 && j == 0) continue;
                    const int l1 = g.lens_index({c2l.a + kP * i, c2l.b + kP * j});
                    if (l1 < 0) continue;
                    const auto& b1 = box[static_cast<std::size_t>(l1)];
                    if (b1[2] < 0) continue;
                    if (b1[0] <= bl[2] + reach && b1[2] >= bl[0] - reach && b1[1] <= bl[3] + reach && b1[3] >= bl[1] - reach)
                        return f;   // possible confusion: take the exact general path
                }
        }
    }
    f.usable = true;
    return f;
}

// Bytes 0, 1, 2 of n codes into three planes.
void split_codes(const CensusCode* __restrict in, std::uint8_t* __restrict c0, std::uint8_t* __restrict c1, std::uint8_t* __restrict c2,
                 int n) {
    for (int x = 0; x < n; ++x) {
        c0[x] = static_cast<std::uint8_t>(in[x]);
        c1[x] = static_cast<std::uint8_t>(in[x] >> 8);
        c2[x] = static_cast<std::uint8_t>(in[x] >> 16);
    }
}

// Splits the codes of rows [y0, y1) (`codes` points at row y0, width codes per row) into the byte planes.
void fill_code_rows(const FastData& f, const CensusCode* codes, int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
        const std::ptrdiff_t o = static_cast<std::ptrdiff_t>(y) * f.stride;
        split_codes(codes + static_cast<std::size_t>(y - y0) * static_cast<std::size_t>(f.width), f.c0 + o, f.c1 + o, f.c2 + o, f.width);
    }
}

FastData make_fast_data(const Plane<CensusCode>& ct, const MlaGeometry& g, const SearchPlan& plan, const AlgorithmParams& params) {
    // The byte planes live in the per-thread scratch of the 32-bit path.
    FastData f = make_fast_geometry(g, plan, params, SearchData<std::uint32_t>::scratch_census());
    if (f.usable) fill_code_rows(f, ct.data.data(), 0, g.height);
    return f;
}

// Popcount of three bytes (a 24-bit code split in byte planes), in a form the loops vectorise: with a
// byte popcount instruction (AVX-512 BITALG) std::popcount, otherwise a SWAR count within each byte
// (after two steps each nibble holds <= 4, so the three sums still fit a nibble pair).
inline std::uint8_t popcount3(unsigned x0, unsigned x1, unsigned x2) {
#if defined(__AVX512BITALG__)
    return static_cast<std::uint8_t>(std::popcount(static_cast<std::uint8_t>(x0)) + std::popcount(static_cast<std::uint8_t>(x1)) +
                                     std::popcount(static_cast<std::uint8_t>(x2)));
#else
    std::uint8_t a0 = static_cast<std::uint8_t>(x0), a1 = static_cast<std::uint8_t>(x1), a2 = static_cast<std::uint8_t>(x2);
    a0 = static_cast<std::uint8_t>(a0 - ((a0 >> 1) & 0x55));
    a1 = static_cast<std::uint8_t>(a1 - ((a1 >> 1) & 0x55));
    a2 = static_cast<std::uint8_t>(a2 - ((a2 >> 1) & 0x55));
    a0 = static_cast<std::uint8_t>((a0 & 0x33) + ((a0 >> 2) & 0x33));
    a1 = static_cast<std::uint8_t>((a1 & 0x33) + ((a1 >> 2) & 0x33));
    a2 = static_cast<std::uint8_t>((a2 & 0x33) + ((a2 >> 2) & 0x33));
    const std::uint8_t sum = static_cast<std::uint8_t>(a0 + a1 + a2);
    return static_cast<std::uint8_t>((sum & 0x0F) + (sum >> 4));
#endif
}

// One target's result folded into the pixel state (inactive or absent lanes have best = 255: no match).
void fold_target(const std::uint8_t* __restrict best, const std::uint8_t* __restrict cnt, std::uint8_t* __restrict mnow,
                 std::uint8_t* __restrict scost, std::uint8_t* __restrict starget, std::uint8_t* __restrict scand,
                 std::uint16_t* __restrict compared, int n, std::uint8_t t, std::uint8_t thr) {
    for (int x = 0; x < n; ++x) {
        const std::uint8_t b = best[x];
        const std::uint8_t c = static_cast<std::uint8_t>(b >> 5);
        const std::uint8_t m = c <= thr;
        mnow[x] |= m;
        const bool better = m & (c < scost[x]);   // ties to the shorter baseline (searched first)
        scost[x] = better ? c : scost[x];
        starget[x] = better ? t : starget[x];
        scand[x] = better ? static_cast<std::uint8_t>(b & 31) : scand[x];
        compared[x] = static_cast<std::uint16_t>(compared[x] + cnt[x]);
    }
}

// N candidates in one pass over a stretch of a row (the reference codes, target labels and the
// per-lane best are loaded once): per lane, byte popcount of the three code planes, the cost clamped
// to thr + 1 and packed with k, kept if smaller and the shifted pixel carries the target label. The
// packed minimum does not depend on the order of the candidates.
template <int N>
void compare_row_n(const std::uint8_t* __restrict p0, const std::uint8_t* __restrict p1, const std::uint8_t* __restrict p2,
                   const std::uint8_t* __restrict c0, const std::uint8_t* __restrict c1, const std::uint8_t* __restrict c2,
                   const std::uint8_t* __restrict lab, const std::ptrdiff_t* offsets, const std::uint8_t* ks,
                   const std::uint8_t* __restrict tk, std::uint8_t* __restrict best, std::uint8_t* __restrict cnt, int n,
                   std::uint8_t thr1) {
    std::ptrdiff_t o[N];
    std::uint8_t kk[N];
    for (int j = 0; j < N; ++j) {
        o[j] = offsets[j];
        kk[j] = ks[j];
    }
    for (int x = 0; x < n; ++x) {
        const std::uint8_t a0 = p0[x], a1 = p1[x], a2 = p2[x], t = tk[x];
        std::uint8_t b = best[x], m = cnt[x];
        for (int j = 0; j < N; ++j) {
            std::uint8_t c = popcount3(a0 ^ c0[o[j] + x], a1 ^ c1[o[j] + x], a2 ^ c2[o[j] + x]);
            c = c < thr1 ? c : thr1;
            const bool ok = lab[o[j] + x] == t;
            const std::uint8_t v = static_cast<std::uint8_t>((c << 5) | kk[j]);
            b = ok && v < b ? v : b;
            m = ok ? static_cast<std::uint8_t>(m + 1) : m;
        }
        best[x] = b;
        cnt[x] = m;
    }
}

// Up to eight candidates in one pass (compare_row_n with N = n_cands).
void compare_row_upto8(int n_cands, const std::uint8_t* p0, const std::uint8_t* p1, const std::uint8_t* p2, const std::uint8_t* c0,
                       const std::uint8_t* c1, const std::uint8_t* c2, const std::uint8_t* lab, const std::ptrdiff_t* offsets,
                       const std::uint8_t* ks, const std::uint8_t* tk, std::uint8_t* best, std::uint8_t* cnt, int n,
                       std::uint8_t thr1) {
    switch (n_cands) {
    case 8: compare_row_n<8>(p0, p1, p2, c0, c1, c2, lab, offsets, ks, tk, best, cnt, n, thr1); break;
    case 7: compare_row_n<7>(p0, p1, p2, c0, c1, c2, lab, offsets, ks, tk, best, cnt, n, thr1); break;
    case 6: compare_row_n<6>(p0, p1, p2, c0, c1, c2, lab, offsets, ks, tk, best, cnt, n, thr1); break;
    case 5: compare_row_n<5>(p0, p1, p2, c0, c1, c2, lab, offsets, ks, tk, best, cnt, n, thr1); break;
    case 4: compare_row_n<4>(p0, p1, p2, c0, c1, c2, lab, offsets, ks, tk, best, cnt, n, thr1); break;
    case 3: compare_row_n<3>(p0, p1, p2, c0, c1, c2, lab, offsets, ks, tk, best, cnt, n, thr1); break;
    case 2: compare_row_n<2>(p0, p1, p2, c0, c1, c2, lab, offsets, ks, tk, best, cnt, n, thr1); break;
    default: compare_row_n<1>(p0, p1, p2, c0, c1, c2, lab, offsets, ks, tk, best, cnt, n, thr1); break;
    }
}

#if PLENSIM_BM_AVX512
// Byte i of [base, base + 32) to the low byte of word i (a vpermb index; the odd bytes are masked off).
inline __m512i widen_index(int base) {
    alignas(64) std::uint8_t w[kLanes];
    for (int i = 0; i < kLanes; ++i) w[i] = static_cast<std::uint8_t>(base + i / 2);
    return _mm512_load_si512(w);
}

std::uint8_t target_lanes(const std::uint8_t* __restrict act, const std::uint8_t* __restrict rl, std::uint8_t* __restrict present,
                          std::uint8_t* __restrict tk, std::uint8_t* __restrict best, std::uint8_t* __restrict cnt);

// (min(c, thr1) << 5) for c = 0..63, the common part of the per-candidate tables.
__m512i clamp_shift_table(std::uint8_t thr1) {
    alignas(64) std::uint8_t t[kLanes];
    for (int c = 0; c < kLanes; ++c) t[c] = static_cast<std::uint8_t>((c < thr1 ? c : thr1) << 5);
    return _mm512_load_si512(t);
}



// The pixel state a target is folded into (fold_target), and the target's per-block bookkeeping.
struct TargetFold {
    const std::uint8_t* act;   // 0/1: the pixel searches this group
    const std::uint8_t* rl;    // target label of the pixel's target lens (kLabelNone: absent)
    std::uint8_t* present;
    std::uint8_t* tk;          // target label of each searching lane, kLabelNone elsewhere (first pass)
    std::uint8_t* best;        // packed best and count between passes
    std::uint8_t* cnt;
    std::uint8_t* block_any;   // per block: a lane searches this target (first pass)
    std::uint8_t* mnow;
    std::uint8_t* scost;
    std::uint8_t* starget;
    std::uint8_t* scand;
    std::uint16_t* compared;
    std::uint8_t t, thr;
};

// One pass of N candidates of one target over the blocks [xa, xb) of a row. The first pass does what
// target_lanes does (labels, presence, reset) in registers and marks the blocks without a searching
// lane, which every pass skips; the last pass folds the target into the pixel state (as fold_target)
// instead of storing best and count.
template <int N>
void target_pass_vbmi(const std::uint8_t* r0, std::ptrdiff_t plane, const std::uint8_t* q0, const std::ptrdiff_t* offsets,
                      const std::uint8_t* ks, const __m512i* tables, int xa, int xb, bool first, bool last, const TargetFold& s) {
    std::ptrdiff_t o[N];
    __m512i table[N];
    for (int j = 0; j < N; ++j) {
        o[j] = offsets[j];
        table[j] = _mm512_load_si512(&tables[ks[j]]);
    }
    const std::uint8_t* const b0 = q0;
    const std::uint8_t* const b1 = q0 + plane;
    const std::uint8_t* const b2 = q0 + 2 * plane;
    const std::uint8_t* const b3 = q0 + 3 * plane;
    const __m512i none = _mm512_set1_epi8(static_cast<char>(kLabelNone));
    const __m512i minus_one = _mm512_set1_epi8(-1);
    const __m512i zero = _mm512_setzero_si512();
    for (int x = xa; x < xb; x += kLanes) {
        __m512i t, b, m;
        if (first) {
            const __m512i r = _mm512_loadu_si512(s.rl + x);
            const __mmask64 p = _mm512_cmpneq_epi8_mask(_mm512_loadu_si512(s.act + x), zero) & _mm512_cmpneq_epi8_mask(r, none);
            s.block_any[x / kLanes] = p != 0;
            if (p == 0) continue;   // nothing compared, no match: nothing to fold
            const __m512i pr = _mm512_loadu_si512(s.present + x);
            _mm512_storeu_si512(s.present + x, _mm512_mask_sub_epi8(pr, p, pr, minus_one));
            t = _mm512_mask_mov_epi8(none, p, r);
            if (!last) _mm512_storeu_si512(s.tk + x, t);
            b = minus_one;
            m = zero;
        } else {
            if (!s.block_any[x / kLanes]) continue;
            t = _mm512_loadu_si512(s.tk + x);
            b = _mm512_loadu_si512(s.best + x);
            m = _mm512_loadu_si512(s.cnt + x);
        }
        const __m512i a0 = _mm512_loadu_si512(r0 + x);
        const __m512i a1 = _mm512_loadu_si512(r0 + plane + x);
        const __m512i a2 = _mm512_loadu_si512(r0 + 2 * plane + x);
        for (int j = 0; j < N; ++j) {
            const std::ptrdiff_t i = o[j] + x;
            const __m512i h0 = _mm512_popcnt_epi8(_mm512_xor_si512(a0, _mm512_loadu_si512(b0 + i)));
            const __m512i h1 = _mm512_popcnt_epi8(_mm512_xor_si512(a1, _mm512_loadu_si512(b1 + i)));
            const __m512i h2 = _mm512_popcnt_epi8(_mm512_xor_si512(a2, _mm512_loadu_si512(b2 + i)));
            const __mmask64 ok = _mm512_cmpeq_epi8_mask(_mm512_loadu_si512(b3 + i), t);
            const __m512i v = _mm512_maskz_permutexvar_epi8(~__mmask64{0}, _mm512_add_epi8(_mm512_add_epi8(h0, h1), h2), table[j]);
            b = _mm512_mask_min_epu8(b, ok, b, v);
            m = _mm512_mask_sub_epi8(m, ok, m, minus_one);
        }
        if (!last) {
            _mm512_storeu_si512(s.best + x, b);
            _mm512_storeu_si512(s.cnt + x, m);
            continue;
        }
        // Fold: cost b >> 5 (7 when nothing was compared), a match if <= thr; lowest cost over the targets,
        // ties to the shorter baseline (searched first).
        const __m512i cost = _mm512_and_si512(_mm512_srli_epi16(b, 5), _mm512_set1_epi8(7));
        const __mmask64 match = _mm512_cmple_epu8_mask(cost, _mm512_set1_epi8(static_cast<char>(s.thr)));
        _mm512_storeu_si512(s.mnow + x, _mm512_mask_mov_epi8(_mm512_loadu_si512(s.mnow + x), match, _mm512_set1_epi8(1)));
        const __m512i sc = _mm512_loadu_si512(s.scost + x);
        const __mmask64 better = match & _mm512_cmplt_epu8_mask(cost, sc);
        _mm512_storeu_si512(s.scost + x, _mm512_mask_mov_epi8(sc, better, cost));
        _mm512_storeu_si512(s.starget + x,
                            _mm512_mask_mov_epi8(_mm512_loadu_si512(s.starget + x), better, _mm512_set1_epi8(static_cast<char>(s.t))));
        _mm512_storeu_si512(s.scand + x, _mm512_mask_mov_epi8(_mm512_loadu_si512(s.scand + x), better, _mm512_and_si512(b, _mm512_set1_epi8(31))));
        // Counts widened to 16 bits: bytes 0-31 and 32-63 to the low bytes of the words (odd bytes zeroed).
        const __m512i c_lo = _mm512_maskz_permutexvar_epi8(0x5555555555555555ULL, widen_index(0), m);
        const __m512i c_hi = _mm512_maskz_permutexvar_epi8(0x5555555555555555ULL, widen_index(32), m);
        _mm512_storeu_si512(s.compared + x, _mm512_add_epi16(_mm512_loadu_si512(s.compared + x), c_lo));
        _mm512_storeu_si512(s.compared + x + 32, _mm512_add_epi16(_mm512_loadu_si512(s.compared + x + 32), c_hi));
    }
}

// The results of pixels [0, n) of a row, 32 at a time, as write_row's scalar loop below writes them:
// both output structs are three 16-bit words per pixel (BestMatch: target, candidate, cost | padding 0;
// PixelWork: visited | present << 8, compared, groups | stop << 8), interleaved with word permutes.
// Returns the number of pixels written (a multiple of 32). Target and candidate indices must be < 128
// (a byte 255 sign-extends to -1).
std::size_t write_results_vbmi(const std::uint8_t* valid, const std::uint8_t* starget, const std::uint8_t* scand,
                               const std::uint8_t* scost, const std::uint8_t* visited, const std::uint8_t* present,
                               const std::uint16_t* compared, const std::uint8_t* ngroups, BestMatch* bm, PixelWork* work, std::size_t n,
                               int groups) {
    static_assert(sizeof(BestMatch) == 6 && offsetof(BestMatch, target) == 0 && offsetof(BestMatch, candidate) == 2 &&
                  offsetof(BestMatch, cost) == 4);
    static_assert(sizeof(PixelWork) == 6 && offsetof(PixelWork, targets_visited) == 0 && offsetof(PixelWork, targets_present) == 1 &&
                  offsetof(PixelWork, candidates_compared) == 2 && offsetof(PixelWork, groups_visited) == 4 &&
                  offsetof(PixelWork, stop) == 5 && sizeof(StopReason) == 1);
    // Output word g (of 96) is field g % 3 of pixel g / 3: fields 0 and 1 from a two-source permute of
    // streams a and b, field 2 merged from stream c.
    alignas(64) std::uint16_t ab[3][32], cc[3][32];
    __mmask32 from_c[3] = {0, 0, 0};
    for (int z = 0; z < 3; ++z)
        for (int j = 0; j < 32; ++j) {
            const int g = 32 * z + j, pixel = g / 3, field = g % 3;
            ab[z][j] = static_cast<std::uint16_t>(field == 0 ? pixel : 32 + pixel);
            cc[z][j] = static_cast<std::uint16_t>(pixel);
            if (field == 2) from_c[z] |= __mmask32{1} << j;
        }
    __m512i iab[3], ic[3];
    for (int z = 0; z < 3; ++z) {
        iab[z] = _mm512_load_si512(ab[z]);
        ic[z] = _mm512_load_si512(cc[z]);
    }
    const __m512i n_groups = _mm512_set1_epi16(static_cast<short>(groups));
    const __m512i stop_short = _mm512_set1_epi16(static_cast<short>(StopReason::no_match_at_shorter) << 8);
    const __m512i stop_all = _mm512_set1_epi16(static_cast<short>(StopReason::all_targets_searched) << 8);
    std::size_t x = 0;
    for (; x + 32 <= n; x += 32) {
        const auto bytes = [x](const std::uint8_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + x)); };
        const __m512i tg = _mm512_cvtepi8_epi16(bytes(starget));
        const __m512i cd = _mm512_cvtepi8_epi16(bytes(scand));
        const __m512i co = _mm512_cvtepu8_epi16(bytes(scost));
        const __m512i vp = _mm512_or_si512(_mm512_cvtepu8_epi16(bytes(visited)), _mm512_slli_epi16(_mm512_cvtepu8_epi16(bytes(present)), 8));
        const __m512i cm = _mm512_loadu_si512(compared + x);
        const __m512i ng = _mm512_cvtepu8_epi16(bytes(ngroups));
        const __mmask32 is_valid = _mm512_test_epi16_mask(_mm512_cvtepu8_epi16(bytes(valid)), _mm512_set1_epi16(0xFF));
        const __m512i stop = _mm512_maskz_mov_epi16(is_valid, _mm512_mask_blend_epi16(_mm512_cmplt_epu16_mask(ng, n_groups), stop_all, stop_short));
        const __m512i gs = _mm512_or_si512(ng, stop);
        std::uint8_t* ob = reinterpret_cast<std::uint8_t*>(bm + x);
        std::uint8_t* ow = reinterpret_cast<std::uint8_t*>(work + x);
        for (int z = 0; z < 3; ++z) {
            _mm512_storeu_si512(ob + 64 * z, _mm512_mask_permutexvar_epi16(_mm512_permutex2var_epi16(tg, iab[z], cd), from_c[z], ic[z], co));
            _mm512_storeu_si512(ow + 64 * z, _mm512_mask_permutexvar_epi16(_mm512_permutex2var_epi16(vp, iab[z], cm), from_c[z], ic[z], gs));
        }
    }
    return x;
}

// Every listed candidate of one target over the blocks [xa, xb) of a row, folded into the pixel state:
// target_lanes, the compare passes and fold_target of the portable path in passes of up to eight.
void search_target_vbmi(const std::uint8_t* r0, std::ptrdiff_t plane, const std::uint8_t* q0, const std::ptrdiff_t* off,
                        const std::uint8_t* ks, int n_k, const __m512i* tables, int xa, int xb, const TargetFold& s) {
    if (n_k == 0) {   // no candidate row inside the image: presence only
        for (int x = xa; x < xb; x += kLanes)
            target_lanes(s.act + x, s.rl + x, s.present + x, s.tk + x, s.best + x, s.cnt + x);
        return;
    }
    for (int j = 0; j < n_k; j += 8) {
        const bool first = j == 0, last = j + 8 >= n_k;
        switch (std::min(8, n_k - j)) {
        case 8: target_pass_vbmi<8>(r0, plane, q0, off + j, ks + j, tables, xa, xb, first, last, s); break;
        case 7: target_pass_vbmi<7>(r0, plane, q0, off + j, ks + j, tables, xa, xb, first, last, s); break;
        case 6: target_pass_vbmi<6>(r0, plane, q0, off + j, ks + j, tables, xa, xb, first, last, s); break;
        case 5: target_pass_vbmi<5>(r0, plane, q0, off + j, ks + j, tables, xa, xb, first, last, s); break;
        case 4: target_pass_vbmi<4>(r0, plane, q0, off + j, ks + j, tables, xa, xb, first, last, s); break;
        case 3: target_pass_vbmi<3>(r0, plane, q0, off + j, ks + j, tables, xa, xb, first, last, s); break;
        case 2: target_pass_vbmi<2>(r0, plane, q0, off + j, ks + j, tables, xa, xb, first, last, s); break;
        default: target_pass_vbmi<1>(r0, plane, q0, off + j, ks + j, tables, xa, xb, first, last, s); break;
        }
    }
}
#endif

// The same for thresholds or candidate counts too large to pack: cost and k in separate lanes.
void compare_row_wide(const std::uint8_t* __restrict p0, const std::uint8_t* __restrict p1, const std::uint8_t* __restrict p2,
                      const std::uint8_t* __restrict q0, const std::uint8_t* __restrict q1, const std::uint8_t* __restrict q2,
                      const std::uint8_t* __restrict ql, const std::uint8_t* __restrict tk, std::uint8_t* __restrict best,
                      std::uint8_t* __restrict best_k, std::uint8_t* __restrict cnt, int n, std::uint8_t k) {
    for (int x = 0; x < n; ++x) {
        const std::uint8_t c = popcount3(p0[x] ^ q0[x], p1[x] ^ q1[x], p2[x] ^ q2[x]);
        const std::uint8_t ok = ql[x] == tk[x];
        const bool better = ok & (c < best[x]);   // first (smallest k) minimum wins
        best[x] = better ? c : best[x];
        best_k[x] = better ? k : best_k[x];
        cnt[x] = static_cast<std::uint8_t>(cnt[x] + ok);
    }
}

void fold_target_wide(const std::uint8_t* __restrict best, const std::uint8_t* __restrict best_k, const std::uint8_t* __restrict cnt,
                      std::uint8_t* __restrict mnow, std::uint8_t* __restrict scost, std::uint8_t* __restrict starget,
                      std::uint8_t* __restrict scand, std::uint16_t* __restrict compared, int n, std::uint8_t t, std::uint8_t thr) {
    for (int x = 0; x < n; ++x) {
        const std::uint8_t c = best[x];
        const std::uint8_t m = c <= thr;   // nothing compared: 255 > thr
        mnow[x] |= m;
        const bool better = m & (c < scost[x]);
        scost[x] = better ? c : scost[x];
        starget[x] = better ? t : starget[x];
        scand[x] = better ? best_k[x] : scand[x];
        compared[x] = static_cast<std::uint16_t>(compared[x] + cnt[x]);
    }
}

// One block of lanes for one target: the target label of each active pixel whose target lens exists
// (kLabelNone otherwise), its presence counted, best and count reset. Returns whether any lane searches.
std::uint8_t target_lanes(const std::uint8_t* __restrict act, const std::uint8_t* __restrict rl, std::uint8_t* __restrict present,
                          std::uint8_t* __restrict tk, std::uint8_t* __restrict best, std::uint8_t* __restrict cnt) {
    std::uint8_t any = 0;
    for (int x = 0; x < kLanes; ++x) {
        const std::uint8_t p = act[x] & (rl[x] != kLabelNone);
        present[x] = static_cast<std::uint8_t>(present[x] + p);
        tk[x] = p ? rl[x] : kLabelNone;
        best[x] = 255;
        cnt[x] = 0;
        any |= p;
    }
    return any;
}

// The per-pixel state of a row at its start (every valid pixel searches the first group).
void row_lanes(const std::uint8_t* __restrict valid_row, std::uint8_t* __restrict valid, std::uint8_t* __restrict mprev,
               std::uint8_t* __restrict scost, std::uint8_t* __restrict starget, std::uint8_t* __restrict scand,
               std::uint8_t* __restrict ngroups, std::uint8_t* __restrict visited, std::uint8_t* __restrict present,
               std::uint16_t* __restrict compared, std::size_t n) {
    for (std::size_t x = 0; x < n; ++x) {
        valid[x] = valid_row[x] != 0;
        mprev[x] = 1;
        scost[x] = 255;
        starget[x] = 255;
        scand[x] = 255;
        ngroups[x] = 0;
        visited[x] = 0;
        present[x] = 0;
        compared[x] = 0;
    }
}

// The pixels searching a group: valid, and the group is always searched or the previous one matched.
void group_lanes(const std::uint8_t* __restrict valid, const std::uint8_t* __restrict mprev, std::uint8_t* __restrict act,
                 std::uint8_t* __restrict mnow, std::uint8_t* __restrict ngroups, std::uint8_t* __restrict visited, std::size_t n,
                 std::uint8_t all, std::uint8_t n_targets) {
    for (std::size_t x = 0; x < n; ++x) {
        const std::uint8_t a = valid[x] & (all | mprev[x]);
        act[x] = a;
        mnow[x] = 0;
        ngroups[x] = static_cast<std::uint8_t>(ngroups[x] + a);
        visited[x] = static_cast<std::uint8_t>(visited[x] + (a ? n_targets : 0));
    }
}

void search_rows_fast(const FastData& f, const MlaGeometry& g, const SearchPlan& plan, const AlgorithmParams& params,
                      int y_begin, int y_end, BestMatchResult& out) {
    const int w = f.width, h = f.height;
    const std::size_t wu = static_cast<std::size_t>(w);
    const std::size_t nt = plan.targets.size();
    const int groups = group_count(plan);
    const std::uint8_t thr = static_cast<std::uint8_t>(params.match_threshold_bits);
    const std::uint8_t thr1 = static_cast<std::uint8_t>(thr + 1);
    // Cost and k packed in one byte when (thr + 1) << 5 | k fits.
    const bool packed = params.match_threshold_bits <= 6 && plan.candidates_per_target <= 32;
    std::vector<std::uint8_t> always(static_cast<std::size_t>(groups));
    for (int grp = 0; grp < groups; ++grp) always[static_cast<std::size_t>(grp)] = group_always_searched(plan, grp, params);
    [[maybe_unused]] const std::ptrdiff_t plane = f.c1 - f.c0;   // the four byte planes are this far apart
#if PLENSIM_BM_AVX512
    const __m512i clamp_shift = clamp_shift_table(thr1);
    __m512i tables[32];   // per candidate index k the table of the packed cost/k byte (packed: M <= 32)
    for (int k = 0; k < 32; ++k) tables[k] = _mm512_or_si512(clamp_shift, _mm512_set1_epi8(static_cast<char>(k)));
    std::vector<std::uint8_t> block_any(static_cast<std::size_t>(f.lanes / kLanes) + 1);
    // Target and candidate bytes sign-extend to the int16 fields (255: -1) when every index is < 128.
    const bool vector_output = nt < 128 && plan.candidates_per_target < 128;
#endif
    // Per-pixel state of a row, padded to whole blocks (padding lanes are never active).
    const std::size_t wl = static_cast<std::size_t>(f.lanes);
    // runlab: per target a row of target labels, stride wl + kLanes (room for whole-block stores).
    const std::size_t rs = wl + kLanes;
    std::vector<std::uint8_t, Aligned64<std::uint8_t>> runlab(nt * rs, kLabelNone), valid(wl), act(wl), mprev(wl), mnow(wl), tk(wl), best(wl),
        best_k(wl), cnt(wl), scost(wl), starget(wl), scand(wl), ngroups(wl), visited(wl), present(wl);
    std::vector<std::uint16_t, Aligned64<std::uint16_t>> compared(wl);
    std::vector<std::array<int, 2>> spans(wl / kLanes + 1);
    std::size_t max_m = 0;
    for (const TargetPlan& tp : plan.targets) max_m = std::max(max_m, tp.candidates.size());
    std::vector<std::ptrdiff_t> k_off(max_m);
    std::vector<std::uint8_t> k_idx(max_m);
    // Per target the offsets of all its candidates from the reference pixel, and the identity list
    // of k; rows closer than reach_y to the top or bottom list only the candidates inside the image.
    std::vector<std::ptrdiff_t> all_off(nt * max_m);
    std::vector<std::uint8_t> all_idx(max_m);
    int reach_y = 0;
    for (std::size_t t = 0; t < nt; ++t) {
        const std::vector<Candidate>& cands = plan.targets[t].candidates;
        for (std::size_t k = 0; k < cands.size(); ++k) {
            all_off[t * max_m + k] = static_cast<std::ptrdiff_t>(cands[k].dy) * f.stride + cands[k].dx;
            reach_y = std::max(reach_y, std::abs(cands[k].dy));
        }
    }
    for (std::size_t k = 0; k < max_m; ++k) all_idx[k] = static_cast<std::uint8_t>(k);
    for (int y = y_begin; y < y_end; ++y) {
        const std::size_t row = static_cast<std::size_t>(y) * wu;
        const std::ptrdiff_t prow = static_cast<std::ptrdiff_t>(y) * f.stride;
        const std::uint8_t* valid_row = &g.valid.data[row];
        // Target label of every valid pixel of the row, per target (constant over a run of one lens);
        // invalid pixels are never active, so their lanes keep whatever they hold.
        for (std::int32_t i = f.row_first_run[static_cast<std::size_t>(y)]; i < f.row_first_run[static_cast<std::size_t>(y) + 1]; ++i) {
            const FastData::Run run = f.runs[static_cast<std::size_t>(i)];
            const std::uint8_t* labels = &f.target_label[static_cast<std::size_t>(run.lens) * nt];
            for (std::size_t t = 0; t < nt; ++t) {
                // Whole 64-byte stores (no memset call per run): what spills past x1 is overwritten by the
                // next run, or lands in invalid lanes or lanes >= width, which are never active.
                std::uint8_t* dst = &runlab[t * rs];
                std::uint8_t block[kLanes];
                std::memset(block, labels[t], sizeof block);
                for (int x = run.x0; x < run.x1; x += kLanes) std::memcpy(dst + x, block, sizeof block);
            }
        }
        row_lanes(valid_row, valid.data(), mprev.data(), scost.data(), starget.data(), scand.data(), ngroups.data(), visited.data(),
                  present.data(), compared.data(), wu);
        const std::uint8_t* r0 = f.c0 + prow;
        const std::uint8_t* r1 = f.c1 + prow;
        const std::uint8_t* r2 = f.c2 + prow;
        for (int grp = 0; grp < groups; ++grp) {
            const int t_begin = plan.group_first_target[static_cast<std::size_t>(grp)];
            const int t_end = plan.group_first_target[static_cast<std::size_t>(grp) + 1];
            const std::uint8_t n_targets = static_cast<std::uint8_t>(t_end - t_begin);
            const std::uint8_t all = always[static_cast<std::size_t>(grp)];
            group_lanes(valid.data(), mprev.data(), act.data(), mnow.data(), ngroups.data(), visited.data(), wu, all, n_targets);
            int xa = 0;
            while (xa < w && !act[static_cast<std::size_t>(xa)]) ++xa;
            if (xa == w) break;
            int xb = w;
            while (!act[static_cast<std::size_t>(xb - 1)]) --xb;
            // Whole blocks: lanes outside the active range get no target label, so nothing of them counts.
            xa = xa / kLanes * kLanes;
            xb = std::min(f.lanes, xa + (xb - xa + kLanes - 1) / kLanes * kLanes);
            for (int t = t_begin; t < t_end; ++t) {
                const std::uint8_t* rl = &runlab[static_cast<std::size_t>(t) * rs];
                // Candidates whose shifted row lies in the image (the padded columns carry no label, so
                // shifted pixels beyond the row ends never count): all of them away from the top and bottom.
                const std::vector<Candidate>& cands = plan.targets[static_cast<std::size_t>(t)].candidates;
                const std::ptrdiff_t* off = &all_off[static_cast<std::size_t>(t) * max_m];
                const std::uint8_t* ks = all_idx.data();
                int n_k = static_cast<int>(cands.size());
                if (y < reach_y || y >= h - reach_y) {
                    n_k = 0;
                    for (std::size_t k = 0; k < cands.size(); ++k) {
                        const int yy = y + cands[k].dy;
                        if (yy < 0 || yy >= h) continue;
                        k_off[static_cast<std::size_t>(n_k)] = off[k];
                        k_idx[static_cast<std::size_t>(n_k++)] = static_cast<std::uint8_t>(k);
                    }
                    off = k_off.data();
                    ks = k_idx.data();
                }
#if PLENSIM_BM_AVX512
                if (packed) {
                    const TargetFold fs{act.data(), rl, present.data(), tk.data(), best.data(), cnt.data(), block_any.data(), mnow.data(),
                                        scost.data(), starget.data(), scand.data(), compared.data(), static_cast<std::uint8_t>(t), thr};
                    search_target_vbmi(r0, plane, f.c0 + prow, off, ks, n_k, tables, xa, xb, fs);
                    continue;
                }
#endif
                // Spans of whole blocks that hold a pixel searching this target; the others are skipped.
                int n_spans = 0;
                for (int b0 = xa; b0 < xb; b0 += kLanes) {
                    const std::size_t bu = static_cast<std::size_t>(b0);
                    if (!target_lanes(act.data() + bu, rl + bu, present.data() + bu, tk.data() + bu, best.data() + bu, cnt.data() + bu))
                        continue;
                    if (n_spans > 0 && spans[static_cast<std::size_t>(n_spans - 1)][1] == b0) spans[static_cast<std::size_t>(n_spans - 1)][1] = b0 + kLanes;
                    else spans[static_cast<std::size_t>(n_spans++)] = {b0, b0 + kLanes};
                }
                if (n_spans == 0) continue;
                const std::uint8_t* q0 = f.c0 + prow;
                const std::uint8_t* q1 = f.c1 + prow;
                const std::uint8_t* q2 = f.c2 + prow;
                const std::uint8_t* ql = f.lab + prow;
                for (int sp = 0; sp < n_spans; ++sp) {
                    const int lo = spans[static_cast<std::size_t>(sp)][0], hi = spans[static_cast<std::size_t>(sp)][1];
                    if (packed) {
                        // Eight candidates per pass, the rest (1-7) in one more pass.
                        for (int j = 0; j < n_k; j += 8) {
                            const std::size_t ju = static_cast<std::size_t>(j);
                            compare_row_upto8(std::min(8, n_k - j), r0 + lo, r1 + lo, r2 + lo, q0 + lo, q1 + lo, q2 + lo, ql + lo,
                                              off + ju, ks + ju, tk.data() + lo, best.data() + lo, cnt.data() + lo, hi - lo, thr1);
                        }
                        continue;
                    }
                    for (int j = 0; j < n_k; ++j) {
                        const std::ptrdiff_t o = off[j] + lo;
                        compare_row_wide(r0 + lo, r1 + lo, r2 + lo, q0 + o, q1 + o, q2 + o, ql + o, tk.data() + lo, best.data() + lo,
                                         best_k.data() + lo, cnt.data() + lo, hi - lo, ks[j]);
                    }
                }
                // Only the spans: elsewhere no lane searches this target (best 255, count 0: nothing to fold).
                for (int sp = 0; sp < n_spans; ++sp) {
                    const std::size_t lo = static_cast<std::size_t>(spans[static_cast<std::size_t>(sp)][0]);
                    const int n = spans[static_cast<std::size_t>(sp)][1] - spans[static_cast<std::size_t>(sp)][0];
                    if (packed)
                        fold_target(best.data() + lo, cnt.data() + lo, mnow.data() + lo, scost.data() + lo, starget.data() + lo,
                                    scand.data() + lo, compared.data() + lo, n, static_cast<std::uint8_t>(t), thr);
                    else
                        fold_target_wide(best.data() + lo, best_k.data() + lo, cnt.data() + lo, mnow.data() + lo, scost.data() + lo,
                                         starget.data() + lo, scand.data() + lo, compared.data() + lo, n, static_cast<std::uint8_t>(t),
                                         thr);
                }
            }
            std::memcpy(mprev.data(), mnow.data(), wu);
        }
        BestMatch* bm = &out.matches.data[out.matches.index(0, y)];
        PixelWork* work = &out.work.data[out.work.index(0, y)];
        std::size_t x = 0;
#if PLENSIM_BM_AVX512
        if (vector_output) x = write_results_vbmi(valid.data(), starget.data(), scand.data(), scost.data(), visited.data(), present.data(),
                                                  compared.data(), ngroups.data(), bm, work, wu, groups);
#endif
        for (; x < wu; ++x) {
            if (!valid[x]) {
                bm[x] = BestMatch{};
                work[x] = PixelWork{};
                continue;
            }
            BestMatch& b = bm[x];
            b.target = starget[x] == 255 ? std::int16_t{-1} : static_cast<std::int16_t>(starget[x]);
            b.candidate = scand[x] == 255 ? std::int16_t{-1} : static_cast<std::int16_t>(scand[x]);
            b.cost = scost[x];
            PixelWork& pw = work[x];
            pw.targets_visited = visited[x];
            pw.targets_present = present[x];
            pw.candidates_compared = compared[x];
            pw.groups_visited = ngroups[x];
            pw.stop = ngroups[x] < groups ? StopReason::no_match_at_shorter : StopReason::all_targets_searched;
        }
    }
}

}  // namespace

namespace {

// Rows [y_begin, y_end) split over `threads` threads (the calling one when 1). Rows are
// independent, so any split gives bit-identical results.
template <typename RowRange>
void over_row_ranges(int threads, int y_begin, int y_end, const RowRange& rows_fn) {
    if (threads == 1) {
        rows_fn(y_begin, y_end);
        return;
    }
    const int rows = y_end - y_begin;
    std::vector<std::thread> pool;
    for (int i = 0; i < threads; ++i)
        pool.emplace_back(rows_fn, y_begin + rows * i / threads, y_begin + rows * (i + 1) / threads);
    for (std::thread& t : pool) t.join();
}

template <typename Code>
void search_all(const Plane<CensusCode>& census, const MlaGeometry& geometry, const SearchPlan& plan,
                const AlgorithmParams& params, int y_begin, int y_end, BestMatchResult& out) {
    const int threads = std::clamp(params.threads, 1, std::max(1, y_end - y_begin));
    if constexpr (sizeof(Code) == 4) {
        const FastData fast = make_fast_data(census, geometry, plan, params);
        if (fast.usable) {
            over_row_ranges(threads, y_begin, y_end,
                            [&](int y0, int y1) { search_rows_fast(fast, geometry, plan, params, y0, y1, out); });
            return;
        }
    }
    const SearchData<Code> data(census, geometry, plan);
    over_row_ranges(threads, y_begin, y_end, [&](int y0, int y1) { search_rows(data, geometry, plan, params, y0, y1, out); });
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

namespace {

template <typename T>
Plane<T> transposed_plane(const Plane<T>& in) {
    Plane<T> out(in.height, in.width);
    for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x) out.data[out.index(y, x)] = in.data[in.index(x, y)];
    return out;
}

// The frame mirrored at its main diagonal: pixel (x, y) becomes (y, x); the lattice bookkeeping
// (coordinates, lookup) stays, so the targets of a lens are the same lenses.
MlaGeometry transposed_geometry(const MlaGeometry& g) {
    MlaGeometry t = g;
    std::swap(t.width, t.height);
    for (MicroLens& l : t.lenses) std::swap(l.centre_px.x, l.centre_px.y);
    t.lens_of_pixel = transposed_plane(g.lens_of_pixel);
    t.valid = transposed_plane(g.valid);
    return t;
}

SearchPlan transposed_plan(const SearchPlan& plan) {
    SearchPlan t = plan;
    for (TargetPlan& tp : t.targets)
        for (Candidate& k : tp.candidates) std::swap(k.dx, k.dy);
    return t;
}

}  // namespace

struct SliceSearch::Impl {
    const SliceAxis axis;
    const MlaGeometry* geometry;   // the geometry searched: the frame's, or its transpose (owned below)
    const SearchPlan* plan;
    const AlgorithmParams params;
    MlaGeometry transposed_geometry_storage;
    SearchPlan transposed_plan_storage;
    std::vector<std::uint32_t> store;   // the byte planes, owned (not the per-thread scratch)
    FastData fast;
    BestMatchResult slice_out;          // column-major: results in the transposed frame
    Impl(const MlaGeometry& g, const SearchPlan& p, const AlgorithmParams& a, SliceAxis ax) : axis(ax), params(a) {
        if (axis == SliceAxis::columns) {
            transposed_geometry_storage = transposed_geometry(g);
            transposed_plan_storage = transposed_plan(p);
            geometry = &transposed_geometry_storage;
            plan = &transposed_plan_storage;
            slice_out = {Plane<BestMatch>(g.height, g.width), Plane<PixelWork>(g.height, g.width)};
        } else {
            geometry = &g;
            plan = &p;
        }
        fast = make_fast_geometry(*geometry, *plan, params, store);
    }
};

SliceSearch::SliceSearch(const MlaGeometry& geometry, const SearchPlan& plan, const AlgorithmParams& params, SliceAxis axis)
    : impl_(std::make_unique<Impl>(geometry, plan, params, axis)) {}

SliceSearch::~SliceSearch() = default;

bool SliceSearch::usable() const { return impl_->fast.usable; }

int SliceSearch::reach_slices() const {
    int reach = 0;   // along the searched rows' y axis (the frame's x for columns)
    for (const TargetPlan& tp : impl_->plan->targets)
        for (const Candidate& k : tp.candidates) reach = std::max(reach, std::abs(k.dy));
    return reach;
}

void SliceSearch::set_slice(int s, const CensusCode* codes) { fill_code_rows(impl_->fast, codes, s, s + 1); }

void SliceSearch::search_slices(int s_begin, int s_end, BestMatchResult& out, int threads) {
    Impl& m = *impl_;
    const int n_threads = std::clamp(threads, 1, std::max(1, s_end - s_begin));
    BestMatchResult& searched = m.axis == SliceAxis::rows ? out : m.slice_out;
    over_row_ranges(n_threads, s_begin, s_end,
                    [&](int s0, int s1) { search_rows_fast(m.fast, *m.geometry, *m.plan, m.params, s0, s1, searched); });
    if (m.axis == SliceAxis::rows) return;
    for (int s = s_begin; s < s_end; ++s)   // row s of the transpose is column s of the frame
        for (int i = 0; i < m.geometry->width; ++i) {
            out.matches.data[out.matches.index(s, i)] = m.slice_out.matches.data[m.slice_out.matches.index(i, s)];
            out.work.data[out.work.index(s, i)] = m.slice_out.work.data[m.slice_out.work.index(i, s)];
        }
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
