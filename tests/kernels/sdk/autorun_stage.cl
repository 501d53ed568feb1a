// An autorun stage between a launched reader and writer: it starts at load, doubles every value
// and starts again each time it returns.
#pragma OPENCL EXTENSION cl_intel_channels : enable

channel int to_stage __attribute__((depth(4)));
channel int from_stage __attribute__((depth(4)));

__attribute__((max_global_work_dim(0)))
__kernel void feed(__global const int* restrict in, int n) {
  for (int i = 0; i < n; i++) write_channel_intel(to_stage, in[i]);
}

__attribute__((autorun))
__attribute__((max_global_work_dim(0)))
__kernel void doubler(void) {
  const int value = read_channel_intel(to_stage);
  write_channel_intel(from_stage, value * 2);
}

__attribute__((max_global_work_dim(0)))
__kernel void collect(__global int* restrict out, int n) {
  for (int i = 0; i < n; i++) out[i] = read_channel_intel(from_stage);
}
