# reverse_on_units alone (no get_compute_id, so pocl runs it too): num_compute_units(4),
# 8 work-groups of 16, a __local pointer argument of 16 ints.
kernel: ../kernels/sdk/ndrange_compute_units.cl
buffers:
  input: {type: int, count: 128, fill: ramp}
  out:   {type: int, count: 128}
launches:
  - {kernel: reverse_on_units, args: {in: input, out: out, scratch: {local: 64}}, global: [128], local: [16]}
