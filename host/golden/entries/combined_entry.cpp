// Golden build of kernels/stereo/combined.cl.
#include "hls/golden_runtime.hpp"

namespace kernel {
#include "stereo/combined.cl"
}

extern "C" void tf_combined_aggregate(const int* buffer, int size, int deadline_us, int* out,
                                      int initialize, int flush) {
  kernel::combinedAggregatorOpenCLBlock(buffer, size, deadline_us, out, initialize, flush);
}
