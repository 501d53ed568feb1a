// A polling consumer (read_channel_nb_intel) beside a blocking one: the poller counts the cycles
// it found nothing, which only the cycle model can predict, and sums what it got.
#pragma OPENCL EXTENSION cl_intel_channels : enable

channel int polled __attribute__((depth(2)));
channel int blocking __attribute__((depth(2)));

__attribute__((max_global_work_dim(0)))
__kernel void source(__global const int* restrict in, int n) {
  for (int i = 0; i < n; i++) {
    write_channel_intel(blocking, in[i]);
    write_channel_intel(polled, in[i] + 1);
  }
}

__attribute__((max_global_work_dim(0)))
__kernel void poller(__global int* restrict out, int n) {
  int got = 0, sum = 0;
  while (got < n) {
    bool valid = false;
    const int value = read_channel_nb_intel(polled, &valid);
    if (valid) {
      sum += value;
      got++;
    }
  }
  out[0] = sum;
}

__attribute__((max_global_work_dim(0)))
__kernel void waiter(__global int* restrict out, int n) {
  int sum = 0;
  for (int i = 0; i < n; i++) sum += read_channel_intel(blocking);
  out[0] = sum;
}
