# `wait: true` between two launches on two queues: the second starts once the first has ended.
# The sum of 3 i + 1 for i < 256 is 98176 (expected/wait_between_launches_out.bin).
kernel: ../kernels/sdk/wait_between_launches.cl
buffers:
  data: {type: int, count: 256}
  out:  {type: int, count: 1}
launches:
  - {kernel: fill, args: {data: data, n: 256}, queue: 0, wait: true}
  - {kernel: total, args: {data: data, n: 256, out: out}, queue: 1}
expect: {out: expected/wait_between_launches_out.bin}
