// The out-of-bounds write is in a helper function, reached through a pointer into the middle of
// the buffer: golden (which keeps helpers as functions) and the model (which inlines them)
// both name the buffer, the index in it and the line.
void store_pair(__global int* restrict at, int value) {
  at[0] = value;
  at[1] = value + 1;
}

__attribute__((max_global_work_dim(0)))
__kernel void pairs(__global int* restrict out, int n) {
  for (int i = 0; i < n; i++) store_pair(out + 2 * i + 1, i);
}
