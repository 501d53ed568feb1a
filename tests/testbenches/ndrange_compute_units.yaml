# Two NDRange kernels with num_compute_units(4), 8 work-groups of 16: group g on unit g mod 4
# (expected/ndrange_compute_units_units.bin holds 0 1 2 3 0 1 2 3).
kernel: ../kernels/sdk/ndrange_compute_units.cl
buffers:
  input: {type: int, count: 128, fill: ramp}
  out:   {type: int, count: 128}
  units: {type: int, count: 8}
launches:
  - {kernel: reverse_on_units, args: {in: input, out: out, scratch: {local: 64}}, global: [128], local: [16]}
  - {kernel: which_unit, args: {unit_of_group: units}, global: [128], local: [16], queue: 1}
expect: {units: expected/ndrange_compute_units_units.bin}
