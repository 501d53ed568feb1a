// An NDRange kernel that both keeps a __local array and writes a channel: each work-group sums
// its slice through local memory, and its first work-item sends (group, sum) to a collector.
#pragma OPENCL EXTENSION cl_intel_channels : enable

typedef struct {
  int group;
  int sum;
} group_sum_t;

channel group_sum_t sums __attribute__((depth(4)));

__attribute__((reqd_work_group_size(8, 1, 1)))
__kernel void group_sums(__global const int* restrict in) {
  __local int part[8];
  const int lid = get_local_id(0);
  part[lid] = in[get_global_id(0)] * (lid + 1);
  barrier(CLK_LOCAL_MEM_FENCE);
  if (lid == 0) {
    group_sum_t s = {(int)get_group_id(0), 0};
    for (int i = 0; i < 8; i++) s.sum += part[i];
    write_channel_intel(sums, s);
  }
}

__attribute__((max_global_work_dim(0)))
__kernel void collect(__global int* restrict out, int groups) {
  for (int g = 0; g < groups; g++) {
    const group_sum_t s = read_channel_intel(sums);
    out[s.group] = s.sum;
  }
}
