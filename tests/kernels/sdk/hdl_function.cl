// A kernel calling an HDL library function it only declares (an RTL block on the board).
#pragma OPENCL EXTENSION cl_intel_channels : enable

int my_rtl_popcount(int value);

__attribute__((max_global_work_dim(0)))
__kernel void counter(__global const int* restrict in, __global int* restrict out, int n) {
  for (int i = 0; i < n; i++) out[i] = my_rtl_popcount(in[i]);
}
