// One producer feeds four consumers through a channel array; each consumer is a compute unit
// of one kernel and finds its channel with get_compute_id().
#pragma OPENCL EXTENSION cl_intel_channels : enable;

#ifndef CONSUMERS
#define CONSUMERS 4
#endif

channel int work[CONSUMERS] __attribute__((depth(8)));

__attribute__((max_global_work_dim(0)))
__kernel void producer(__global const int* restrict in, int n) {
  for (int i = 0; i < n; i++) {
    #pragma unroll
    for (int c = 0; c < CONSUMERS; c++) write_channel_intel(work[c], in[i] * (c + 1));
  }
}

__attribute((max_global_work_dim(0)))
__attribute__((num_compute_units(CONSUMERS)))
__kernel void consumer(__global int* restrict out, int n) {
  const int id = get_compute_id(0);
  int sum = 0;
  for (int i = 0; i < n; i++) {
    sum += read_channel_intel(work[id]);
    out[id * n + i] = sum;
  }
}
