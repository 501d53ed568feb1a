# out[16] of a 16-element buffer: an out-of-bounds write, reported with kernel, buffer, index, line.
kernel: ../kernels/sdk/out_of_bounds.cl
buffers:
  input: {type: int, count: 16, fill: ramp}
  out:   {type: int, count: 16}
launches:
  - {kernel: copy_one_too_many, args: {in: input, out: out, n: 16}}
