// An NDRange kernel of -D SIMD lanes that stages a work-group's words in a __local table and reads
// one back per work-item, at the index -D READ selects: 0 its own word (consecutive across the
// lanes), 1 word 0 (the same for every lane), 2 every other word (a stride of 2), 3 a word its
// input names (an index loaded from global memory: no linear walk across the lanes).
#ifndef SIMD
#define SIMD 1
#endif
#ifndef READ
#define READ 0
#endif

__attribute__((reqd_work_group_size(64, 1, 1)))
__attribute__((num_simd_work_items(SIMD)))
__kernel void local_simd(__global const int* restrict in, __global const int* restrict index,
                         __global int* restrict out) {
  __local int table[128];
  const int lid = get_local_id(0);
  const int gid = get_global_id(0);
  table[lid] = in[gid];
  barrier(CLK_LOCAL_MEM_FENCE);
#if READ == 0
  const int at = lid;
#elif READ == 1
  const int at = 0;
#elif READ == 2
  const int at = 2 * lid;
#else
  const int at = index[gid] & 63;
#endif
  out[gid] = table[at];
}
