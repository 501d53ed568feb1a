/* Broken: the writer fills `first` before `second`, the reader drains `second` first. With
 * shallow channels both block. */
#include "hls/hls.h"
CHANNEL(int4, first, 2);
CHANNEL(int4, second, 2);

__kernel void writer(int n) {
  for (int i = 0; i < n; i++) WRITE_CHANNEL(first, MAKE_INT4(i, 0, 0, 0));
  for (int i = 0; i < n; i++) WRITE_CHANNEL(second, MAKE_INT4(i, 1, 0, 0));
}

__kernel void reader(__global int* restrict out, int n) {
  int sum = 0;
  for (int i = 0; i < n; i++) sum += READ_CHANNEL(second).x;
  for (int i = 0; i < n; i++) sum += READ_CHANNEL(first).x;
  out[0] = sum;
}
