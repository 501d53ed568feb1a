// Golden build of kernels/stereo/simple.cl: the kernel source as C++, behind a C entry point.
#include "hls/golden_runtime.hpp"

namespace kernel {
#include "stereo/simple.cl"
}

extern "C" void tf_simple_aggregate(const int* buffer, int size, int deadline_us, int* out, int scr,
                                    int initialize, int flush) {
  kernel::polarityAggregatorOpenCLBlock(buffer, size, deadline_us, out, scr, initialize, flush);
}
