// A channel array indexed by a runtime value: aoc needs compile-time indices.
#pragma OPENCL EXTENSION cl_intel_channels : enable

channel int lanes[4] __attribute__((depth(4)));

__attribute__((max_global_work_dim(0)))
__kernel void picker(__global const int* restrict which, int n) {
  for (int i = 0; i < n; i++) write_channel_intel(lanes[which[i] & 3], i);
}

__attribute__((max_global_work_dim(0)))
__kernel void gather(__global int* restrict out, int n) {
  #pragma unroll
  for (int c = 0; c < 4; c++) out[c] = read_channel_intel(lanes[c]);
}
