# A wait in the wrong place: `collect` must read a sum that `group_sums` sends, but the host
# waits for `collect` to end before it launches `group_sums`. Every build reports the deadlock
# (exit 4) naming collect's blocked read, not a timeout.
kernel: ../kernels/sdk/local_channel_groups.cl
buffers:
  input: {type: int, count: 8, fill: ramp}
  out:   {type: int, count: 1}
launches:
  - {kernel: collect, args: {out: out, groups: 1}, queue: 1, wait: true}
  - {kernel: group_sums, args: {in: input}, global: [8], local: [8]}
