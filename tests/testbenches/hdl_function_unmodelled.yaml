# The same kernel without the C model: refused before any build runs, naming the function.
kernel: ../kernels/sdk/hdl_function.cl
buffers:
  input: {type: int, count: 64, fill: ramp}
  out:   {type: int, count: 64}
launches:
  - {kernel: counter, args: {in: input, out: out, n: 64}}
