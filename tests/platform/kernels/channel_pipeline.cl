// Kernels of the platform tests' channel host program: a producer task feeds an autorun kernel
// through one channel, which feeds a consumer task through another. The host launches only the
// producer and the consumer; the autorun kernel runs by itself, as on the board.
#pragma OPENCL EXTENSION cl_intel_channels : enable

channel int to_twice __attribute__((depth(4)));
channel int from_twice __attribute__((depth(8)));

__attribute__((task))
__kernel void producer(__global const int* restrict in, int n) {
  for (int i = 0; i < n; ++i) write_channel_intel(to_twice, in[i]);
}

__attribute__((autorun))
__attribute__((max_global_work_dim(0)))
__kernel void twice(void) {
  const int v = read_channel_intel(to_twice);
  write_channel_intel(from_twice, 2 * v + 1);
}

__attribute__((task))
__kernel void consumer(__global int* restrict out, int n) {
  uint checksum = 0;  /* wraps */
  for (int i = 0; i < n; ++i) {
    const int v = read_channel_intel(from_twice);
    checksum = checksum * 31u + (uint)v;
    out[i] = v;
  }
  out[n] = (int)checksum;
}
