// Kernels of the platform tests' first host program: an NDRange kernel with SIMD lanes, a
// single-work-item task with a loop-carried sum, and an NDRange reduction through local memory.
// No channels, so PoCL runs the same file (written for the Intel FPGA SDK's aoc).

__attribute__((reqd_work_group_size(64, 1, 1)))
__attribute__((num_simd_work_items(4)))
__kernel void scale_add(__global const int* restrict a, __global const int* restrict b,
                        __global int* restrict out, int factor) {
  const size_t i = get_global_id(0);
  out[i] = a[i] * factor + b[i];
}

__attribute__((task))
__kernel void prefix_sum(__global const int* restrict in, __global int* restrict out, int n) {
  int sum = 0;
  for (int i = 0; i < n; ++i) {
    sum += in[i];
    out[i] = sum;
  }
}

__attribute__((reqd_work_group_size(32, 1, 1)))
__kernel void block_sum(__global const int* restrict in, __global int* restrict sums,
                        __local int* scratch) {
  const size_t lid = get_local_id(0);
  scratch[lid] = in[get_global_id(0)];
  barrier(CLK_LOCAL_MEM_FENCE);
  for (int stride = 16; stride > 0; stride /= 2) {
    if (lid < stride) scratch[lid] += scratch[lid + stride];
    barrier(CLK_LOCAL_MEM_FENCE);
  }
  if (lid == 0) sums[get_group_id(0)] = scratch[0];
}
