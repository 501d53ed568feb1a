// The C model of the RTL block hdl_function.cl declares: what the SDK's emulator (and every
// build of threefold) runs in its place. Counts the set bits with a loop, as the block does
// one bit per stage.
int my_rtl_popcount(int value) {
  uint bits = (uint)value;
  int count = 0;
  for (int i = 0; i < 32; i++) {
    count += bits & 1u;
    bits >>= 1;
  }
  return count;
}
