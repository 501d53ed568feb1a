// A channel written by two kernels: aoc refuses it, and so must `threefold check`.
#pragma OPENCL EXTENSION cl_intel_channels : enable

channel int shared_link __attribute__((depth(4)));

__attribute__((max_global_work_dim(0)))
__kernel void first_writer(int n) {
  for (int i = 0; i < n; i++) write_channel_intel(shared_link, i);
}

__attribute__((max_global_work_dim(0)))
__kernel void second_writer(int n) {
  for (int i = 0; i < n; i++) write_channel_intel(shared_link, -i);
}

__attribute__((max_global_work_dim(0)))
__kernel void reader(__global int* restrict out, int n) {
  for (int i = 0; i < 2 * n; i++) out[i] = read_channel_intel(shared_link);
}
