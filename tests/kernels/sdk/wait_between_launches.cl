// Two kernels on two queues sharing a buffer: `fill` writes it back to front, `total` sums it
// front to back, so only the host's wait between the launches guarantees `total` sees every
// value. The cycle model shows the wait in time: with it the two run one after the other (689
// cycles in tests/golden/testbench_wait_between_launches.txt), without it side by side (423).
__attribute__((max_global_work_dim(0)))
__kernel void fill(__global int* restrict data, int n) {
  for (int i = n - 1; i >= 0; i--) data[i] = 3 * i + 1;
}

__attribute__((max_global_work_dim(0)))
__kernel void total(__global const int* restrict data, int n, __global int* restrict out) {
  int sum = 0;
  for (int i = 0; i < n; i++) sum += data[i];
  out[0] = sum;
}
