// Loop-carried values of three shapes, a kernel each: one updated only on some iterations (a
// branch with a load: a phi of the loop body, not a select), one that takes either a chain of
// single-cycle operations or a multiply, and one of shifts and exclusive-ors (no cycle each).

__attribute__((max_global_work_dim(0)))
__kernel void branch(__global const float* restrict in, __global const int* restrict flags,
                     __global float* restrict out, int n) {
  float sum = 0.0f;
  for (int i = 0; i < n; i++)
    if (flags[i]) sum += in[i];
  out[0] = sum;
}

__attribute__((max_global_work_dim(0)))
__kernel void mixed(__global const int* restrict in, __global int* restrict out, int n) {
  int state = 1;
  for (int i = 0; i < n; i++) {
    const int x = in[i];
    int chain = state;
#pragma unroll
    for (int s = 0; s < 8; s++) chain = (chain + x) ^ (s + 1);
    state = (x & 1) ? chain : state * x;
  }
  out[0] = state;
}

__attribute__((max_global_work_dim(0)))
__kernel void xorshift(__global int* restrict out, int n) {
  uint state = 2463534242u;
  for (int i = 0; i < n; i++) {
#pragma unroll
    for (int r = 0; r < 4; r++) {
      state ^= state << 13;
      state ^= state >> 17;
      state ^= state << 5;
    }
    out[i] = (int)state;
  }
}
