// Every construct of the SDK's dialect the front end reads, in one file (each kernel is small).
#pragma OPENCL EXTENSION cl_altera_channels : enable

typedef struct {
  int x;
  short y;
  char flags;
} sample_t;

channel sample_t samples __attribute__((depth(4)));
channel float4 vectors;
channel int8 wide __attribute__((depth(2)));
channel int sensor_in __attribute__((io("sensor0")));
channel uint polled[2] __attribute__((depth(16)));

// A helper with its own __local array: aoc inlines it into the caller.
int window_sum(int v) {
  __local int history[8];
  int sum = 0;
  #pragma unroll
  for (int i = 7; i > 0; i--) history[i] = history[i - 1];
  history[0] = v;
  #pragma unroll
  for (int i = 0; i < 8; i++) sum += history[i];
  return sum;
}

__attribute__((autorun)) __attribute__((max_global_work_dim(0)))
__kernel void stage(void) {
  const int v = read_channel_altera(sensor_in);
  sample_t s = {window_sum(v), (short)v, 1};
  write_channel_altera(samples, s);
}

__attribute((task))
__kernel void vector_source(__global const float4* restrict in, __global const int8* restrict ins,
                            int n) {
  #pragma ii 2
  for (int i = 0; i < n; i++) {
    write_channel_intel(vectors, in[i]);
    write_channel_intel(wide, ins[i]);
  }
}

__kernel __attribute__((task))
void poller(__global float* restrict out, __global int* restrict out_ints, int n) {
  __local int banked[64] __attribute__((numbanks(4), bankwidth(4)));
  int got = 0;
  #pragma ivdep
  for (int i = 0; got < n; i++) {
    bool valid = false;
    const uint a = read_channel_nb_intel(polled[0], &valid);
    if (valid) {
      banked[got & 63] = (int)a;
      const float4 v = read_channel_intel(vectors);
      const int8 w = read_channel_intel(wide);
      const sample_t s = read_channel_intel(samples);
      out[got] = v.x + v.y + v.z + v.w + (float)s.x;
      out_ints[got] = w.s0 + w.s7 + banked[got & 63];
      got++;
    }
  }
}

__kernel __attribute__((max_global_work_dim(0)))
void feeder(__global const uint* restrict in, int n) {
  for (int i = 0; i < n; i++) {
    while (!write_channel_nb_intel(polled[0], in[i])) {
    }
    write_channel_intel(polled[1], in[i]);
  }
}

__kernel __attribute__((max_global_work_dim(0)))
void drain(__global uint* restrict out, int n) {
  for (int i = 0; i < n; i++) out[i] = read_channel_intel(polled[1]);
}

__attribute__((reqd_work_group_size(64, 1, 1)))
__attribute__((num_simd_work_items(4)))
__kernel void scale(__global const float* restrict in, __global float* restrict out, float k) {
  const int i = get_global_id(0);
  out[i] = in[i] * k;
}

__kernel void loopback(__attribute__((intel_host_accessible, blocking)) __read_only pipe int4 from_host,
                       __attribute__((intel_host_accessible, blocking)) __write_only pipe int4 to_host,
                       int n) {
  for (int i = 0; i < n; i++) {
    int4 v;
    read_pipe(from_host, &v);
    v = v + (int4)(1, 2, 3, 4);
    write_pipe(to_host, &v);
  }
}
