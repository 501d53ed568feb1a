// A kernel that writes one element past the end of its output: golden and the model report the
// kernel, the buffer, the index and the line instead of corrupting memory.
__attribute__((max_global_work_dim(0)))
__kernel void copy_one_too_many(__global const int* restrict in, __global int* restrict out,
                                int n) {
  for (int i = 0; i <= n; i++) out[i] = in[i % n] * 2;
}
