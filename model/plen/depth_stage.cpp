#include "model/plen/depth_stage.h"

#include <algorithm>
#include <cstring>

#include "kernels/depth.h"
#include "model/plen/census_stage.h"

namespace plensim::plen {

depth_stage::depth_stage(sc_core::sc_module_name name, frame_context& frame, const sc_core::sc_event& start,
                         std::function<void()> on_frame_done)
    : sc_module(name), busy("busy"), stalled("stalled"), f_(frame), start_(start), on_frame_done_(std::move(on_frame_done)) {
    SC_HAS_PROCESS(depth_stage);
    SC_THREAD(run);
    SC_THREAD(issue_writes);
}

void depth_stage::run() {
    busy.write(false);
    stalled.write(false);
    sc_core::wait(start_);
    stage_stats& st = f_.depth_stats;
    st.start_time = sc_core::sc_time_stamp();
    const int slices = f_.slice_count(), length = f_.slice_length();
    const LoopTiming& loop = f_.schedule.depth;
    for (int s = 0; s < slices; ++s) {
        const sc_core::sc_time t0 = sc_core::sc_time_stamp();
        f_.match_out.wait_for(s + 1);
        st.idle_cycles += f_.cycles_since(t0);
        for (int i = 0; i < length; ++i) {
            const std::size_t p = f_.pixel_of(s, i);
            f_.depth.data[p] = f_.functional ? f_.functional->depth.data[p]
                                             : depth_of_pixel(f_.matches.matches.data[p], p, f_.plan, f_.geometry,
                                                              f_.calibration, f_.design.algorithm);
        }
        // The frame's last stage: its pipeline's fill shows as the drain after the last slice (the
        // last depth leaves depth - II cycles after its iteration started), not at the first slice,
        // where the stage's slack while it waits for matches would hide it.
        const std::int64_t cycles = loop.flattened_slice_cycles(length, s == slices - 1, f_.schedule.loop_entry_exit_cycles);
        spend_busy(busy, st, f_.clock, static_cast<std::uint64_t>(cycles), static_cast<std::uint64_t>(length));
        f_.match_out.release(s + 1);

        // BS1de: the depth map is stored a slice at a time (depth_map_by_slices): a row, a strided
        // column, or under a column scan of column blocks one contiguous column.
        const bool by_slices = depth_map_by_slices(f_);
        const std::vector<byte_run> runs =
            by_slices ? std::vector<byte_run>{{f_.depth_addr + static_cast<std::uint64_t>(s) * length * sizeof(float),
                                               static_cast<std::uint64_t>(length) * sizeof(float)}}
                      : frame_slice_runs(f_, s, f_.depth_addr, sizeof(float));
        std::vector<posted_write> writes;
        for (const byte_run& r : runs) {
            const std::uint64_t first = (r.addr - f_.depth_addr) / sizeof(float);
            posted_write w{r.addr, std::vector<std::uint8_t>(r.bytes)};
            frame_element_cursor at(f_, first);
            for (std::uint64_t k = 0; k < r.bytes / sizeof(float); ++k, at.next()) {
                const std::size_t p = by_slices ? f_.pixel_of(s, static_cast<int>(k)) : at.pixel();
                std::memcpy(&w.bytes[k * sizeof(float)], &f_.depth.data[p], sizeof(float));
            }
            writes.push_back(std::move(w));
            ++st.transactions;
        }
        st.bytes += static_cast<std::uint64_t>(length) * sizeof(float);
        // Posted writes: the adapter takes the slice once the previous one is all issued.
        spend_stalled(stalled, st, f_, [&] { to_adapter_.wait_for_space(s); });
        slice_being_written_ = std::move(writes);
        to_adapter_.publish(s + 1);
    }
    spend_stalled(stalled, st, f_, [&] {   // no early BRESP: done when DDR has the last word
        to_adapter_.wait_for_space(slices);   // every slice issued
        wait_until(writes_done_);
    });
    f_.last_write_done = writes_done_;
    st.end_time = sc_core::sc_time_stamp();
    on_frame_done_();
}

void depth_stage::issue_writes() {
    const int port = f_.design.memory.output_hp_port;
    for (int s = 0; s < f_.slice_count(); ++s) {
        to_adapter_.wait_for(s + 1);
        // Each write waits for a free outstanding write of the adapter (docs/timing-model.md §1).
        for (posted_write& w : slice_being_written_)
            writes_done_ = std::max(writes_done_, f_.memory->transfer(port, tlm::TLM_WRITE_COMMAND, w.addr, w.bytes.data(), w.bytes.size(),
                                                                      sc_core::sc_time_stamp(),
                                                                      memory_master::credit_policy::wait_for_credit));
        to_adapter_.release(s + 1);
    }
}

}  // namespace plensim::plen
