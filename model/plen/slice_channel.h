#pragma once
// Dataflow channel between two Plen-Module stages at the granularity of slices (image rows or
// columns): the producer publishes how many slices are complete, the consumer how many it has
// released. A bounded channel (HLS FIFO/PIPO depth, or a line buffer's capacity) blocks the
// producer while it is full. Both sides wait on SystemC events, so the stall and idle times of
// the stages arise from each other's progress.
#include <cstdint>
#include <string>

#include <systemc>

#include "model/trace/timeline.h"

namespace plensim::plen {

class slice_channel {
public:
    // capacity_slices <= 0: unbounded (the consumer reads from DDR, not from the channel).
    slice_channel(std::string name, int capacity_slices) : name_(std::move(name)), capacity_(capacity_slices) {}

    void set_capacity(int capacity_slices) { capacity_ = capacity_slices; }
    const std::string& name() const { return name_; }
    int capacity() const { return capacity_; }
    int produced() const { return produced_; }
    int released() const { return released_; }
    int occupancy() const { return produced_ - released_; }

    // Producer: blocks until slice `index` fits, i.e. until fewer than `capacity` slices are held.
    void wait_for_space(int index) {
        while (capacity_ > 0 && index - released_ >= capacity_) sc_core::wait(changed_);
    }
    // The first `slices_complete` slices are booked; their data is in the buffer at `data_at` (a
    // read or write still in flight completes later than the booking), which is when the traced
    // occupancy rises. The consumer waits for the data itself (frame_context's ready times).
    void publish(int slices_complete, const sc_core::sc_time& data_at = sc_core::SC_ZERO_TIME) {   // default: now
        if (occupancy_trace_) occupancy_trace_->add_at(trace_channel_, data_at, slices_complete - produced_);
        produced_ = slices_complete;
        changed_.notify(sc_core::SC_ZERO_TIME);
    }
    // Optional VCD value of the occupancy (nullptr: off, free): channel `channel` of `timeline`.
    void trace_into(trace::timeline* timeline, std::size_t channel) {
        occupancy_trace_ = timeline;
        trace_channel_ = channel;
    }
    // Consumer: blocks until the first `count` slices are complete.
    void wait_for(int count) {
        while (produced_ < count) sc_core::wait(changed_);
    }
    void release(int slices_released) {
        if (slices_released > released_) {
            if (occupancy_trace_) occupancy_trace_->add_at(trace_channel_, sc_core::sc_time_stamp(), released_ - slices_released);
            released_ = slices_released;
            changed_.notify(sc_core::SC_ZERO_TIME);
        }
    }

private:
    trace::timeline* occupancy_trace_ = nullptr;
    std::size_t trace_channel_ = 0;
    std::string name_;
    int capacity_;
    int produced_ = 0;
    int released_ = 0;
    sc_core::sc_event changed_;
};

}  // namespace plensim::plen
