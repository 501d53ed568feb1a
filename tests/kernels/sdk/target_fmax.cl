// A kernel that asks aoc to pipeline it for -D TARGET_MHZ MHz (0 unless set): 1 to 10000 are
// accepted, anything else is an error at the attribute's argument.
#ifndef TARGET_MHZ
#define TARGET_MHZ 0
#endif
__attribute__((max_global_work_dim(0)))
__attribute__((scheduler_target_fmax_mhz(TARGET_MHZ)))
__kernel void target_fmax(__global int* restrict out, int n) {
  for (int i = 0; i < n; i++) out[i] = i;
}
