// Golden build of kernels/stereo/hostpipes.cl: the host writes every event and the end event
// into host_in, the kernel runs to completion, the host drains device_out into `out`.
// Returns the number of int4 written to `out` (the end packet included).
#include "hls/golden_runtime.hpp"

namespace kernel {
#include "stereo/hostpipes.cl"
}

extern "C" int tf_hostpipes_run(const int* events, int count, int deadline_us, int* out) {
  using threefold::golden::Channel;
  Channel<kernel::int4> host_in("host_in", 0), device_out("device_out", 0);
  for (int i = 0; i < count; ++i)
    host_in.write({events[4 * i], events[4 * i + 1], events[4 * i + 2], events[4 * i + 3]});
  host_in.write({END_MARK, END_MARK, END_MARK, END_MARK});
  kernel::polarityAggregatorOpenCLPipe(host_in, device_out, deadline_us);
  int n = 0;
  while (device_out.size() > 0) {
    const kernel::int4 v = device_out.read();
    out[4 * n] = v.x;
    out[4 * n + 1] = v.y;
    out[4 * n + 2] = v.z;
    out[4 * n + 3] = v.w;
    ++n;
  }
  return n;
}
