// A kernel that never ends and never touches a channel: the model stops it at --max-cycles and
// names its loop; golden and ir at --timeout.
__attribute__((max_global_work_dim(0)))
__kernel void spin(__global const int* restrict in, __global int* restrict out, int n) {
  int sum = 0;
  for (int i = 0; sum != -1; i = (i + 1) % n) sum = (sum + in[i]) & 0x7fff;
  out[0] = sum;
}
