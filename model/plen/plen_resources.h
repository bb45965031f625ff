#pragma once
// DSP48E2 of the Plen-Module's data path (Table 3's DSP column), from the operators each stage's
// loop body executes (the arithmetic of kernels/) and the II the schedule gives the loop
// (model/hls/dsp.h for the sharing rule). BRAM_18K comes from the buffers (plen_module).
#include "model/hls/dsp.h"
#include "model/plen/plen_schedule.h"

namespace plensim::plen {

struct DspUse {
    int lens_grid = 0;        // BS1pp: lens centre = origin + i e_i + j e_j (x and y)
    int pixel_classify = 0;   // BS2pp: squared distance to the lens centre (Eq. 12)
    int census = 0;           // BS1ct: compares only
    int best_match = 0;       // BS1bc-BS3bc: XOR, population count, compares
    int depth = 0;            // Eq. 3: one divide per pixel
    [[nodiscard]] int total() const { return lens_grid + pixel_classify + census + best_match + depth; }
};

DspUse dsp_use(const PlenDesign& design, const StageSchedule& schedule, const hls::DspCosts& costs);

}  // namespace plensim::plen
