# An autorun kernel that never blocks on a channel: after the launched kernel ends, the run
# cannot finish. The model stops at --max-cycles, golden and pocl at --timeout (exit 5), naming
# the autorun kernel.
kernel: ../kernels/sdk/autorun_never_idle.cl
buffers:
  input: {type: int, count: 8, fill: ramp}
launches:
  - {kernel: send, args: {in: input, n: 8}}
