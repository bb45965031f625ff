#pragma once
// Dataflow channel between two Plen-Module stages at the granularity of slices (image rows or
// columns): the producer publishes how many slices are complete, the consumer how many it has
// released. A bounded channel (HLS FIFO/PIPO depth, or a line buffer's capacity) blocks the
// producer while it is full. Both sides wait on SystemC events, so the stall and idle times of
// the stages arise from each other's progress.
#include <cstdint>
#include <string>

#include <systemc>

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
    void publish(int slices_complete) {
        produced_ = slices_complete;
        changed_.notify(sc_core::SC_ZERO_TIME);
        trace_occupancy();
    }
    // Optional VCD signal of the occupancy (nullptr: off, free).
    void trace_into(sc_core::sc_signal<int, sc_core::SC_MANY_WRITERS>* signal) { occupancy_signal_ = signal; }
    // Consumer: blocks until the first `count` slices are complete.
    void wait_for(int count) {
        while (produced_ < count) sc_core::wait(changed_);
    }
    void release(int slices_released) {
        if (slices_released > released_) {
            released_ = slices_released;
            changed_.notify(sc_core::SC_ZERO_TIME);
            trace_occupancy();
        }
    }

private:
    void trace_occupancy() {
        if (occupancy_signal_) occupancy_signal_->write(occupancy());
    }
    sc_core::sc_signal<int, sc_core::SC_MANY_WRITERS>* occupancy_signal_ = nullptr;   // producer and consumer write it
    std::string name_;
    int capacity_;
    int produced_ = 0;
    int released_ = 0;
    sc_core::sc_event changed_;
};

}  // namespace plensim::plen
