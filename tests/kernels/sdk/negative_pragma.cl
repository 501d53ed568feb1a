// A loop pragma with a negative value: aoc refuses it, and so does the front end (it must not
// read -1 as 1).
__attribute__((max_global_work_dim(0)))
__kernel void negative_pragma(__global int* restrict out, int n) {
  int sum = 0;
#pragma max_concurrency -1
  for (int i = 0; i < n; i++) sum += out[i];
  out[0] = sum;
}
