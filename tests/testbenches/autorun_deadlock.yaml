# Two autorun kernels waiting for each other: a deadlock the report names.
kernel: ../kernels/sdk/autorun_deadlock.cl
buffers:
  out: {type: int, count: 1}
launches:
  - {kernel: wait_for_result, args: {out: out}}
