#include "model/plen/frame_context.h"

#include "model/plen/plen_buffers.h"

#include <algorithm>
#include <map>
#include <optional>
#include <tuple>
#include <utility>

namespace plensim::plen {
namespace {

SearchPlan plan_for(const LensLattice& lattice, const Calibration& calibration, const AlgorithmParams& params) {
    // The search plan needs only the pitch and border (Eq. 15) and the lattice directions.
    MlaGeometry g;
    g.diameter_px = calibration.diameter_px;
    g.lens_border_px = calibration.lens_border_px;
    return make_search_plan(lattice, g, params);
}

// Slices before and after the reference slice that the candidates of the plan reach along the scan
// axis, within a frame of `slices` slices (a lens pitch near the frame's size reaches past its edges).
std::pair<int, int> scan_reach(const SearchPlan& plan, bool row_major, int slices) {
    int back = 0, forward = 0;
    for (const TargetPlan& tp : plan.targets)
        for (const Candidate& k : tp.candidates) {
            const int along = row_major ? k.dy : k.dx;
            forward = std::max(forward, along);
            back = std::max(back, -along);
        }
    return {std::min(back, slices - 1), std::min(forward, slices - 1)};
}

// The slices the census buffer must hold at once: a reference slice's reach, and never more than
// the frame has (the whole frame then stays on chip).
int reach_slices(std::pair<int, int> back_forward, int slices) { return std::min(back_forward.first + back_forward.second + 1, slices); }

// The most banks `buffer_partition_*_factor: auto` tries along either dimension: beyond this a
// bank holds a handful of words and the BRAM_18K count only rises (each bank takes whole RAMB18s).
constexpr int kMaxAutoPartitionFactor = 64;

// One banking of the census buffer as `buffer_partition_*_factor: auto` weighs it.
struct BankingChoice {
    bool fits = false;                // every buffer within the budget
    std::int64_t pixel_cycles = 0;    // one pixel searching every target, as the HLS-style estimate
    std::uint64_t bram18k = 0;        // all buffers
    int banks = 0, slices_factor = 1, positions_factor = 1, buffer_slices = 0;
};

// Whether `a` is the better choice: among those that fit, the shortest worst-case pixel, then the
// fewest BRAM_18K, then the fewest banks; when nothing fits, the fewest BRAM_18K (the
// elaboration's fit check then names what is too large).
bool better_banking(const BankingChoice& a, const BankingChoice& b) {
    if (a.fits != b.fits) return a.fits;
    if (!a.fits) return std::tie(a.bram18k, a.pixel_cycles, a.banks) < std::tie(b.bram18k, b.pixel_cycles, b.banks);
    return std::tie(a.pixel_cycles, a.bram18k, a.banks) < std::tie(b.pixel_cycles, b.bram18k, b.banks);
}

// The worst-case pixel of each banking scheduled so far, by (slices factor, positions factor, C0,
// validity LUT in BRAM): C0 with and without its slice beyond the reach often round to the same.
using PixelCyclesCache = std::map<std::tuple<int, int, int, bool>, std::int64_t>;

// `buffer_partition_*_factor: auto` for the design as it stands (its validity LUT placement
// given): every pair of factors (the given one where only one is auto) is scheduled as HLS would
// (derive_schedule) and its census buffer sized (census_buffer_spec); the best by better_banking.
// C0 follows the slices factor when it is `auto` too; a given C0 admits only its divisors.
BankingChoice best_banking(const PlenDesign& d, const OperatorLatencies& ops, const LensLattice& lattice,
                           const SearchPlan& plan, int w, int h, unsigned bram18k_budget, int reach, PixelCyclesCache& scheduled) {
    const BestMatchDesign& bm = d.best_match;
    const int slice_length = d.scan == ScanOrder::row_major ? w : h;
    const auto range = [](bool is_auto, int given, int extent) {
        if (!is_auto) return std::vector<int>{given};
        std::vector<int> f;
        for (int k = 1; k <= std::min(kMaxAutoPartitionFactor, std::max(1, extent)); ++k) f.push_back(k);
        return f;
    };
    const PixelWork worst = every_target_searched(plan.targets.size());
    // Only the census buffer depends on the factors: the other buffers are sized once.
    std::uint64_t other_bram18k = 0;
    for (const BufferSpec& b : buffer_specs(d, lattice, plan.targets.size(), plan.candidates_per_target, w, h, slice_length))
        if (b.name != "census_buffer") other_bram18k += platform::bram18k_of(bram_params_of(b));
    std::optional<BankingChoice> best;
    for (const int fs : range(bm.buffer_partition_slices_factor_auto, bm.buffer_partition_slices_factor,
                              bm.buffer_slices_auto ? reach : bm.buffer_slices)) {
        if (!bm.buffer_slices_auto && bm.buffer_slices % fs != 0) continue;
        for (const int fp : range(bm.buffer_partition_positions_factor_auto, bm.buffer_partition_positions_factor, slice_length)) {
            PlenDesign trial = d;
            trial.best_match.buffer_partition_slices_factor = fs;
            trial.best_match.buffer_partition_positions_factor = fp;
            if (bm.buffer_slices_auto) trial.best_match.buffer_slices = smallest_census_buffer_slices(trial.best_match, reach);
            BankingChoice c;
            c.slices_factor = fs;
            c.positions_factor = fp;
            c.banks = fs * fp;
            c.buffer_slices = trial.best_match.buffer_slices;
            c.bram18k = other_bram18k + platform::bram18k_of(bram_params_of(census_buffer_spec(trial, slice_length)));
            c.fits = bram18k_budget == 0 || c.bram18k <= bram18k_budget;
            // A banking that does not fit loses to one that does, and to one of fewer BRAM_18K when
            // neither fits, whatever its schedule: only the others are scheduled (block banks take
            // the longest to analyse).
            if (best && !c.fits && (best->fits || c.bram18k > best->bram18k)) continue;
            const auto key = std::tuple{fs, fp, c.buffer_slices, trial.best_match.validity_lut_in_bram};
            auto known = scheduled.find(key);
            if (known == scheduled.end())
                known = scheduled.emplace(key, best_match_pixel_cycles(derive_schedule(trial, ops, plan, slice_length), worst)).first;
            c.pixel_cycles = known->second;
            if (!best || better_banking(c, *best)) best = c;
        }
    }
    return *best;
}

void apply_banking(BestMatchDesign& bm, const BankingChoice& c) {
    bm.buffer_partition_slices_factor = c.slices_factor;
    bm.buffer_partition_positions_factor = c.positions_factor;
    if (bm.buffer_slices_auto) bm.buffer_slices = c.buffer_slices;
}

// The design's `auto` choices for a census buffer of at least `reach` slices:
//  * the census buffer's banks (`buffer_partition_*_factor: auto`, best_banking); with the
//    validity LUT `auto` too, the LUT stays in BRAM unless moving it out buys a faster banking
//    or is the only way to fit;
//  * C0 = the smallest multiple of the bank factor that holds `reach` (`buffer_slices: auto`);
//  * the validity LUT in BRAM only when every buffer then fits `bram18k_budget`
//    (`validity_lut_in_bram: auto`; 0 = no budget, keep it).
PlenDesign auto_choices_resolved_for(PlenDesign d, const OperatorLatencies& ops, const LensLattice& lattice,
                                     const SearchPlan& plan, int w, int h, unsigned bram18k_budget, int reach,
                                     PixelCyclesCache& scheduled) {
    BestMatchDesign& bm = d.best_match;
    const bool row_major = d.scan == ScanOrder::row_major;
    // More banks along a slice than it has positions: cyclic or block, every bank past the slice's
    // length holds no word (N mod F banks of one word, the rest empty), which is the slice
    // completely partitioned; the design is read as that, F = the length, and report.json says so.
    const int slice_length = row_major ? w : h;
    if (bm.census_storage == CensusStorage::bram && census_buffer_banked(bm) && !bm.buffer_partition_positions_factor_auto &&
        bm.buffer_partition_positions_factor > slice_length) {
        bm.buffer_partition_positions_factor_given = bm.buffer_partition_positions_factor;
        bm.buffer_partition_positions_factor = slice_length;
    }
    // Unbanked (one bank, or registers) or with the codes off chip, an `auto` factor keeps its
    // default of 1: there is nothing to choose.
    const bool factors_auto = bm.buffer_partition_slices_factor_auto || bm.buffer_partition_positions_factor_auto;
    if (factors_auto && bm.census_storage == CensusStorage::bram && census_buffer_banked(bm)) {
        if (bm.validity_lut_auto) bm.validity_lut_in_bram = true;
        const BankingChoice with_lut = best_banking(d, ops, lattice, plan, w, h, bram18k_budget, reach, scheduled);
        BankingChoice chosen = with_lut;
        if (bm.validity_lut_auto) {
            PlenDesign without = d;
            without.best_match.validity_lut_in_bram = false;
            const BankingChoice no_lut = best_banking(without, ops, lattice, plan, w, h, bram18k_budget, reach, scheduled);
            const bool keep_lut = with_lut.fits && (!no_lut.fits || with_lut.pixel_cycles <= no_lut.pixel_cycles);
            if (!keep_lut) chosen = no_lut;
            bm.validity_lut_in_bram = keep_lut;
            bm.validity_lut_auto = false;   // decided with the banks
        }
        apply_banking(bm, chosen);
    }
    if (bm.buffer_slices_auto) bm.buffer_slices = smallest_census_buffer_slices(bm, reach);
    if (bm.validity_lut_auto) {
        bm.validity_lut_in_bram = true;
        const std::uint64_t with_lut = bram18k_of(buffer_specs(d, lattice, plan.targets.size(), plan.candidates_per_target, w, h, row_major ? w : h));
        bm.validity_lut_in_bram = bram18k_budget == 0 || with_lut <= bram18k_budget;
    }
    return d;
}

// The slices the targets reach along the design's scan axis: the least C0 of its census buffer.
int census_reach_of(const PlenDesign& d, const SearchPlan& plan, int w, int h) {
    const bool row_major = d.scan == ScanOrder::row_major;
    const int slices = row_major ? h : w;
    return reach_slices(scan_reach(plan, row_major, slices), slices);
}

// Whether the design's buffers fit `budget` (0 = no limit): BRAM_18K and, for a completely
// partitioned buffer, flip-flops; and whether a given C0 holds the slices its scan's targets reach.
bool buffers_fit(const PlenDesign& d, const LensLattice& lattice, const SearchPlan& plan, int w, int h, DeviceBudget budget) {
    const BestMatchDesign& bm = d.best_match;
    if (bm.census_storage == CensusStorage::bram && bm.buffer_slices < census_reach_of(d, plan, w, h)) return false;
    const int slice_length = d.scan == ScanOrder::row_major ? w : h;
    const std::vector<BufferSpec> buffers = buffer_specs(d, lattice, plan.targets.size(), plan.candidates_per_target, w, h, slice_length);
    std::uint64_t register_bits = 0;
    for (const BufferSpec& b : buffers) register_bits += platform::register_bits_of(bram_params_of(b));
    return (budget.bram18k == 0 || bram18k_of(buffers) <= budget.bram18k) && (budget.register_bits == 0 || register_bits <= budget.register_bits);
}

// The design's `auto` choices for this camera and frame (auto_choices_resolved_for). With C0
// `auto`, the census buffer gets one slice beyond the targets' reach when that costs nothing but
// memory the device has (`budget`): with C0 = the reach, every slot holds a slice the search still reads,
// so the census stage cannot write the next slice until the search has left the oldest, and the
// two stages alternate instead of overlapping (Fig. 16's ring needs a slot to fill). The slack
// slice is not taken when it would not fit, would move the validity LUT out of BRAM, or would
// lengthen the worst-case pixel (another banking); nor when the reach is the whole frame.
PlenDesign with_auto_choices_resolved(const PlenDesign& d, const OperatorLatencies& ops, const LensLattice& lattice,
                                      const SearchPlan& plan, int w, int h, DeviceBudget budget) {
    const bool row_major = d.scan == ScanOrder::row_major;
    const int slices = row_major ? h : w;
    const int reach = census_reach_of(d, plan, w, h);
    PixelCyclesCache scheduled;
    PlenDesign tight = auto_choices_resolved_for(d, ops, lattice, plan, w, h, budget.bram18k, reach, scheduled);
    if (!d.best_match.buffer_slices_auto || d.best_match.census_storage != CensusStorage::bram || reach >= slices) return tight;
    PlenDesign slack = auto_choices_resolved_for(d, ops, lattice, plan, w, h, budget.bram18k, reach + 1, scheduled);
    const int slice_length = row_major ? w : h;
    const bool fits = buffers_fit(slack, lattice, plan, w, h, budget);
    const PixelWork worst = every_target_searched(plan.targets.size());
    const auto pixel_cycles = [&](const PlenDesign& x) {
        return best_match_pixel_cycles(derive_schedule(x, ops, plan, slice_length), worst);
    };
    const bool same_lut = slack.best_match.validity_lut_in_bram == tight.best_match.validity_lut_in_bram;
    if (fits && same_lut && pixel_cycles(slack) <= pixel_cycles(tight)) return slack;
    return tight;
}

// `scan_order: auto`: the scan the image's layout is stored for first, the column scan for the
// column blocks of Fig. 15b (Section 5.5 scans by columns, Fig. 16), the row scan for an image
// stored row by row (a column of it would be one read a pixel), with the other `auto` choices
// made for it; taken when its buffers fit the device, even with the validity LUT moved out of
// BRAM or a slower banking. A frame too long that way (a tall frame's columns: C0 slices of its
// height) takes the other scan when that one fits; when neither does, the first stays and the
// elaboration's error says what to change.
PlenDesign with_scan_resolved(const PlenDesign& d, const OperatorLatencies& ops, const LensLattice& lattice,
                              const SearchPlan& plan, int w, int h, DeviceBudget budget) {
    if (!d.scan_auto) return with_auto_choices_resolved(d, ops, lattice, plan, w, h, budget);
    const ScanOrder layout_scan = d.memory.image_layout == ImageLayout::column_blocks ? ScanOrder::column_major : ScanOrder::row_major;
    PlenDesign first = d, second = d;
    first.scan = layout_scan;
    second.scan = layout_scan == ScanOrder::column_major ? ScanOrder::row_major : ScanOrder::column_major;
    first = with_auto_choices_resolved(first, ops, lattice, plan, w, h, budget);
    if (buffers_fit(first, lattice, plan, w, h, budget)) return first;
    second = with_auto_choices_resolved(second, ops, lattice, plan, w, h, budget);
    return buffers_fit(second, lattice, plan, w, h, budget) ? second : first;
}

// `buffer_partition_fallback_auto`: the design as resolved, or, when its given banking does not
// fit the device on this frame (a large camera's slices: docs/plen-module.md "Large frames"), the
// design banked as `auto` would bank it, when that fits. When nothing fits, the design's own
// banking stays, and the elaboration's error says what is too large for it.
PlenDesign with_banking_resolved(const PlenDesign& d, const OperatorLatencies& ops, const LensLattice& lattice,
                                 const SearchPlan& plan, int w, int h, DeviceBudget budget) {
    PlenDesign resolved = with_scan_resolved(d, ops, lattice, plan, w, h, budget);
    const BestMatchDesign& bm = d.best_match;
    const bool both_auto = bm.buffer_partition_slices_factor_auto && bm.buffer_partition_positions_factor_auto;
    if (!bm.buffer_partition_fallback_auto || both_auto || bm.census_storage != CensusStorage::bram || !census_buffer_banked(bm) ||
        buffers_fit(resolved, lattice, plan, w, h, budget))
        return resolved;
    PlenDesign banked = d;
    banked.best_match.buffer_partition_slices_factor_auto = banked.best_match.buffer_partition_positions_factor_auto = true;
    banked = with_scan_resolved(banked, ops, lattice, plan, w, h, budget);
    if (!buffers_fit(banked, lattice, plan, w, h, budget)) return resolved;
    banked.best_match.buffer_partition_fell_back = true;
    banked.best_match.buffer_partition_given_factors = {bm.buffer_partition_slices_factor, bm.buffer_partition_positions_factor};
    return banked;
}

}  // namespace

frame_context::frame_context(const PlenDesign& d, const OperatorLatencies& o, const Calibration& c, int w, int h,
                             DeviceBudget budget)
    : ops(o), calibration(c), width(w), height(h), lattice(c, w, h), plan(plan_for(lattice, c, d.algorithm)),
      design(with_banking_resolved(d, o, lattice, plan, w, h, budget)),
      clock(sc_core::sc_time(1.0 / d.clock_mhz, sc_core::SC_US)),
      schedule(derive_schedule(design, o, plan, design.scan == ScanOrder::row_major ? w : h)), image(w, h, 0), census(w, h, 0),
      matches{Plane<BestMatch>(w, h), Plane<PixelWork>(w, h)}, depth(w, h, 0.0f) {
    std::tie(census_reach_back, census_reach_forward) = scan_reach(plan, row_major(), slice_count());
    window_half = d.algorithm.census_window / 2;
    image_ready.assign(static_cast<std::size_t>(slice_count()), sc_core::SC_ZERO_TIME);
    census_ready.assign(static_cast<std::size_t>(slice_count()), sc_core::SC_ZERO_TIME);
}

int frame_context::census_reach_slices() const { return reach_slices({census_reach_back, census_reach_forward}, slice_count()); }

std::uint64_t frame_context::census_word_of(int x, int y) const {
    return census_word(census.at(x, y), pixel_label(geometry, x, y), design.algorithm.census_window);
}

void frame_context::verify_census_readback(std::uint64_t addr, const std::uint8_t* data, std::uint64_t bytes) {
    const auto word_bytes = static_cast<std::uint64_t>(census_code_bytes());
    const std::uint64_t words_in_scratch = static_cast<std::uint64_t>(slice_count()) * static_cast<std::uint64_t>(slice_length());
    // A read that starts inside a word, or ends inside one, holds no word where it lies: it counts
    // as many differing words as it has bytes for, as does every word outside the scratch.
    const bool aligned = addr >= census_addr && (addr - census_addr) % word_bytes == 0 && bytes % word_bytes == 0;
    const std::uint64_t words = (bytes + word_bytes - 1) / word_bytes;
    for (std::uint64_t w = 0; w < words; ++w) {
        ++census_readback.words_checked;
        const std::uint64_t index = aligned ? (addr - census_addr) / word_bytes + w : words_in_scratch;
        if (index >= words_in_scratch) {
            ++census_readback.words_differing;
            continue;
        }
        const auto slice = static_cast<int>(index / static_cast<std::uint64_t>(slice_length()));
        const auto position = static_cast<int>(index % static_cast<std::uint64_t>(slice_length()));
        const std::size_t p = pixel_of(slice, position);
        std::uint64_t word = 0;   // little endian, as written
        for (std::uint64_t b = 0; b < word_bytes; ++b) word |= static_cast<std::uint64_t>(data[w * word_bytes + b]) << (8 * b);
        if (word != census_word_of(static_cast<int>(p % static_cast<std::size_t>(width)), static_cast<int>(p / static_cast<std::size_t>(width))))
            ++census_readback.words_differing;
    }
}

}  // namespace plensim::plen
