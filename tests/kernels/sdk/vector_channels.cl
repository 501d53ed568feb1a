// Vector payloads through channels: float4 and int8.
#pragma OPENCL EXTENSION cl_intel_channels : enable

channel float4 floats __attribute__((depth(4)));
channel int8 ints __attribute__((depth(4)));

__attribute__((max_global_work_dim(0)))
__kernel void send(__global const float4* restrict f, __global const int8* restrict v, int n) {
  for (int i = 0; i < n; i++) {
    write_channel_intel(floats, f[i] * 0.5f);
    write_channel_intel(ints, v[i] + (int8)(1));
  }
}

__attribute__((max_global_work_dim(0)))
__kernel void receive(__global float4* restrict f, __global int8* restrict v, int n) {
  for (int i = 0; i < n; i++) {
    f[i] = read_channel_intel(floats) + (float4)(1.0f, 2.0f, 3.0f, 4.0f);
    v[i] = read_channel_intel(ints) * 2;
  }
}
