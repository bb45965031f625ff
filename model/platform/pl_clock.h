#pragma once
// The PL clocks a design may ask for.
#include <string_view>

#include "model/config/config.h"

namespace plensim::platform {

// The clock `key` gives in MHz (clock.pl_clock_mhz, or a module's own clock_mhz): above 0 and at
// most clock.pl_clock_max_mhz, the FMAX of the PL's global clock tree (DS925), beyond which no
// PL clock can be distributed; InputError "file:line: key '...': ..." otherwise. Timing closure
// below it is not modelled: the schedule only chains fewer operators a cycle.
double checked_pl_clock_mhz(const config::Config& cfg, std::string_view key);

}  // namespace plensim::platform
