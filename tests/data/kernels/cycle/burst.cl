/* Correct, but only with a deep enough channel: the writer sends a burst of BURST values on
 * `data`, then a header on `control`; the reader takes the header first. `data` needs depth
 * BURST; at BURST - 1 the pair deadlocks. */
#include "hls/hls.h"
#ifndef BURST
#define BURST 9
#endif
CHANNEL(int4, data, 16);
CHANNEL(int4, control, 1);

__kernel void writer(int bursts) {
  for (int b = 0; b < bursts; b++) {
    for (int i = 0; i < BURST; i++) WRITE_CHANNEL(data, MAKE_INT4(b, i, 0, 0));
    WRITE_CHANNEL(control, MAKE_INT4(b, BURST, 0, 0));
  }
}

__kernel void reader(__global int* restrict out, int bursts) {
  int sum = 0;
  for (int b = 0; b < bursts; b++) {
    const int4 header = READ_CHANNEL(control);
    for (int i = 0; i < header.y; i++) sum += READ_CHANNEL(data).y;
  }
  out[0] = sum;
}
