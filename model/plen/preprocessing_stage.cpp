#include "model/plen/preprocessing_stage.h"

#include "model/platform/bram_array.h"

namespace plensim::plen {

preprocessing_stage::preprocessing_stage(sc_core::sc_module_name name, frame_context& frame,
                                         const sc_core::sc_event& start)
    : sc_module(name), busy("busy"), f_(frame), start_(start) {
    SC_HAS_PROCESS(preprocessing_stage);
    SC_THREAD(run);
}

void preprocessing_stage::run() {
    busy.write(false);
    sc_core::wait(start_);
    stage_stats& st = f_.preprocessing_stats;
    st.start_time = sc_core::sc_time_stamp();
    f_.geometry = compute_mla_geometry(f_.lattice, f_.calibration, f_.width, f_.height);
    if (f_.validity_lut)   // BS2pp writes the validity lookup table (Section 5.5); its timing is the loop below
        for (std::size_t p = 0; p < f_.geometry.valid.data.size(); ++p) f_.validity_lut->poke(p, pixel_class(f_.geometry, p));
    if (!f_.functional) {
        f_.slice_census = std::make_unique<SliceCensus>(f_.geometry, CensusShape::of(f_.design.algorithm), f_.slice_axis());
        if (f_.design.best_match.census_storage != CensusStorage::lens_buffer) {   // lens by lens: per pixel
            f_.slice_search = std::make_unique<SliceSearch>(f_.geometry, f_.plan, f_.design.algorithm,
                                                            f_.slice_axis());
            if (!f_.slice_search->usable()) f_.slice_search.reset();
        }
        if (!f_.slice_search) f_.search = std::make_unique<IncrementalSearch>(f_.geometry, f_.plan, f_.design.algorithm);
    }

    busy.write(true);
    // BS1pp: one iteration per lens of the grid.
    const std::int64_t lens_cycles = f_.schedule.lens_loop.latency(static_cast<std::int64_t>(f_.geometry.lenses.size()));
    sc_core::wait(f_.clock * static_cast<double>(lens_cycles));
    st.busy_cycles += static_cast<std::uint64_t>(lens_cycles);
    st.iterations += f_.geometry.lenses.size();

    // BS2pp: one pixel per iteration, flattened over the frame: the pipeline fills once.
    const LoopTiming& loop = f_.schedule.pixel_classify;
    const int slices = f_.slice_count();
    const std::int64_t length = f_.slice_length();
    for (int s = 0; s < slices; ++s) {
        const std::int64_t cycles = loop.flattened_slice_cycles(length, s == 0, f_.schedule.loop_entry_exit_cycles);
        sc_core::wait(f_.clock * static_cast<double>(cycles));
        st.busy_cycles += static_cast<std::uint64_t>(cycles);
        st.iterations += static_cast<std::uint64_t>(length);
        f_.geometry_out.publish(s + 1);
    }
    busy.write(false);
    st.end_time = sc_core::sc_time_stamp();
}

}  // namespace plensim::plen
