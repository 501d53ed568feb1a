# A float buffer given to an int pointer: a clear error naming the file, line and key.
kernel: ../kernels/sdk/compute_units.cl
buffers:
  input: {type: float, count: 16}
  out:   {type: int, count: 64}
launches:
  - {kernel: producer, args: {in: input, n: 16}}
  - {kernel: consumer, args: {out: out, n: 16}, queue: 1}
