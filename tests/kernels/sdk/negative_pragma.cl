// A loop pragma whose value is -D VALUE (-1 unless set): aoc takes one non-negative integer
// literal, and so does the front end (it must not read -1 as 1, nor 3-4 as 3).
#ifndef VALUE
#define VALUE -1
#endif
__attribute__((max_global_work_dim(0)))
__kernel void negative_pragma(__global int* restrict out, int n) {
  int sum = 0;
#pragma max_concurrency VALUE
  for (int i = 0; i < n; i++) sum += out[i];
  out[0] = sum;
}
