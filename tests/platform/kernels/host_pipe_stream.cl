// Kernels of the platform tests' host pipe program: the host streams values into `scale` through
// a host pipe and reads the running sums back from `accumulate` through another; a channel joins
// the two kernels. Both are tasks the host enqueues once for the whole stream.
#pragma OPENCL EXTENSION cl_intel_channels : enable

channel int4 scaled __attribute__((depth(8)));

__attribute__((task))
__kernel void scale(__attribute__((intel_host_accessible, blocking)) __read_only pipe int4 host_in,
                    int count, int factor) {
  for (int i = 0; i < count; ++i) {
    int4 v;
    read_pipe(host_in, &v);
    write_channel_intel(scaled, v * factor + (int4)(i, -i, 1, 0));
  }
}

__attribute__((task))
__kernel void accumulate(
    __attribute__((intel_host_accessible, blocking)) __write_only pipe int4 host_out, int count,
    __global int4* restrict total) {
  int4 sum = (int4)(0);
  for (int i = 0; i < count; ++i) {
    sum += read_channel_intel(scaled);
    write_pipe(host_out, &sum);
  }
  total[0] = sum;  // after the last value the host reads: the host's buffer read must wait
}
