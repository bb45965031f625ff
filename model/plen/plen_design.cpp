#include "model/plen/plen_design.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "kernels/census.h"
#include "kernels/errors.h"
#include "model/config/config.h"
#include "model/hls/hls_config.h"
#include "model/platform/platform_config.h"
#include "model/platform/pl_clock.h"

namespace plensim::plen {
namespace {

using config::at_least;
using config::between;
using config::Config;

PartitionType partition(const Config& c, const std::string& key, PartitionType fallback) {
    return c.get_enum_or<PartitionType>(key, fallback,
                                        {{"none", PartitionType::none},
                                         {"block", PartitionType::block},
                                         {"cyclic", PartitionType::cyclic},
                                         {"complete", PartitionType::complete}});
}

// `key: auto` (true), or the value `read` gives (false); a value that is neither names both
// alternatives ("expected <what> or 'auto'").
template <class Read>
bool auto_or(const Config& c, const std::string& key, const std::string& what, Read read) {
    if (!c.has(key)) {
        read();   // the default
        return false;
    }
    std::optional<std::string> text;   // empty for a list or mapping
    try {
        text = c.get_or(key, "");
    } catch (const InputError&) {
    }
    if (text == "auto") return true;
    const std::string given = text ? "'" + *text + "'" : std::string("a list, a mapping or nothing");
    try {
        read();
    } catch (const InputError& e) {
        // A number with a leading zero keeps the reader's own reason (YAML would read it as octal).
        if (std::string_view(e.what()).find("octal") != std::string_view::npos) throw;
        c.fail_key(key, "expected " + what + " or 'auto', got " + given);
    }
    return false;
}

enum class Unrolling { modelled, not_modelled };

LoopSchedule loop(const Config& c, const std::string& section, LoopSchedule d, Unrolling unrolling = Unrolling::modelled) {
    d.pipelined = c.get_or<bool>(section + ".pipelined", d.pipelined);
    // Absent: HLS derives the II. Given: a pipeline II of at least 1 cycle.
    if (c.has(section + ".target_ii")) d.target_ii = c.get<int>(section + ".target_ii", between(1, 4096));
    d.unroll_factor = c.get_or<int>(section + ".unroll_factor", d.unroll_factor, between(1, 4096));
    // The frame-wide loops stream one pixel (lens) per iteration through their stage; an unroll
    // factor there would be read and have no effect, so it is refused rather than ignored.
    if (unrolling == Unrolling::not_modelled && d.unroll_factor != 1)
        c.fail_key(section + ".unroll_factor", "only the best-match loops (target_loop, candidate_loop) are unrolled in "
                                "this model; this loop streams one element per iteration (set its target_ii instead), got '" +
                                std::to_string(d.unroll_factor) + "'");
    return d;
}

// How near the user a value was set: 2 on the command line (a --set, a sweep's point), 1 in the
// design file itself, 0 in a file it includes. An error between two values names the nearer one.
int origin_nearness(const Config& c, const config::Origin& o) {
    return o.file == config::kCommandLineOrigin ? 2 : o.file == c.design_file() ? 1 : 0;
}

// The keys `d` sets that its other choices leave unscheduled (PlenDesign::notes): only those the
// design itself sets (set_by_the_design_itself).
std::vector<std::string> keys_without_effect(const Config& c, const PlenDesign& d) {
    std::vector<std::string> notes;
    auto note = [&](const std::string& key, const std::string& why) {
        if (!set_by_the_design_itself(c, key)) return;
        notes.push_back(c.declared_origin(key).to_string() + ": key '" + key + "' has no effect: " + why);
    };
    const std::string s = "plen_module", bm = s + ".best_match";
    const std::pair<std::string, const LoopSchedule*> loops[] = {
        {s + ".preprocessing.lens_loop", &d.preprocessing.lens_loop}, {s + ".preprocessing.pixel_loop", &d.preprocessing.pixel_loop},
        {s + ".census.pixel_loop", &d.census.pixel_loop},             {bm + ".target_loop", &d.best_match.target_loop},
        {bm + ".candidate_loop", &d.best_match.candidate_loop},       {s + ".depth.pixel_loop", &d.depth.pixel_loop}};
    const bool candidates_unrolled = d.best_match.target_loop.pipelined;   // HLS unrolls the loops of a pipelined loop
    for (const auto& [section, loop] : loops) {
        if (candidates_unrolled && section == bm + ".candidate_loop") {
            const std::string why = "HLS fully unrolls the candidate loop inside the pipelined target loop (" + bm +
                                    ".target_loop.pipelined: true)";
            if (loop->pipelined) note(section + ".pipelined", why);
            note(section + ".target_ii", why);
            if (loop->unroll_factor != 1) note(section + ".unroll_factor", why);
        } else if (!loop->pipelined) {
            note(section + ".target_ii", "the loop is not pipelined (" + section + ".pipelined: false)");
        }
    }
    // The early-termination flag's timing matters where targets overlap in a pipelined target
    // loop; a rolled loop runs one target after the other. The candidate trip count is a rolled
    // target loop's: a pipelined one unrolls all M candidates.
    const std::string rolled = "the target loop is not pipelined (" + bm + ".target_loop.pipelined: false)";
    if (!d.best_match.target_loop.pipelined) {
        note(bm + ".early_termination_flag", rolled);
        note(bm + ".early_termination_distance", rolled);
        note(bm + ".in_flight_targets_at_stop", rolled);
    } else {
        // Targets start past a stop only where the flag overlaps them and the loop leaves at the stop.
        if (d.best_match.early_termination_flag == FlagTiming::strict)
            note(bm + ".in_flight_targets_at_stop", "no target starts before the stop is known (" + bm +
                                                        ".early_termination_flag: strict)");
        else if (d.best_match.early_termination == EarlyTermination::predicated)
            note(bm + ".in_flight_targets_at_stop", "the loop does not leave at the stop (" + bm +
                                                        ".early_termination: predicated)");
        note(bm + ".candidate_trip_count", "HLS fully unrolls the candidate loop inside the pipelined target loop (" + bm +
                                               ".target_loop.pipelined: true)");
    }
    // The circular buffer of Fig. 16 holds the codes only with census_storage: bram.
    if (d.best_match.census_storage != CensusStorage::bram)
        for (const char* key : {".buffer_slices", ".buffer_partition", ".buffer_partition_slices_factor", ".buffer_partition_positions_factor",
                                ".buffer_partition_fallback_auto"})
            note(bm + key, "the census codes are not in the circular buffer (" + bm + ".census_storage: " +
                               census_storage_name(d.best_match.census_storage) + ")");
    else if (d.best_match.buffer_partition == PartitionType::none || d.best_match.buffer_partition == PartitionType::complete)
        for (const char* key : {".buffer_partition_slices_factor", ".buffer_partition_positions_factor", ".buffer_partition_fallback_auto"})
            note(bm + key, std::string("the circular buffer is not banked by factors (") + bm + ".buffer_partition: " +
                               partition_type_name(d.best_match.buffer_partition) + ")");
    // Fig. 15b's stripes exist only in the column-block layout; the Q(I.F) format only in fixed point.
    if (d.memory.image_layout != ImageLayout::column_blocks)
        note(s + ".memory.block_columns", std::string("the image is stored row by row (") + s + ".memory.image_layout: " +
                                              image_layout_name(d.memory.image_layout) + ")");
    if (d.algorithm.arithmetic != DepthArithmetic::fixed_point)
        for (const char* key : {".fixed_integer_bits", ".fixed_fraction_bits"})
            note(s + ".algorithm" + key, "the depth is divided in float32 (" + s + ".algorithm.arithmetic: float32)");
    return notes;
}

}  // namespace

// Whether the design file itself or the command line (a sweep's axis) sets `key`, not a file it
// includes: an included file's key is that file's choice (the Table 3 rows carry the knobs of the
// rows before them). A resolved_config.yaml holds every key: its comments say which its design
// set (a key added to it by hand, without one, is the file's own).
bool set_by_the_design_itself(const Config& c, const std::string& key) {
    if (!c.has(key)) return false;
    const config::Origin at = c.declared_origin(key);
    return at.file == c.design_file() || at.file == c.file() || at.file == config::kCommandLineOrigin;
}

const char* partition_type_name(PartitionType p) {
    switch (p) {
        case PartitionType::none: return "none";
        case PartitionType::block: return "block";
        case PartitionType::cyclic: return "cyclic";
        case PartitionType::complete: return "complete";
    }
    return "none";
}

const char* scan_order_name(ScanOrder s) { return s == ScanOrder::column_major ? "column_major" : "row_major"; }

const char* image_layout_name(ImageLayout l) { return l == ImageLayout::column_blocks ? "column_blocks" : "row_major"; }

const char* census_storage_name(CensusStorage s) {
    switch (s) {
        case CensusStorage::ddr: return "ddr";
        case CensusStorage::lens_buffer: return "lens_buffer";
        case CensusStorage::bram: return "bram";
    }
    return "bram";
}

const char* early_termination_name(EarlyTermination e) { return e == EarlyTermination::predicated ? "predicated" : "exit"; }

const char* flag_timing_name(FlagTiming f) { return f == FlagTiming::strict ? "strict" : "overlapped"; }
const char* in_flight_at_stop_name(InFlightAtStop f) { return f == InFlightAtStop::drained ? "drained" : "flushed"; }

const char* candidate_trip_count_name(CandidateTripCount t) {
    return t == CandidateTripCount::fixed ? "fixed" : "target_span";
}

PlenDesign plen_design_from_config(const Config& c) {
    PlenDesign d;
    const std::string s = "plen_module";
    d.name = c.get_or<std::string>(s + ".name", "unnamed design");
    d.paper_section = c.get_or<std::string>(s + ".paper_section", "");
    d.clock_mhz = platform::checked_pl_clock_mhz(c, "clock.pl_clock_mhz");
    d.scan_auto = auto_or(c, s + ".scan_order", "row_major, column_major", [&] {
        d.scan = c.get_enum_or<ScanOrder>(s + ".scan_order", d.scan,
                                          {{"row_major", ScanOrder::row_major}, {"column_major", ScanOrder::column_major}});
    });
    d.worst_case_trip_counts = c.get_or<bool>(s + ".worst_case_trip_counts", d.worst_case_trip_counts);
    d.channel_depth_slices = c.get_or<int>(s + ".channel_depth_slices", d.channel_depth_slices, between(1, 4096));

    d.preprocessing.lens_loop = loop(c, s + ".preprocessing.lens_loop", d.preprocessing.lens_loop, Unrolling::not_modelled);
    d.preprocessing.pixel_loop = loop(c, s + ".preprocessing.pixel_loop", d.preprocessing.pixel_loop, Unrolling::not_modelled);
    d.census.pixel_loop = loop(c, s + ".census.pixel_loop", d.census.pixel_loop, Unrolling::not_modelled);
    // The window's rows: one BRAM each (complete) or all in one (none). The model has no factor for
    // a cyclic or block split of the rows, which HLS would need (UG1399 "array_partition").
    d.census.line_buffer_partition = c.get_enum_or<PartitionType>(
        s + ".census.line_buffer_partition", d.census.line_buffer_partition,
        {{"none", PartitionType::none}, {"complete", PartitionType::complete}});

    const std::string bm = s + ".best_match";
    d.best_match.census_storage = c.get_enum_or<CensusStorage>(bm + ".census_storage", d.best_match.census_storage,
                                                               {{"ddr", CensusStorage::ddr},
                                                                {"lens_buffer", CensusStorage::lens_buffer},
                                                                {"bram", CensusStorage::bram}});
    d.best_match.target_loop = loop(c, bm + ".target_loop", d.best_match.target_loop);
    d.best_match.candidate_loop = loop(c, bm + ".candidate_loop", d.best_match.candidate_loop);
    d.best_match.hamming = c.get_enum_or<hls::AdderStructure>(
        bm + ".hamming", d.best_match.hamming,
        {{"sequential_chain", hls::AdderStructure::sequential_chain}, {"balanced_tree", hls::AdderStructure::balanced_tree}});
    d.best_match.early_termination_distance =
        c.get_or<int>(bm + ".early_termination_distance", d.best_match.early_termination_distance, between(1, 2));
    d.best_match.early_termination = c.get_enum_or<EarlyTermination>(
        bm + ".early_termination", d.best_match.early_termination,
        {{early_termination_name(EarlyTermination::exit), EarlyTermination::exit},
         {early_termination_name(EarlyTermination::predicated), EarlyTermination::predicated}});
    d.best_match.early_termination_flag = c.get_enum_or<FlagTiming>(
        bm + ".early_termination_flag", d.best_match.early_termination_flag,
        {{flag_timing_name(FlagTiming::overlapped), FlagTiming::overlapped},
         {flag_timing_name(FlagTiming::strict), FlagTiming::strict}});
    d.best_match.in_flight_targets_at_stop = c.get_enum_or<InFlightAtStop>(
        bm + ".in_flight_targets_at_stop", d.best_match.in_flight_targets_at_stop,
        {{in_flight_at_stop_name(InFlightAtStop::flushed), InFlightAtStop::flushed},
         {in_flight_at_stop_name(InFlightAtStop::drained), InFlightAtStop::drained}});
    d.best_match.candidate_trip_count = c.get_enum_or<CandidateTripCount>(
        bm + ".candidate_trip_count", d.best_match.candidate_trip_count,
        {{candidate_trip_count_name(CandidateTripCount::target_span), CandidateTripCount::target_span},
         {candidate_trip_count_name(CandidateTripCount::fixed), CandidateTripCount::fixed}});
    // A rolled target loop would skip a predicated-off target in a cycle or two, which the model
    // does not schedule; only the static schedule of a pipelined loop charges it an II.
    if (d.best_match.early_termination == EarlyTermination::predicated && !d.best_match.target_loop.pipelined)
        c.fail_key(bm + ".early_termination", "'predicated' needs a pipelined target loop (" + bm +
                                ".target_loop.pipelined: true)");
    d.best_match.buffer_slices_auto = auto_or(c, bm + ".buffer_slices", "an integer from 1 to 65536", [&] {
        d.best_match.buffer_slices = c.get_or<int>(bm + ".buffer_slices", d.best_match.buffer_slices, between(1, 65536));
    });
    if (c.has(bm + ".buffer_slices")) d.best_match.buffer_slices_origin = c.origin(bm + ".buffer_slices").to_string();
    if (c.has(bm + ".buffer_partition_positions_factor"))
        d.best_match.buffer_partition_positions_factor_origin = c.origin(bm + ".buffer_partition_positions_factor").to_string();
    d.best_match.buffer_partition = partition(c, bm + ".buffer_partition", d.best_match.buffer_partition);
    d.best_match.buffer_partition_slices_factor_auto = auto_or(c, bm + ".buffer_partition_slices_factor", "an integer from 1 to 65536", [&] {
        d.best_match.buffer_partition_slices_factor = c.get_or<int>(
            bm + ".buffer_partition_slices_factor", d.best_match.buffer_partition_slices_factor, between(1, 65536));
    });
    d.best_match.buffer_partition_positions_factor_auto = auto_or(c, bm + ".buffer_partition_positions_factor", "an integer from 1 to 65536", [&] {
        d.best_match.buffer_partition_positions_factor = c.get_or<int>(
            bm + ".buffer_partition_positions_factor", d.best_match.buffer_partition_positions_factor, between(1, 65536));
    });
    d.best_match.buffer_partition_fallback_auto =
        c.get_or<bool>(bm + ".buffer_partition_fallback_auto", d.best_match.buffer_partition_fallback_auto);
    // The fallback gives way only to factors an included file carries (final.yaml's are the
    // paper's): factors the design itself gives (a sweep's axis too) are the user's choice, which
    // a sweep must see fail rather than pass as another banking.
    if (set_by_the_design_itself(c, bm + ".buffer_partition_slices_factor") ||
        set_by_the_design_itself(c, bm + ".buffer_partition_positions_factor"))
        d.best_match.buffer_partition_fallback_auto = false;
    // The circular buffer of Fig. 16 exists only with census_storage: bram; its sizes matter only then.
    // An `auto` slices factor is chosen among the divisors of a given C0.
    if (d.best_match.census_storage == CensusStorage::bram && !d.best_match.buffer_slices_auto &&
        !d.best_match.buffer_partition_slices_factor_auto &&
        d.best_match.buffer_partition != PartitionType::none &&
        d.best_match.buffer_partition != PartitionType::complete && d.best_match.buffer_slices % d.best_match.buffer_partition_slices_factor != 0) {
        const std::string slices_key = bm + ".buffer_slices", factor_key = bm + ".buffer_partition_slices_factor";
        const config::Origin slices_at = c.origin(slices_key), factor_at = c.origin(factor_key);
        // Named at the value the user changed: C0 given on the command line over a factor from a file.
        // So is C0 set in the design file given over a factor it inherits from an included one.
        if (origin_nearness(c, slices_at) > origin_nearness(c, factor_at))
            c.fail_key(slices_key, std::to_string(d.best_match.buffer_slices) +
                             " is not a multiple of buffer_partition_slices_factor = " +
                             std::to_string(d.best_match.buffer_partition_slices_factor) + " (" + factor_at.to_string() + ")");
        c.fail_key(factor_key, std::to_string(d.best_match.buffer_partition_slices_factor) + " does not divide buffer_slices = " +
                         std::to_string(d.best_match.buffer_slices));
    }
    d.best_match.validity_lut_auto = auto_or(c, bm + ".validity_lut_in_bram", "true, false", [&] {
        d.best_match.validity_lut_in_bram = c.get_or<bool>(bm + ".validity_lut_in_bram", d.best_match.validity_lut_in_bram);
    });

    d.depth.pixel_loop = loop(c, s + ".depth.pixel_loop", d.depth.pixel_loop, Unrolling::not_modelled);

    const std::string mem = s + ".memory";
    d.memory.image_hp_ports = c.get_or<std::vector<int>>(mem + ".image_hp_ports", d.memory.image_hp_ports);
    d.memory.output_hp_port = c.get_or<int>(mem + ".output_hp_port", d.memory.output_hp_port, between(0, 3));
    for (int p : d.memory.image_hp_ports)
        if (p < 0 || p > 3)
            c.fail_key(mem + ".image_hp_ports", "HP ports are 0..3, got " + std::to_string(p));
    for (std::size_t i = 0; i < d.memory.image_hp_ports.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (d.memory.image_hp_ports[i] == d.memory.image_hp_ports[j])   // one port listed twice is still one port
                c.fail_key(mem + ".image_hp_ports", "HP" + std::to_string(d.memory.image_hp_ports[i]) + " is listed twice");
    if (d.memory.image_hp_ports.empty())
        c.fail_key(mem + ".image_hp_ports", "at least one port is needed");
    d.memory.image_layout = c.get_enum_or<ImageLayout>(mem + ".image_layout", d.memory.image_layout,
                                                       {{"row_major", ImageLayout::row_major},
                                                        {"column_blocks", ImageLayout::column_blocks}});
    d.memory.block_columns = c.get_or<int>(mem + ".block_columns", d.memory.block_columns, between(1, 65536));
    {   // An AXI beat is a power of two of at least 32 bits (HLS m_axi), and the HP port's PL side
        // carries at most its own width per beat (UG1085; no width converter is modelled between).
        // Read wide, so that any whole number gets the message below.
        long long given = 0;
        try {
            given = c.get_or<long long>(mem + ".data_width_bytes", d.memory.data_width_bytes);
        } catch (const InputError&) {
            given = -1;   // beyond 64 bits, or no integer at all: the message below says what is accepted
        }
        const int width = given >= 4 && given <= 16 ? static_cast<int>(given) : 0;
        d.memory.data_width_bytes = width;
        const int port_width = c.get<int>("hp_port.data_width_bytes");
        if (width < 4 || width > 16 || (width & (width - 1)) != 0)
            c.fail_key(mem + ".data_width_bytes", "expected 4, 8 or 16 (an m_axi data width of 32, 64 or 128 bit), got '" +
                                    c.get<std::string>(mem + ".data_width_bytes") + "'");
        // A port width that is none of 4, 8, 16 is the platform's error (hp_port), not this key's.
        const bool port_width_valid = port_width == 4 || port_width == 8 || port_width == 16;
        if (port_width_valid && width > port_width)
            throw LocatedInputError(c.origin(c.has(mem + ".data_width_bytes") ? mem + ".data_width_bytes" : "hp_port.data_width_bytes")
                                        .to_string() + ": key '" + mem + ".data_width_bytes': " +
                                    std::to_string(width) + " bytes is wider than the HP ports' PL side (hp_port.data_width_bytes " +
                                    std::to_string(port_width) + "); give the m_axi the port's width or less");
    }
    d.memory.max_burst_beats = c.get_or<int>(mem + ".max_burst_beats", d.memory.max_burst_beats, between(1, 256));
    d.memory.max_outstanding = c.get_or<int>(mem + ".max_outstanding", d.memory.max_outstanding, between(1, 64));

    const std::string alg = s + ".algorithm";
    AlgorithmParams& a = d.algorithm;
    a.census_window = c.get_or<int>(alg + ".census_window", a.census_window);   // 3, 5 or 7: checked below
    a.census_neighbourhood = c.get_enum_or<CensusNeighbourhood>(alg + ".census_neighbourhood", a.census_neighbourhood,
                                                                {{census_neighbourhood_name(CensusNeighbourhood::image), CensusNeighbourhood::image},
                                                                 {census_neighbourhood_name(CensusNeighbourhood::micro_image),
                                                                  CensusNeighbourhood::micro_image}});
    a.l_max = c.get_or<double>(alg + ".l_max", a.l_max, between(1.0, 8.0));
    a.always_searched_max_distance =
        c.get_or<double>(alg + ".always_searched_max_distance", a.always_searched_max_distance, between(0.0, 8.0));
    a.match_threshold_bits = c.get_or<int>(alg + ".match_threshold_bits", a.match_threshold_bits, between(0, 48));
    a.use_lens_type_depth_range = c.get_or<bool>(alg + ".use_lens_type_depth_range", a.use_lens_type_depth_range);
    a.arithmetic = c.get_enum_or<DepthArithmetic>(alg + ".arithmetic", a.arithmetic,
                                                  {{"float32", DepthArithmetic::floating_point},
                                                   {"fixed_point", DepthArithmetic::fixed_point}});
    a.fixed_point.integer_bits = c.get_or<int>(alg + ".fixed_integer_bits", a.fixed_point.integer_bits, between(1, 24));
    a.fixed_point.fraction_bits = c.get_or<int>(alg + ".fixed_fraction_bits", a.fixed_point.fraction_bits, between(0, 24));
    // The rules that join keys, reported at the key the user set (a --set override names the command line).
    const auto fail_at = [&](const std::string& key, const std::string& message) {
        const std::string where = c.has(key) ? key : alg;
        throw LocatedInputError(c.origin(where).to_string() + ": key '" + key + "': " + message);
    };
    if (a.census_window != 3 && a.census_window != 5 && a.census_window != 7)
        fail_at(alg + ".census_window", "expected 3, 5 or 7, got " + std::to_string(a.census_window));
    if (a.match_threshold_bits > census_bits(a.census_window))
        fail_at(alg + ".match_threshold_bits", "expected at most the " + std::to_string(census_bits(a.census_window)) +
                                                   " bits of a " + std::to_string(a.census_window) + "x" +
                                                   std::to_string(a.census_window) + " census code, got " +
                                                   std::to_string(a.match_threshold_bits));
    if (a.arithmetic == DepthArithmetic::fixed_point && a.fixed_point.integer_bits + a.fixed_point.fraction_bits > FixedPointFormat::kMaxBits) {
        // Named at the part the user changed: one given on the command line, else in the design
        // file itself, over one an included file gives (the fraction bits on a tie).
        const std::string fraction = alg + ".fixed_fraction_bits", integer = alg + ".fixed_integer_bits";
        const auto nearness = [&](const std::string& k) { return c.has(k) ? origin_nearness(c, c.origin(k)) : -1; };
        fail_at(c.has(fraction) && nearness(fraction) >= nearness(integer) ? fraction : integer,
                "fixed point of at most " + std::to_string(FixedPointFormat::kMaxBits) + " bits in all, got " + std::to_string(a.fixed_point.integer_bits) + " + " +
                    std::to_string(a.fixed_point.fraction_bits));
    }
    try {
        a.validate();
    } catch (const InputError& e) {
        throw LocatedInputError(c.origin(alg).to_string() + ": " + e.what());
    }
    d.notes = keys_without_effect(c, d);
    return d;
}

OperatorLatencies operator_latencies_from_config(const Config& c) {
    // The HLS library's operator latencies at the PL clock: one set for every design (calibrated,
    // docs/calibration-method.md), in configs/platform/hls_operators.yaml.
    OperatorLatencies o;
    const std::string s = "hls_operators.";
    // An operator of more than 1024 cycles is no HLS library core; the bound keeps the schedule's
    // sums far from overflow.
    auto cycles = [&](const char* key) {
        return static_cast<int>(c.get_cycles(s + key, between<std::int64_t>(0, config::Config::kMaxLatencyCycles)));
    };
    // A RAMB18's read: the array itself, plus its optional output register (UG573).
    // The platform's BRAM, as every buffer of the module is built from it.
    const platform::bram_params bram = platform::bram_params_from_config(c);
    o.bram_read_cycles = static_cast<int>(bram.read_latency_cycles);
    o.bram_ports = static_cast<int>(bram.ports);
    const hls::HlsToolDefaults tool = hls::hls_defaults_from_config(c);
    // A pipelined float core keeps its logic delay: at another PL clock it has proportionally more
    // (or fewer) stages, at least one.
    // The reference is a PL clock the cores could have been built for: 1 MHz to clock.pl_clock_max_mhz.
    const double clock_ratio =
        tool.hamming.clock_mhz / c.get_mhz(s + "reference_clock_mhz", config::Range<double>(1.0, c.get_mhz("clock.pl_clock_max_mhz")));
    auto core_cycles = [&](const char* key) {
        const int at_reference = cycles(key);
        return at_reference == 0 ? 0 : std::max(1, static_cast<int>(std::ceil(at_reference * clock_ratio - 1e-9)));
    };
    o.compare_cycles = cycles("compare_cycles");
    o.float_divide_cycles = core_cycles("float_divide_cycles");
    o.fixed_divide_cycles_per_bit = cycles("fixed_divide_per_bit_cycles");
    o.lens_grid_iteration_cycles = core_cycles("lens_grid_iteration_cycles");
    o.pixel_classify_iteration_cycles = core_cycles("pixel_classify_iteration_cycles");
    o.loop_entry_exit_cycles = cycles("loop_entry_exit_cycles");
    auto dsp = [&](const char* key) { return c.get<int>(s + "dsp48e2." + key, between(0, 64)); };
    o.dsp.float_multiply_dsp = dsp("float_multiply");
    o.dsp.float_add_dsp = dsp("float_add");
    o.dsp.float_divide_dsp = dsp("float_divide");
    o.maxi_assumed_latency_cycles = static_cast<int>(tool.maxi_latency_cycles);
    o.s_axilite_access_latency_cycles = static_cast<int>(tool.s_axilite_access_latency_cycles);
    o.hamming = tool.hamming;
    return o;
}

}  // namespace plensim::plen
