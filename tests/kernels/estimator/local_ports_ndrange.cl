// An NDRange kernel whose work-items each write a __local table once and read it four times,
// all in one bank (numbanks(1)). -D SHARED_PORT=1 leaves the table one read port
// (max_replicates(1), singlepump): the four reads take turns, a work-item enters every 4 cycles.
#ifndef SHARED_PORT
#define SHARED_PORT 0
#endif
#if SHARED_PORT
#define PORTS max_replicates(1), singlepump,
#else
#define PORTS
#endif

__attribute__((reqd_work_group_size(64, 1, 1)))
__kernel void local_ports_ndrange(__global const int* restrict in, __global int* restrict out) {
  __local int table[64] __attribute__((PORTS numbanks(1)));
  const int id = get_local_id(0);
  table[id] = in[get_global_id(0)];
  barrier(CLK_LOCAL_MEM_FENCE);
  out[get_global_id(0)] =
      table[id] + table[(id + 1) & 63] + table[(id + 2) & 63] + table[(id + 3) & 63];
}
