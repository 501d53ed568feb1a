// An autorun kernel that never goes idle: `heartbeat` polls its channel without blocking and
// counts the empty polls, so it never waits on anything. The launched kernel ends; the autorun
// kernel still runs. The model stops it at --max-cycles, golden and pocl at --timeout, and the
// report names it, not the finished launch.
#pragma OPENCL EXTENSION cl_intel_channels : enable

channel int beats __attribute__((depth(2)));
channel int idle_polls __attribute__((depth(1)));

__attribute__((max_global_work_dim(0)))
__kernel void send(__global const int* restrict in, int n) {
  for (int i = 0; i < n; i++) write_channel_intel(beats, in[i]);
}

__attribute__((autorun))
__attribute__((max_global_work_dim(0)))
__kernel void heartbeat(void) {
  int empty = 0;
  for (;;) {
    bool valid = false;
    const int beat = read_channel_nb_intel(beats, &valid);
    if (!valid) empty++;
    if (valid && beat < 0) write_channel_nb_intel(idle_polls, empty);
  }
}

__attribute__((max_global_work_dim(0)))
__kernel void report(__global int* restrict out) {
  bool valid = false;
  out[0] = read_channel_nb_intel(idle_polls, &valid);
}
