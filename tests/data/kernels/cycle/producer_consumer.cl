/* A producer at II 1 feeding a consumer at II 2 (a two-cycle recurrence: add, then a variable
 * shift) through a FIFO of depth LINK_DEPTH. */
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
    acc = (acc + v.x) << (v.x & 1);
  }
  out[0] = acc;
}
