#pragma once
// A kernel file written through the portability header (kernels/hls/hls.h) as the builds of
// the launch seam take it: golden, pocl, ir and the cycle model.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace threefold {

// A kernel file written through the portability header (kernels/hls/hls.h) - a seed design's
// or a test's - as every build needs it: the file, the defines, and how its kernels must run.
struct PortableProgram {
  std::filesystem::path file;  // relative to kernels/, e.g. "stereo/channels.cl"
  std::map<std::string, std::string> defines;
  std::vector<std::string> kernels;  // the kernels the host program launches
  int concurrent_kernels = 1;        // kernels that must run at the same time (joined by channels)
  uint64_t largest_channel_depth = 0;  // of its channels' declared depths (sizes pocl's rings)
  // When the kernels cannot run at the same time (pocl with too few worker threads), each
  // channel and output host pipe must hold what one invocation writes: at most one value per
  // value it reads plus this many.
  uint64_t values_per_invocation = 0;
};

}  // namespace threefold
