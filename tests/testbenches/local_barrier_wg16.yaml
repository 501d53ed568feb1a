# An NDRange kernel with __local memory and a barrier, work-groups of 16.
kernel: ../kernels/sdk/local_barrier.cl
buffers:
  input: {type: int, count: 128, fill: ramp}
  out:   {type: int, count: 128}
launches:
  - {kernel: reverse_groups, args: {in: input, out: out}, global: [128], local: [16]}
