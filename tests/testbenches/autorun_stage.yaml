# An autorun stage between two launched kernels: out[i] = 2 * i.
kernel: ../kernels/sdk/autorun_stage.cl
buffers:
  input: {type: int, count: 32, fill: ramp}
  out:   {type: int, count: 32}
launches:
  - {kernel: feed, args: {in: input, n: 32}}
  - {kernel: collect, args: {out: out, n: 32}, queue: 1}
