// A private array of a single-work-item kernel is an on-chip memory on the board: it keeps its
// contents from one invocation to the next (the seed's simple design relies on this). The kernel
// has no task attribute: it calls no work-item function, so aoc builds it as a single work-item.
// Each launch adds its inputs into the running histogram and writes the histogram out; only
// the first launch (first == 1) clears it.
__kernel void running_histogram(__global const int* restrict in, int n, int first,
                                __global int* restrict out) {
  int bins[32];
  if (first) {
    for (int b = 0; b < 32; ++b) bins[b] = 0;
  }
  for (int i = 0; i < n; ++i) bins[in[i] & 31] += 1;
  for (int b = 0; b < 32; ++b) out[b] = bins[b];
}

// Calls get_global_id through a helper: an NDRange kernel.
int my_index(void) { return (int)get_global_id(0); }

__kernel void indexed(__global int* restrict out) { out[my_index()] = my_index(); }
