// Two autorun kernels that each wait for the other first: neither ever moves, and the launched
// kernel waiting for their output never finishes.
#pragma OPENCL EXTENSION cl_intel_channels : enable

channel int ping __attribute__((depth(1)));
channel int pong __attribute__((depth(1)));
channel int result __attribute__((depth(1)));

__attribute__((autorun))
__attribute__((max_global_work_dim(0)))
__kernel void left(void) {
  const int value = read_channel_intel(pong);
  write_channel_intel(ping, value + 1);
}

__attribute__((autorun))
__attribute__((max_global_work_dim(0)))
__kernel void right(void) {
  const int value = read_channel_intel(ping);
  write_channel_intel(pong, value + 1);
  write_channel_intel(result, value);
}

__attribute__((max_global_work_dim(0)))
__kernel void wait_for_result(__global int* restrict out) { out[0] = read_channel_intel(result); }
