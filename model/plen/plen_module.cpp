#include "model/plen/plen_module.h"

#include <algorithm>
#include <bit>

#include "kernels/errors.h"
#include "model/trace/tx_trace.h"
#include "tlm/axi_extension.h"
#include "tlm/burst_rules.h"
#include "tlm/clock_edge.h"

namespace plensim::plen {

plen_module::plen_module(sc_core::sc_module_name name, const PlenDesign& requested, const OperatorLatencies& ops,
                         const Calibration& calibration, int width, int height, DeviceBudget budget)
    : sc_module(name), interrupt("interrupt"),
      frame_(requested, ops, calibration, width, height, budget), control_("control", plen_control_params{requested.clock_mhz, static_cast<unsigned>(ops.s_axilite_access_latency_cycles)}),
      preprocessing_("preprocessing", frame_, frame_start_), census_("census", frame_, frame_start_),
      best_match_("best_match", frame_, frame_start_),
      depth_("depth_evaluation", frame_, frame_start_, [this] { control_.set_done(); }) {
    const PlenDesign& design = frame_.design;   // with its `auto` choices resolved for this camera
    std::vector<int> ports = design.memory.image_hp_ports;
    ports.push_back(design.memory.output_hp_port);
    for (int p : ports) {
        if (p < 0 || p > 3) throw InputError("plen_module: HP port " + std::to_string(p) + " does not exist (HP0..HP3)");
        if (!m_axi[static_cast<std::size_t>(p)]) {
            m_axi[static_cast<std::size_t>(p)] = std::make_unique<m_axi_socket>(("m_axi_hp" + std::to_string(p)).c_str());
            for (auto* pools : {&read_outstanding_, &write_outstanding_})
                (*pools)[static_cast<std::size_t>(p)] =
                    std::make_unique<axi::slot_pool>(static_cast<std::size_t>(design.memory.max_outstanding));
        }
    }
    control_.interrupt(interrupt);
    control_.ap_start_out(ap_start_);
    control_.ap_done_out(ap_done_);
    preprocessing_.busy(busy_pp_);
    census_.busy(busy_ct_);
    best_match_.busy(busy_bm_);
    depth_.busy(busy_de_);
    census_.stalled(stalled_ct_);
    best_match_.stalled(stalled_bm_);
    depth_.stalled(stalled_de_);
    census_.blocked(blocked_ct_);
    best_match_.blocked(blocked_bm_);

    // Channel capacities: the census line buffer holds window + 1 slices; the census buffer of
    // Fig. 16 holds C0 slices, which must cover the reach of every target along the scan axis.
    const int window = design.algorithm.census_window;
    const int length = frame_.slice_length();
    frame_.image_in.set_capacity(window + 1);
    frame_.match_out.set_capacity(std::max(1, design.channel_depth_slices));
    const int reach = frame_.census_reach_slices();
    if (design.best_match.census_storage == CensusStorage::bram) {
        if (design.best_match.buffer_slices < reach) {
            const BestMatchDesign& bm = design.best_match;
            const int factor = census_buffer_slices_factor(bm);
            const std::string message =
                "key 'plen_module.best_match.buffer_slices': " + std::to_string(bm.buffer_slices) +
                (bm.buffer_slices_origin.empty() ? " (the default)" : "") + " cannot hold the " +
                std::to_string(reach) + " slices the targets of this camera reach along the scan axis (C0 must be at least " +
                std::to_string(smallest_census_buffer_slices(bm, reach)) +
                (factor > 1 ? ", the next multiple of buffer_partition_slices_factor = " + std::to_string(factor) : std::string()) +
                "; buffer_slices: auto sizes it for the camera)";
            if (!bm.buffer_slices_origin.empty()) throw LocatedInputError(bm.buffer_slices_origin + ": " + message);
            throw InputError(message);   // the built-in default: the caller names the design file
        }
        frame_.census_out.set_capacity(design.best_match.buffer_slices);
    }   // in DDR the census channel is unbounded: nothing is held back

    // BRAM buffers, sized as HLS would bind them (plen_buffers.h).
    for (const BufferSpec& spec : buffer_specs(design, frame_.lattice, frame_.plan.targets.size(), frame_.plan.candidates_per_target, width, height, length))
        add_buffer(spec);
    result_buffer_ = design.best_match.validity_lut_in_bram ? "validity_lut" : "match_channel";
    for (plen_buffer& b : buffers_)
        if (b.name == "validity_lut") frame_.validity_lut = b.array.get();
    frame_.bram18k = bram18k();
    frame_.memory = this;

    SC_HAS_PROCESS(plen_module);
    SC_THREAD(controller);
}

void plen_module::add_buffer(const BufferSpec& spec) {
    platform::bram_array_params p = bram_params_of(spec);
    p.read_latency_cycles = static_cast<unsigned>(frame_.ops.bram_read_cycles);
    p.ports = static_cast<unsigned>(frame_.ops.bram_ports);
    p.clock_mhz = frame_.design.clock_mhz;
    plen_buffer b{spec.name, std::make_unique<platform::bram_array>(spec.name.c_str(), p), nullptr};
    if (!spec.bus_port_given_out) {
        b.bus_tie_off = std::make_unique<tlm_utils::simple_initiator_socket<plen_module>>((spec.name + "_tie_off").c_str());
        b.bus_tie_off->bind(b.array->s_port);
    }
    buffers_.push_back(std::move(b));
}

unsigned plen_module::validity_lut_entry_bytes() const {
    return frame_.validity_lut ? frame_.validity_lut->word_bytes() : 0;
}

tlm::tlm_target_socket<>& plen_module::result_bram_port() {
    for (plen_buffer& b : buffers_)
        if (b.name == result_buffer_) return b.array->s_port;
    throw std::logic_error("plen_module: no result buffer");
}

DspUse plen_module::dsp48e2() const { return dsp_use(frame_.design, frame_.schedule, frame_.ops.dsp); }

std::uint64_t plen_module::bram18k() const {
    std::uint64_t n = 0;
    for (const plen_buffer& b : buffers_) n += b.array->bram18k();
    return n;
}

std::uint64_t plen_module::register_bits() const {
    std::uint64_t n = 0;
    for (const plen_buffer& b : buffers_) n += b.array->register_bits();
    return n;
}

void plen_module::controller() {
    sc_core::wait(control_.start_event());
    frame_.started_at = sc_core::sc_time_stamp();
    frame_.image_addr = control_.argument(plen_reg::image_addr);
    frame_.depth_addr = control_.argument(plen_reg::depth_addr);
    frame_.census_addr = control_.argument(plen_reg::census_addr);
    const auto w = control_.argument(plen_reg::width), h = control_.argument(plen_reg::height);
    if (w != static_cast<std::uint64_t>(frame_.width) || h != static_cast<std::uint64_t>(frame_.height))
        SC_REPORT_ERROR("plen_module", "frame size in the argument registers differs from the synthesised design");
    frame_start_.notify(sc_core::SC_ZERO_TIME);
}

sc_core::sc_time plen_module::transfer(int hp_port, tlm::tlm_command command, std::uint64_t addr, std::uint8_t* data,
                                       std::uint64_t bytes, const sc_core::sc_time& start, credit_policy credits) {
    // One port: its bursts in order (called for every census read of the DDR rows: no queue built).
    const unsigned beat = static_cast<unsigned>(frame_.design.memory.data_width_bytes);
    sc_core::sc_time end = std::max(start, sc_core::sc_time_stamp());
    std::uint8_t* p = data;
    for (const axi::burst& b : axi::split_pl_request(addr, bytes, beat, static_cast<unsigned>(frame_.design.memory.max_burst_beats))) {
        end = std::max(end, issue_burst(hp_port, command, b, p, start, credits));
        p += b.bytes;
    }
    // The master takes the last data or response at its own clock's edge: an HP port clocked
    // otherwise (hp_port.clock_mhz) delivers between the Plen-Module's edges.
    return axi::edge_at_or_after(end, frame_.clock);
}

sc_core::sc_time plen_module::transfer_parallel(tlm::tlm_command command, const std::vector<segment>& segments,
                                           const sc_core::sc_time& start, credit_policy credits) {
    const unsigned beat = static_cast<unsigned>(frame_.design.memory.data_width_bytes);
    struct queued_burst {
        axi::burst b;
        std::uint8_t* data;
    };
    std::array<std::vector<queued_burst>, 4> per_port;   // each port's bursts, its segments in order
    for (const segment& s : segments) {
        std::uint8_t* p = s.data;
        for (const axi::burst& b : axi::split_pl_request(s.addr, s.bytes, beat, static_cast<unsigned>(frame_.design.memory.max_burst_beats))) {
            per_port[static_cast<std::size_t>(s.hp_port)].push_back({b, p});
            p += b.bytes;
        }
    }
    sc_core::sc_time end = std::max(start, sc_core::sc_time_stamp());
    for (std::size_t n = 0;; ++n) {   // the n-th burst of every port, then the next
        bool any = false;
        for (std::size_t port = 0; port < per_port.size(); ++port) {
            if (n >= per_port[port].size()) continue;
            any = true;
            end = std::max(end, issue_burst(static_cast<int>(port), command, per_port[port][n].b, per_port[port][n].data, start,
                                            credits));
        }
        if (!any) break;
    }
    return axi::edge_at_or_after(end, frame_.clock);   // taken at the master's edge, as transfer's
}

sc_core::sc_time plen_module::issue_burst(int hp_port, tlm::tlm_command command, const axi::burst& b, std::uint8_t* p,
                                          const sc_core::sc_time& start, credit_policy credits) {
    m_axi_socket& socket = *m_axi[static_cast<std::size_t>(hp_port)];
    axi::slot_pool& slots = *(command == tlm::TLM_READ_COMMAND ? read_outstanding_ : write_outstanding_)[static_cast<std::size_t>(hp_port)];
    if (credits == credit_policy::wait_for_credit) {
        // The master's thread waits for a free outstanding slot before the burst is booked, so
        // that no burst reaches the port, the interconnect or the DDR before its issue time is the
        // present (a slot taken by another master meanwhile: wait again).
        auto free_at = [&] { return slots.earliest_grant(std::max(start, sc_core::sc_time_stamp())); };
        while (free_at() > sc_core::sc_time_stamp()) sc_core::wait(free_at() - sc_core::sc_time_stamp());
    }
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    axi::axi_extension ext = axi::make_incr(b);
    ext.cache = 0b0011;   // modifiable: the HP port may upsize (facts §4)
    axi::payload_pool::lease lease = payloads_.acquire(ext);
    tlm::tlm_generic_payload& gp = lease.payload();
    gp.set_command(command);
    gp.set_address(b.addr);
    gp.set_data_ptr(p);
    gp.set_data_length(static_cast<unsigned>(b.bytes));
    gp.set_streaming_width(static_cast<unsigned>(b.bytes));
    // The adapter issues a burst once one of its outstanding slots is free, at the next PL clock
    // edge its address channel has free (a slot freed by a completion between edges waits).
    const axi::slot_pool::grant slot = slots.acquire(std::max(start, now));
    const sc_core::sc_time& period = frame_.clock;
    const sc_core::sc_time edge = axi::edge_at_or_after(slot.start, period);
    axi::reservation_calendar& address = command == tlm::TLM_READ_COMMAND ? read_address_[static_cast<std::size_t>(hp_port)]
                                                                            : write_address_[static_cast<std::size_t>(hp_port)];
    const sc_core::sc_time issue = address.reserve(edge, period);
    sc_core::sc_time delay = issue > now ? issue - now : sc_core::SC_ZERO_TIME;   // an edge a tolerance before now
    socket->b_transport(gp, delay);
    if (gp.get_response_status() != tlm::TLM_OK_RESPONSE)
        SC_REPORT_ERROR("plen_module", ("m_axi transfer failed at address " + std::to_string(b.addr)).c_str());
    slots.release(slot.slot, now + delay);
    return now + delay;
}

void plen_module::trace(trace::vcd_sink* vcd) {
    if (!vcd) return;
    const std::pair<sc_core::sc_signal<bool>*, const char*> levels[] = {
        {&busy_pp_, "plen.preprocessing.busy"},       {&busy_ct_, "plen.census.busy"},
        {&busy_bm_, "plen.best_match.busy"},          {&busy_de_, "plen.depth_evaluation.busy"},
        {&stalled_ct_, "plen.census.stalled"},        {&stalled_bm_, "plen.best_match.stalled"},
        {&stalled_de_, "plen.depth_evaluation.stalled"}, {&blocked_ct_, "plen.census.blocked"},
        {&blocked_bm_, "plen.best_match.blocked"},    {&ap_start_, "plen.ap_start"},
        {&ap_done_, "plen.ap_done"}};
    for (const auto& [signal, name] : levels) vcd->add(*signal, name);
    vcd->add(interrupt, "plen.interrupt");
    // The channels' occupancies are booked (and a process applies them) only when one is traced.
    bool occupancy = false;
    occupancy |= vcd->add(occupancy_trace_.value(0), "plen.channel.image_line_buffer.slices");
    occupancy |= vcd->add(occupancy_trace_.value(1), "plen.channel.census.slices");
    occupancy |= vcd->add(occupancy_trace_.value(2), "plen.channel.matches.slices");
    if (!occupancy) return;
    frame_.image_in.trace_into(&occupancy_trace_, 0);
    frame_.census_out.trace_into(&occupancy_trace_, 1);
    frame_.match_out.trace_into(&occupancy_trace_, 2);
    sc_core::sc_spawn_options options;   // applies the booked occupancy changes at their own times
    options.spawn_method();
    options.dont_initialize();
    options.set_sensitivity(&occupancy_trace_.event());
    sc_core::sc_spawn([this] { occupancy_trace_.apply(); }, (std::string(basename()) + "_occupancy_trace").c_str(), &options);
}

void plen_module::record_transactions(trace::tx_recorder* recorder) {
    tx_ = recorder;
    if (recorder == nullptr) return;
    const char* stages[4] = {"preprocessing", "census", "best_match", "depth_evaluation"};
    for (std::size_t i = 0; i < tx_stage_tracks_.size(); ++i) tx_stage_tracks_[i] = recorder->add_track("Plen-Module", stages[i]);
    for (std::size_t i = 0; i < tx_stall_tracks_.size(); ++i)
        tx_stall_tracks_[i] = recorder->add_track("Plen-Module", std::string(stages[i + 1]) + " stalled");
    for (std::size_t i = 0; i < tx_blocked_tracks_.size(); ++i)
        tx_blocked_tracks_[i] = recorder->add_track("Plen-Module", std::string(stages[i + 1]) + " blocked");
    tx_control_track_ = recorder->add_track("Plen-Module", "control");
    // A method that only reads signals: it adds no events, so it cannot move any other process.
    sc_core::sc_spawn_options options;
    options.spawn_method();
    options.dont_initialize();
    for (const sc_core::sc_signal<bool>* s :
         {&busy_pp_, &busy_ct_, &busy_bm_, &busy_de_, &stalled_ct_, &stalled_bm_, &stalled_de_, &blocked_ct_, &blocked_bm_,
          &ap_start_, &ap_done_})
        options.set_sensitivity(&s->value_changed_event());
    options.set_sensitivity(&interrupt);
    sc_core::sc_spawn([this] { observe_for_trace(); }, (std::string(basename()) + "_tx_observer").c_str(), &options);
}

void plen_module::observe_for_trace() {
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    const sc_core::sc_signal<bool>* busy[4] = {&busy_pp_, &busy_ct_, &busy_bm_, &busy_de_};
    for (std::size_t i = 0; i < tx_stage_tracks_.size(); ++i)
        if (busy[i]->event()) tx_->level(tx_stage_tracks_[i], busy[i]->read(), now);
    const sc_core::sc_signal<bool>* stalled[3] = {&stalled_ct_, &stalled_bm_, &stalled_de_};
    for (std::size_t i = 0; i < tx_stall_tracks_.size(); ++i)
        if (stalled[i]->event()) tx_->level(tx_stall_tracks_[i], stalled[i]->read(), now, "stalled");
    const sc_core::sc_signal<bool>* blocked[2] = {&blocked_ct_, &blocked_bm_};
    for (std::size_t i = 0; i < tx_blocked_tracks_.size(); ++i)
        if (blocked[i]->event()) tx_->level(tx_blocked_tracks_[i], blocked[i]->read(), now, "blocked");
    if (ap_start_.posedge()) tx_->instant(tx_control_track_, "ap_start", now);
    if (ap_done_.posedge()) tx_->instant(tx_control_track_, "ap_done", now);
    if (interrupt.posedge()) tx_->instant(tx_control_track_, "interrupt", now);
}

}  // namespace plensim::plen
