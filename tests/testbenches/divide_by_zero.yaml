# ratios divides by its divisor argument, here 0: an integer division by zero.
kernel: ../kernels/sdk/divide_by_zero.cl
buffers:
  input: {type: int, count: 8, fill: ramp}
  out:   {type: int, count: 8}
launches:
  - {kernel: ratios, args: {in: input, out: out, divisor: 0, n: 8}}
