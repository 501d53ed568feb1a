# A kernel looping forever without channel operations.
kernel: ../kernels/sdk/spin_forever.cl
buffers:
  input: {type: int, count: 8, fill: ramp}
  out:   {type: int, count: 1}
launches:
  - {kernel: spin, args: {in: input, out: out, n: 8}}
