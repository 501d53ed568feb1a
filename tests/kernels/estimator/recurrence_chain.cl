// A single-work-item loop carrying one value: -D STEPS=N adds and exclusive-ors on it an
// iteration (an add takes a cycle, a logic operation none), and -D MULTIPLY=1 a multiply after
// them (a DSP block, several cycles). -D TARGET_MHZ=F asks aoc to pipeline it for F MHz, and
// -D LOOP_II=N asks the loop's II (#pragma ii). -D HISTOGRAM=1 also counts the inputs in a
// private table (an M20K memory the loop reads and writes at a data-dependent word).
#ifndef STEPS
#define STEPS 2
#endif
#ifndef MULTIPLY
#define MULTIPLY 0
#endif
#ifndef HISTOGRAM
#define HISTOGRAM 0
#endif

#ifdef TARGET_MHZ
__attribute__((scheduler_target_fmax_mhz(TARGET_MHZ)))
#endif
__attribute__((max_global_work_dim(0)))
__kernel void recurrence_chain(__global const int* restrict in, __global int* restrict out,
                               int n) {
  int state = 1;
#if HISTOGRAM
  int counts[256];
  for (int b = 0; b < 256; b++) counts[b] = 0;
#endif
#ifdef LOOP_II
#pragma ii LOOP_II
#endif
  for (int i = 0; i < n; i++) {
    const int x = in[i];
#pragma unroll
    for (int s = 0; s < STEPS; s++) state = (state + x) ^ (s + 1);
#if MULTIPLY
    state = state * x;
#endif
#if HISTOGRAM
    counts[x & 255] += 1;
#endif
  }
  out[0] = state;
#if HISTOGRAM
  for (int b = 0; b < 256; b++) out[1 + b] = counts[b];
#endif
}
