#include "model/plen/census_stage.h"

#include <algorithm>

#include "kernels/census.h"

namespace plensim::plen {

std::vector<byte_run> frame_slice_runs(const frame_context& f, int slice, std::uint64_t base, unsigned element_bytes) {
    const std::uint64_t w = static_cast<std::uint64_t>(f.width), h = static_cast<std::uint64_t>(f.height);
    const std::uint64_t e = element_bytes, s = static_cast<std::uint64_t>(slice);
    std::vector<byte_run> runs;
    if (f.design.memory.image_layout == ImageLayout::row_major) {
        if (f.row_major()) runs.push_back({base + s * w * e, w * e});   // one contiguous row
        else
            for (std::uint64_t y = 0; y < h; ++y) runs.push_back({base + (y * w + s) * e, e});   // a strided column
        return runs;
    }
    // Column blocks (Fig. 15b): stripes of B columns, each stored contiguously row by row.
    const std::uint64_t b = static_cast<std::uint64_t>(f.design.memory.block_columns);
    const std::uint64_t stripe = s / b, x0 = stripe * b, cols = std::min(b, w - x0);
    if (f.row_major()) {
        for (std::uint64_t c0 = 0; c0 < w; c0 += b)
            runs.push_back({base + ((c0 / b) * h * b + s * std::min(b, w - c0)) * e, std::min(b, w - c0) * e});
    } else if (s == x0) {
        runs.push_back({base + stripe * h * b * e, h * cols * e});
    }
    return runs;
}

std::size_t frame_pixel_at_element(const frame_context& f, std::uint64_t element) {
    return frame_element_cursor(f, element).pixel();
}

bool depth_map_by_slices(const frame_context& f) {
    return f.design.memory.image_layout == ImageLayout::column_blocks && !f.row_major();
}

std::size_t depth_pixel_at_element(const frame_context& f, std::uint64_t element) {
    if (!depth_map_by_slices(f)) return frame_pixel_at_element(f, element);
    const auto length = static_cast<std::uint64_t>(f.slice_length());
    return f.pixel_of(static_cast<int>(element / length), static_cast<int>(element % length));
}

frame_element_cursor::frame_element_cursor(const frame_context& f, std::uint64_t first)
    : blocks_(f.design.memory.image_layout != ImageLayout::row_major), width_(static_cast<std::size_t>(f.width)),
      height_(static_cast<std::size_t>(f.height)),
      block_(blocks_ ? static_cast<std::size_t>(f.design.memory.block_columns) : 1) {
    if (!blocks_) {
        width_ = 1;
        row_ = static_cast<std::size_t>(first);
        return;
    }
    const std::uint64_t stripe = first / (height_ * block_), in = first % (height_ * block_);
    x0_ = static_cast<std::size_t>(stripe) * block_;
    cols_ = std::min(block_, width_ - x0_);
    row_ = static_cast<std::size_t>(in) / cols_;
    col_ = static_cast<std::size_t>(in) % cols_;
}

census_stage::census_stage(sc_core::sc_module_name name, frame_context& frame, const sc_core::sc_event& start)
    : sc_module(name), busy("busy"), stalled("stalled"), blocked("blocked"), f_(frame), start_(start) {
    SC_HAS_PROCESS(census_stage);
    SC_THREAD(read_image);
    SC_THREAD(transform);
    SC_THREAD(write_codes);
}

void census_stage::read_image() {
    sc_core::wait(start_);
    const std::vector<int>& ports = f_.design.memory.image_hp_ports;
    std::vector<std::uint8_t> buffer;
    for (int s = 0; s < f_.slice_count(); ++s) {
        f_.image_in.wait_for_space(s);   // the line buffer holds window + 1 slices
        const std::vector<byte_run> runs = frame_slice_runs(f_, s, f_.image_addr, 1);
        sc_core::sc_time ready = sc_core::sc_time_stamp();
        std::uint64_t total = 0;
        for (const byte_run& r : runs) total += r.bytes;
        // Section 5.5: the slice is split into segments read in parallel through several HP ports,
        // each a whole number of m_axi beats (a split inside a beat reads that beat twice).
        const auto beat_bytes = static_cast<std::uint64_t>(f_.design.memory.data_width_bytes);
        const std::uint64_t per_port = ((total + ports.size() - 1) / ports.size() + beat_bytes - 1) / beat_bytes * beat_bytes;
        std::size_t port_index = 0;
        std::uint64_t port_bytes = 0;
        buffer.resize(total);
        std::vector<memory_master::segment> segments;   // each port's share, the ports read side by side
        std::uint64_t buffered = 0;                      // the segments' bytes so far, in `buffer`
        for (const byte_run& r : runs) {
            std::uint64_t done = 0;
            while (done < r.bytes) {
                const std::uint64_t chunk = std::min(r.bytes - done, std::max<std::uint64_t>(per_port - port_bytes, 1));
                segments.push_back({ports[port_index], r.addr + done, buffer.data() + buffered, chunk});
                buffered += chunk;
                ++f_.census_stats.transactions;
                f_.census_stats.bytes += chunk;
                done += chunk;
                port_bytes += chunk;
                if (port_bytes >= per_port && port_index + 1 < ports.size()) {
                    ++port_index;
                    port_bytes = 0;
                }
            }
        }
        if (!segments.empty())   // the loader's thread waits for free outstanding reads
            ready = std::max(ready, f_.memory->transfer_parallel(tlm::TLM_READ_COMMAND, segments, sc_core::sc_time_stamp(),
                                                                 memory_master::credit_policy::wait_for_credit));
        for (const memory_master::segment& seg : segments) {
            frame_element_cursor at(f_, seg.addr - f_.image_addr);
            for (std::uint64_t i = 0; i < seg.bytes; ++i, at.next()) f_.image.data[at.pixel()] = seg.data[i];
        }
        // A slice without runs of its own arrived with the first slice of its stripe.
        f_.image_ready[static_cast<std::size_t>(s)] =
            runs.empty() && s > 0 ? f_.image_ready[static_cast<std::size_t>(s - 1)] : ready;
        f_.image_in.publish(s + 1, f_.image_ready[static_cast<std::size_t>(s)]);
    }
}

void census_stage::transform() {
    busy.write(false);
    stalled.write(false);
    blocked.write(false);
    sc_core::wait(start_);
    stage_stats& st = f_.census_stats;
    st.start_time = sc_core::sc_time_stamp();
    const int slices = f_.slice_count(), length = f_.slice_length(), half = f_.window_half;
    const LoopTiming& loop = f_.schedule.census;
    const bool to_ddr = f_.design.best_match.census_storage != CensusStorage::bram;
    const int code_bytes = f_.census_code_bytes();
    std::vector<std::uint8_t> codes(static_cast<std::size_t>(length) * code_bytes);
    std::vector<std::uint8_t> slice_pixels(static_cast<std::size_t>(length));
    std::vector<CensusCode> slice_codes(static_cast<std::size_t>(length));
    int image_seen = 0;   // image slices handed to the census kernel
    sc_core::sc_time image_needed_at = sc_core::SC_ZERO_TIME;
    for (int s = 0; s < slices; ++s) {
        const int need = std::min(slices, s + half + 1);
        sc_core::sc_time t0 = sc_core::sc_time_stamp();
        f_.geometry_out.wait_for(need);
        st.idle_cycles += f_.cycles_since(t0);
        spend_stalled(stalled, st, f_, [&] {
            f_.image_in.wait_for(need);
            for (int j = 0; j < need; ++j) image_needed_at = std::max(image_needed_at, f_.image_ready[static_cast<std::size_t>(j)]);
            wait_until(image_needed_at);
        });
        if (!to_ddr) spend_blocked(blocked, st, f_, [&] { f_.census_out.wait_for_space(s); });

        if (f_.functional) {
            for (int i = 0; i < length; ++i) {
                const std::size_t p = f_.pixel_of(s, i);
                f_.census.data[p] = f_.functional->census.data[p];
            }
        } else {   // = census_at of every pixel of the slice (tests/kernels/test_census.cpp)
            for (; image_seen < need; ++image_seen) {
                for (int i = 0; i < length; ++i) slice_pixels[static_cast<std::size_t>(i)] = f_.image.data[f_.pixel_of(image_seen, i)];
                f_.slice_census->set_image_slice(image_seen, slice_pixels.data());
            }
            f_.slice_census->transform_slice(s, slice_codes.data());
            if (f_.slice_search) f_.slice_search->set_slice(s, slice_codes.data());
            for (int i = 0; i < length; ++i) {
                const std::size_t p = f_.pixel_of(s, i);
                f_.census.data[p] = slice_codes[static_cast<std::size_t>(i)];
                if (f_.search) f_.search->set_code(static_cast<int>(p % static_cast<std::size_t>(f_.width)),
                                                   static_cast<int>(p / static_cast<std::size_t>(f_.width)), f_.census.data[p]);
            }
        }
        // Flattened pipelined loop over the frame: II per pixel, the depth once.
        const std::int64_t cycles = loop.flattened_slice_cycles(length, s == 0, f_.schedule.loop_entry_exit_cycles);
        spend_busy(busy, st, f_.clock, static_cast<std::uint64_t>(cycles), static_cast<std::uint64_t>(length));
        f_.image_in.release(std::max(0, s + 1 - half));

        if (to_ddr) {   // census words of the slice go to DDR, slice-major, little endian
            for (int i = 0; i < length; ++i) {
                const std::size_t p = f_.pixel_of(s, i);
                const int x = static_cast<int>(p % static_cast<std::size_t>(f_.width)), y = static_cast<int>(p / static_cast<std::size_t>(f_.width));
                const std::uint64_t word = f_.census_word_of(x, y);
                for (int b = 0; b < code_bytes; ++b)
                    codes[static_cast<std::size_t>(i) * code_bytes + b] = static_cast<std::uint8_t>(word >> (8 * b));
            }
            // Posted writes: the adapter takes the slice once the previous one is all issued.
            spend_stalled(stalled, st, f_, [&] { to_adapter_.wait_for_space(s); });
            codes_being_written_ = codes;
            to_adapter_.publish(s + 1);
            ++st.transactions;
            st.bytes += codes.size();
        } else {
            f_.census_ready[static_cast<std::size_t>(s)] = sc_core::sc_time_stamp();
            f_.census_out.publish(s + 1, sc_core::sc_time_stamp());
        }
    }
    f_.image_in.release(f_.slice_count());   // the last window's slices, done with as the frame ends
    st.end_time = sc_core::sc_time_stamp();
}

void census_stage::write_codes() {
    if (f_.design.best_match.census_storage == CensusStorage::bram) return;   // no codes go to DDR
    for (int s = 0; s < f_.slice_count(); ++s) {
        to_adapter_.wait_for(s + 1);
        // Each burst waits for a free outstanding write of the adapter (docs/timing-model.md §1).
        const sc_core::sc_time ready =
            f_.memory->transfer(f_.design.memory.output_hp_port, tlm::TLM_WRITE_COMMAND,
                                f_.census_addr + static_cast<std::uint64_t>(s) * codes_being_written_.size(), codes_being_written_.data(),
                                codes_being_written_.size(), sc_core::sc_time_stamp(), memory_master::credit_policy::wait_for_credit);
        f_.census_ready[static_cast<std::size_t>(s)] = ready;
        f_.census_out.publish(s + 1, ready);
        to_adapter_.release(s + 1);
    }
}

}  // namespace plensim::plen
