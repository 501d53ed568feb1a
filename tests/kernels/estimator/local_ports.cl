// A local table written WRITES adjacent words an iteration (-D WRITES=1 or 2) and read four
// adjacent words an iteration, in one bank (numbanks(1)): the ports the reads and writes need
// per bank are 4 and WRITES. The SDK's port attributes, set with -D NUMREADPORTS=N,
// MAX_REPLICATES=N and SINGLEPUMP=1, can leave fewer ports than accesses: then the accesses take
// turns at the ports and the loop's II rises.
#ifndef WRITES
#define WRITES 1
#endif
#ifndef NUMREADPORTS
#define NUMREADPORTS 0
#endif
#ifndef MAX_REPLICATES
#define MAX_REPLICATES 0
#endif
#ifndef SINGLEPUMP
#define SINGLEPUMP 0
#endif

#if NUMREADPORTS
#define READ_PORTS numreadports(NUMREADPORTS),
#else
#define READ_PORTS
#endif
#if MAX_REPLICATES
#define REPLICATES max_replicates(MAX_REPLICATES),
#else
#define REPLICATES
#endif
#if SINGLEPUMP
#define PUMPING singlepump,
#else
#define PUMPING
#endif

__attribute__((max_global_work_dim(0)))
__kernel void local_ports(__global const int* restrict in, __global int* restrict out, int n) {
  __local int table[1024] __attribute__((READ_PORTS REPLICATES PUMPING numbanks(1)));
  for (int i = 0; i < 1024 / WRITES; i++) {
#pragma unroll
    for (int w = 0; w < WRITES; w++) table[i * WRITES + w] = in[i * WRITES + w];
  }
  int sum = 0;
  for (int i = 0; i < n; i++) {
    const int base = (i & 255) * 4;
    sum += table[base] + table[base + 1] + table[base + 2] + table[base + 3];
  }
  out[0] = sum;
}
