# A channel whose writer fills it and whose reader is never launched: a deadlock (exit 4) on
# every build, naming the blocked write and the reader that was not launched.
kernel: ../kernels/sdk/channel_never_read.cl
buffers:
  input: {type: int, count: 16, fill: ramp}
  out:   {type: int, count: 16}
launches:
  - {kernel: record, args: {in: input, out: out, n: 16}}
