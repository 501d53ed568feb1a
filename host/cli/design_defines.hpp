#pragma once
// A -D for the seed designs that none of their kernel files uses is almost always a typo
// (SCAN_UNROL for SCAN_UNROLL): it would change nothing, silently.
#include <map>
#include <string>

namespace threefold::cli {

// Prints a warning to stderr for each name no file of kernels/stereo or kernels/hls mentions,
// with the closest name they do define when there is one.
void warn_unused_design_defines(const std::map<std::string, std::string>& defines);

}  // namespace threefold::cli
