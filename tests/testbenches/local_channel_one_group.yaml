# The same kernels with one work-group: its __local array is its own on every build, pocl too.
kernel: ../kernels/sdk/local_channel_groups.cl
buffers:
  input: {type: int, count: 8, fill: ramp}
  out:   {type: int, count: 1}
launches:
  - {kernel: group_sums, args: {in: input}, global: [8], local: [8]}
  - {kernel: collect, args: {out: out, groups: 1}, queue: 1}
compare: [out]
