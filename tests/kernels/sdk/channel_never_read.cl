// A channel whose reader never runs: `record` writes every value to `trace` as well as to `out`,
// and `drain`, the only kernel reading `trace`, is never launched by the testbench (a host
// program that forgets its consumer). Once the four slots are full, `record` waits for ever.
#pragma OPENCL EXTENSION cl_intel_channels : enable

channel int trace __attribute__((depth(4)));

__attribute__((max_global_work_dim(0)))
__kernel void record(__global const int* restrict in, __global int* restrict out, int n) {
  for (int i = 0; i < n; i++) {
    out[i] = in[i] + 1;
    write_channel_intel(trace, in[i]);
  }
}

__attribute__((max_global_work_dim(0)))
__kernel void drain(__global int* restrict out, int n) {
  for (int i = 0; i < n; i++) out[i] = read_channel_intel(trace);
}
