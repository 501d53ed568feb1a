// Private arrays of a single-work-item kernel, dynamically indexed: the SDK keeps one of at most
// 64 bytes in registers and puts a larger one in block RAM (Programming Guide 5.10). `history`
// (1024 ints) is a memory with a read-modify-write every iteration; `recent` (8 ints, 32 bytes)
// is registers, so its read-modify-write does not set the loop's II.
__attribute__((max_global_work_dim(0)))
__kernel void private_arrays(__global const int* restrict in, __global int* restrict out, int n) {
  int history[1024];
  int recent[8];
  for (int i = 0; i < 1024; i++) history[i] = 0;
  for (int i = 0; i < 8; i++) recent[i] = 0;
  for (int i = 0; i < n; i++) {
    const int v = in[i];
    history[v & 1023] += 1;
    recent[v & 7] += v;
    out[i] = history[v & 1023] + recent[(v >> 3) & 7];
  }
}
