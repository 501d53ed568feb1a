#pragma once
// d = 0 is what a window without right-camera events gives: every candidate ties, and ties go to
// the smallest d. When it is the most frequent disparity, the output says little about depth.
#include <cstdint>
#include <span>

namespace threefold::cli {

// Prints a warning to stderr when d = 0 holds more than twice the events of any other
// disparity (and there are enough events to say so): a sparse recording, or LEFT and RIGHT given
// the wrong way round.
// Returns whether it warned.
bool warn_if_zero_disparity_dominates(std::span<const uint64_t> events_per_disparity);

}  // namespace threefold::cli
