/* A producer at II 1 feeding a slower consumer through a FIFO of depth LINK_DEPTH: the
 * consumer's loop carries its value through a multiply, which a DSP block pipelines over several
 * cycles (a chain of single-cycle operations would be chained into one cycle instead). */
#include "hls/hls.h"
#ifndef LINK_DEPTH
#define LINK_DEPTH 4
#endif
CHANNEL(int4, link, LINK_DEPTH);

__kernel void producer(int n) {
  for (int i = 0; i < n; i++) WRITE_CHANNEL(link, MAKE_INT4(i, 0, 0, 0));
}

__kernel void consumer(__global int* restrict out, int n) {
  int acc = 1;
  for (int i = 0; i < n; i++) {
    const int4 v = READ_CHANNEL(link);
    acc = acc * (v.x | 1);
  }
  out[0] = acc;
}
