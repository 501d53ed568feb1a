// A host-pipe loopback: the host writes values into one pipe, the kernel adds one and writes them
// back through another.
#pragma OPENCL EXTENSION cl_intel_channels : enable

__attribute__((max_global_work_dim(0)))
__kernel void loopback(__read_only pipe int __attribute__((intel_host_accessible)) from_host,
                       __write_only pipe int __attribute__((intel_host_accessible)) to_host,
                       int n) {
  for (int i = 0; i < n; i++) {
    int value;
    read_pipe(from_host, &value);
    value += 1;
    write_pipe(to_host, &value);
  }
}
