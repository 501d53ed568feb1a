# Eight work-groups, each with its own __local array, send their sums through one channel.
# pocl refuses it (a kernel with channels shares its __local variables between work-groups there).
kernel: ../kernels/sdk/local_channel_groups.cl
buffers:
  input: {type: int, count: 64, fill: ramp}
  out:   {type: int, count: 8}
launches:
  - {kernel: group_sums, args: {in: input}, global: [64], local: [8]}
  - {kernel: collect, args: {out: out, groups: 8}, queue: 1}
compare: [out]
