# A producer feeds four consumers through a channel array; each consumer is a compute unit that
# finds its channel with get_compute_id(). out[c * n + i] = (c + 1) * (in[0] + ... + in[i]).
kernel: ../kernels/sdk/compute_units.cl
buffers:
  input: {type: int, count: 16, fill: ramp}
  out:   {type: int, count: 64}
launches:
  - kernel: producer
    args: {in: input, n: 16}
  - kernel: consumer
    args: {out: out, n: 16}
    queue: 1
compare: [out]
