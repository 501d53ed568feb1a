/* Broken statically: two kernels write one channel. */
#include "hls/hls.h"
CHANNEL(int4, shared, 4);

__kernel void first(int v) { WRITE_CHANNEL(shared, MAKE_INT4(v, 0, 0, 0)); }
__kernel void second(int v) { WRITE_CHANNEL(shared, MAKE_INT4(v, 1, 0, 0)); }
__kernel void sink(__global int* restrict out) {
  out[0] = READ_CHANNEL(shared).x + READ_CHANNEL(shared).x;
}
