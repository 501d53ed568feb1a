// An integer division whose divisor the host passes as zero: golden and the model report the
// kernel and the line instead of dying of SIGFPE.
__attribute__((max_global_work_dim(0)))
__kernel void ratios(__global const int* restrict in, __global int* restrict out, int divisor,
                     int n) {
  for (int i = 0; i < n; i++) out[i] = in[i] / divisor;
}
