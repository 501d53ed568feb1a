// Two kernels joined by a shallow channel (32 words of 32 bits: a FIFO in registers).
#pragma OPENCL EXTENSION cl_intel_channels : enable
channel int link __attribute__((depth(32)));

__attribute__((max_global_work_dim(0)))
__kernel void producer(__global const int* restrict in, int n) {
  for (int i = 0; i < n; i++) write_channel_intel(link, in[i]);
}

__attribute__((max_global_work_dim(0)))
__kernel void consumer(__global int* restrict out, int n) {
  for (int i = 0; i < n; i++) out[i] = read_channel_intel(link) + 1;
}
