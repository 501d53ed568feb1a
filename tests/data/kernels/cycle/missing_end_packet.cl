/* Broken: the reader runs until an end packet (-1) that the writer never sends. */
#include "hls/hls.h"
CHANNEL(int4, values, 8);

__kernel void writer(int n) {
  for (int i = 0; i < n; i++) WRITE_CHANNEL(values, MAKE_INT4(i, 0, 0, 0));
}

__kernel void reader(__global int* restrict out) {
  int count = 0;
  int running = 1;
  while (running) {
    const int4 v = READ_CHANNEL(values);
    if (v.x == -1) running = 0; else count++;
  }
  out[0] = count;
}
