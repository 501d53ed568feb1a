// Two misspelt loop pragmas: each is ignored, and check says so (it used to say nothing).
__kernel void sum(__global const int* restrict in, __global int* restrict out, int n) {
  int total = 0;
  #pragma iii 2
  for (int i = 0; i < n; i++) total += in[i];
  #pragma unrol 4
  for (int i = 0; i < 8; i++) out[i] = total + i;
}
