# A single-work-item kernel's private array keeps its contents between launches (the SDK's
# on-chip memory): the second launch adds to the first's histogram, on every build.
kernel: ../kernels/sdk/kernel_memory.cl
buffers:
  first_in:  {type: int, count: 64, fill: ramp}
  second_in: {type: int, count: 40, fill: {ramp: {start: 7, step: 3}}}
  after_first:  {type: int, count: 32}
  after_second: {type: int, count: 32}
launches:
  - {kernel: running_histogram, args: {in: first_in, n: 64, first: 1, out: after_first}, wait: true}
  - {kernel: running_histogram, args: {in: second_in, n: 40, first: 0, out: after_second}}
expect: {after_first: expected/kernel_memory_after_first.bin, after_second: expected/kernel_memory_after_second.bin}
