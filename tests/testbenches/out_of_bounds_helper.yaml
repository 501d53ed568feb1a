# pairs writes out[1] to out[2 n]: one past the end of a buffer of 2 n elements.
kernel: ../kernels/sdk/out_of_bounds_helper.cl
buffers:
  out: {type: int, count: 16}
launches:
  - {kernel: pairs, args: {out: out, n: 8}}
