// An NDRange kernel vectorised four ways: num_simd_work_items(4) needs a required work-group
// size divisible by 4. out[i] = in[i] * k + i.
__attribute__((reqd_work_group_size(32, 1, 1)))
__attribute__((num_simd_work_items(4)))
__kernel void simd_scale(__global const int* restrict in, __global int* restrict out, int k) {
  const int i = get_global_id(0);
  out[i] = in[i] * k + i;
}
