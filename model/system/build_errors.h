#pragma once

namespace plensim::system {

// What a design that cannot be built for this frame (a value out of range, a frame it does not
// fit) means to a check of its keys (check_keys_read): a sweep runs it as a failed row (`pass`);
// `plensim paper`, whose rows all build unless an override breaks them, stops on it (`report`),
// and on a design that does not fit the device (BRAM_18K, flip-flops, DSP48E2) too.
enum class build_errors { pass, report };

}  // namespace plensim::system
