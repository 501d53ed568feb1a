/* One operation per kernel, to compare operator costs: -D USE_DIVIDE picks a divide. */
#include "hls/hls.h"
__kernel void arithmetic(__global const int* restrict a, __global const int* restrict b,
                         __global int* restrict out, int n) {
  for (int i = 0; i < n; i++) {
#ifdef USE_DIVIDE
    out[i] = a[i] / b[i];
#else
    out[i] = a[i] + b[i];
#endif
  }
}
