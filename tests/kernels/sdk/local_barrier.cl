// An NDRange kernel with local memory and a barrier: each work-group reverses its slice of the
// input through a __local array.
__kernel void reverse_groups(__global const int* restrict in, __global int* restrict out) {
  __local int slice[64];
  const int lid = get_local_id(0);
  const int size = get_local_size(0);
  slice[lid] = in[get_global_id(0)];
  barrier(CLK_LOCAL_MEM_FENCE);
  out[get_global_id(0)] = slice[size - 1 - lid] + get_group_id(0) * 1000;
}
