// Golden build of kernels/stereo/channels.cl: the two kernels run to completion in dataflow
// order over an unbounded ca2p. Returns the events left in ca2p afterwards (0 when correct).
#include "hls/golden_runtime.hpp"

namespace kernel {
#include "stereo/channels.cl"
}

extern "C" int tf_channels_run(const int* buffer, int size, int deadline_us, int* out,
                               int initialize, int flush, int* ca2p_max_fill) {
  kernel::combinedAggregator(buffer, size, deadline_us, initialize, flush);
  kernel::combinedPixelProducer(out, initialize);
  *ca2p_max_fill = static_cast<int>(kernel::ca2p.max_fill());
  return static_cast<int>(kernel::ca2p.size());
}
