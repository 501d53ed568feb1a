// A loop asked to run at II 2: n iterations take 2 n cycles in the cycle model.
__attribute__((max_global_work_dim(0)))
__kernel void scale(__global const int* restrict in, __global int* restrict out, int n) {
  #pragma ii 2
  for (int i = 0; i < n; i++) out[i] = in[i] * 3 + 1;
}
