/* The Intel best-practices guide's replication example: an on-chip array read three times and
 * written once per iteration. */
#include "hls/hls.h"
PERSISTENT_ARRAY(int, table, 1024);
__kernel void lookup(__global const int* restrict a, __global const int* restrict b,
                     __global const int* restrict c, __global int* restrict out, int n) {
  KERNEL_MEMORY(int, table, 1024);
  for (int i = 0; i < n; i++) {
    const int sum = table[a[i] & 1023] + table[b[i] & 1023] + table[c[i] & 1023];
    table[i & 1023] = sum;
    out[i] = sum;
  }
}
