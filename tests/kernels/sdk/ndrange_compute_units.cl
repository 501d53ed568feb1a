// NDRange kernels replicated on 4 compute units: work-group g runs on unit g mod 4 on every
// build. `reverse_on_units` reverses each group's slice through local memory (a __local pointer
// argument, so PoCL runs it too); `which_unit` records the compute unit of each group.
#define GROUP 16

__attribute__((num_compute_units(4)))
__attribute__((reqd_work_group_size(GROUP, 1, 1)))
__kernel void reverse_on_units(__global const int* restrict in, __global int* restrict out,
                               __local int* scratch) {
  const int lid = get_local_id(0);
  scratch[lid] = in[get_global_id(0)];
  barrier(CLK_LOCAL_MEM_FENCE);
  out[get_global_id(0)] = scratch[GROUP - 1 - lid];
}

__attribute__((num_compute_units(4)))
__attribute__((reqd_work_group_size(GROUP, 1, 1)))
__kernel void which_unit(__global int* restrict unit_of_group) {
  if (get_local_id(0) == 0) unit_of_group[get_group_id(0)] = get_compute_id(0);
}
