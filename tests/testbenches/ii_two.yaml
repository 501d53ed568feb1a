# A #pragma ii 2 loop over 100 values.
kernel: ../kernels/sdk/ii_two.cl
buffers:
  input: {type: int, count: 100, fill: ramp}
  out:   {type: int, count: 100}
launches:
  - {kernel: scale, args: {in: input, out: out, n: 100}}
