/* One pipelined loop of n iterations with no loop-carried dependence: II 1. */
#include "hls/hls.h"
__kernel void countedLoop(__global int* restrict out, int n) {
  for (int i = 0; i < n; i++) out[i] = i + 7;
}
