// OpenCL built-ins the native builds take from PoCL's library (abs, clz, min/max, clamp, mad24,
// rotate, sqrt, floor): calls into that library once compiled to code that never returned, so
// each of them is checked here against values worked out by hand (expected/builtins_out.bin).
__attribute__((max_global_work_dim(0)))
__kernel void builtins(__global const int* restrict in, __global int* restrict out, int n) {
  for (int i = 0; i < n; i++) {
    const int v = in[i] - 32;
    const uint u = (uint)in[i];
    out[i * 8 + 0] = (int)abs(v);
    out[i * 8 + 1] = (int)clz(u);
    out[i * 8 + 2] = min(v, 5) + max(v, -5);
    out[i * 8 + 3] = clamp(v, -10, 10);
    out[i * 8 + 4] = mad24(v, 3, 7);
    out[i * 8 + 5] = (int)rotate(u, 28u);
    out[i * 8 + 6] = (int)sqrt((float)(in[i] * in[i]));
    out[i * 8 + 7] = (int)floor((float)v / 4.0f);
  }
}
