int f(int v) {
  #pragma unroll
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
