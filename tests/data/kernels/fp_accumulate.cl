/* A loop-carried floating-point accumulation: its II must be the adder's latency. */
#include "hls/hls.h"
__kernel void accumulate(__global const float* restrict in, int n, __global float* restrict out) {
  float sum = 0.0f;
  for (int i = 0; i < n; i++) sum += in[i];
  out[0] = sum;
}
