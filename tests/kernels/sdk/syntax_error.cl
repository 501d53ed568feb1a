// A kernel with a missing semicolon: the front end prints the error as a compiler does.
#pragma OPENCL EXTENSION cl_intel_channels : enable

channel int link __attribute__((depth(2)));

__attribute__((max_global_work_dim(0)))
__kernel void broken(__global int* restrict out) {
  int value = read_channel_intel(link)
  out[0] = value;
}
