// A local table written four adjacent words an iteration (the compiler banks it four ways on
// the lowest bits) and read two adjacent words an iteration, with one read port per bank
// (max_replicates(1), singlepump): the two reads always fall in different banks, so they need
// no turns.
__attribute__((max_global_work_dim(0)))
__kernel void inferred_banks(__global const int* restrict in, __global int* restrict out, int n) {
  __local int table[1024] __attribute__((max_replicates(1), singlepump));
  for (int i = 0; i < 256; i++) {
#pragma unroll
    for (int w = 0; w < 4; w++) table[i * 4 + w] = in[i * 4 + w];
  }
  int sum = 0;
  for (int j = 0; j < n; j++) sum += table[(j & 511) * 2] + table[(j & 511) * 2 + 1];
  out[0] = sum;
}
